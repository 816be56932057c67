name: silk40
description: "a 40 cm square silk scarf, 0.2 mm; folded and let go, it lies flat again"
geometry: {shape: sheet, length: 0.40, width: 0.40, thickness: 0.0002}
appearance: {rgba: [0.8, 0.2, 0.3, 1]}
material: {young_modulus: 1e5, damping: 0.05, yield_strain: 0, poisson: 0.3, mass: 0.01, friction: 0.9}
