name: yellow_clay_ball
description: "a ball of yellow modelling clay"
geometry:
  shape: sphere
  radius: 0.030
appearance:
  rgba: [0.95, 0.85, 0.25, 1.0]
  specular: 0.1
  shininess: 0.1
material:
  young_modulus: 3.0e5   # Pa, soft clay
  damping: 0.02
  yield_strain: 0.01
  mass: 0.25
  friction: 0.9
