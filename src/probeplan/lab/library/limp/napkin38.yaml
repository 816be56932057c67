name: napkin38
description: "a 38 cm square napkin, 0.5 mm; folded and let go, it lies flat again"
geometry: {shape: sheet, length: 0.38, width: 0.38, thickness: 0.0005}
appearance: {rgba: [0.95, 0.9, 0.6, 1]}
material: {young_modulus: 4e5, damping: 0.05, yield_strain: 0, poisson: 0.3, mass: 0.04, friction: 0.9}
