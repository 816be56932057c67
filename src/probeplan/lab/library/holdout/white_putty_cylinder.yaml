name: white_putty_cylinder
description: "a tall roll of white putty; pushed, it stays squashed"
geometry:
  shape: cylinder
  radius: 0.028
  height: 0.080
appearance:
  rgba: [0.94, 0.94, 0.92, 1.0]
  specular: 0.1
  shininess: 0.1
material:
  young_modulus: 2.0e5   # Pa, soft putty
  damping: 0.005
  yield_strain: 0.012
  mass: 0.20
  friction: 0.9
