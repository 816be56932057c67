name: cloth40
description: "a 40 cm square cotton cloth, 0.4 mm; folded and let go, it lies flat again"
geometry: {shape: sheet, length: 0.40, width: 0.40, thickness: 0.0004}
appearance: {rgba: [0.9, 0.9, 0.85, 1]}
material: {young_modulus: 3e5, damping: 0.05, yield_strain: 0, poisson: 0.3, mass: 0.03, friction: 0.9}
