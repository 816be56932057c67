name: flex_felt_disc
description: "a round pad of red felt, simulated as a flex shell; folded, it lies flat again"
geometry:
  shape: disc
  diameter: 0.160
  thickness: 0.003
appearance:
  rgba: [0.85, 0.15, 0.20, 1.0]
  specular: 0.02
  shininess: 0.02
material:
  model: flex
  young_modulus: 1.0e5   # Pa, loose felt
  poisson: 0.3
  damping: 0.05
  yield_strain: 0
  mass: 0.008
  friction: 0.9
