name: red_silicone_mat
description: "a round red silicone baking mat; folded, it lies flat again"
geometry:
  shape: disc
  diameter: 0.140
  thickness: 0.002
appearance:
  rgba: [0.80, 0.12, 0.12, 1.0]
  specular: 0.1
  shininess: 0.2
material:
  young_modulus: 1.0e6   # Pa, silicone rubber
  damping: 0.05
  yield_strain: 0
  mass: 0.030
  friction: 0.9
