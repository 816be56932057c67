name: towel40
description: "a 40 x 30 cm tea towel, 1.2 mm; folded and let go, it lies flat again"
geometry: {shape: sheet, length: 0.40, width: 0.30, thickness: 0.0012}
appearance: {rgba: [0.3, 0.7, 0.4, 1]}
material: {young_modulus: 1e5, damping: 0.05, yield_strain: 0, poisson: 0.3, mass: 0.06, friction: 0.9}
