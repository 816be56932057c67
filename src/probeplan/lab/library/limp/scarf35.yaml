name: scarf35
description: "a 35 cm square thin scarf, 0.25 mm; folded and let go, it lies flat again"
geometry: {shape: sheet, length: 0.35, width: 0.35, thickness: 0.00025}
appearance: {rgba: [0.2, 0.4, 0.8, 1]}
material: {young_modulus: 2e5, damping: 0.05, yield_strain: 0, poisson: 0.3, mass: 0.012, friction: 0.9}
