name: flex_cloth
description: "a square of green cotton cloth, simulated as a flex shell; folded, it lies flat again"
geometry:
  shape: sheet
  length: 0.200
  width: 0.200
  thickness: 0.0015
appearance:
  rgba: [0.20, 0.62, 0.30, 1.0]
  specular: 0.02
  shininess: 0.02
material:
  model: flex
  young_modulus: 2.0e5   # Pa
  poisson: 0.3
  damping: 0.05
  yield_strain: 0
  mass: 0.010
  friction: 0.9
