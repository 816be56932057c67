name: blue_tube
description: "a length of blue silicone tubing"
geometry:
  shape: rod
  length: 0.240
  diameter: 0.008
appearance:
  rgba: [0.15, 0.45, 0.95, 1.0]
  specular: 0.3
  shininess: 0.3
material:
  young_modulus: 5.0e6   # Pa, silicone rubber
  damping: 0.05
  yield_strain: 0
  mass: 0.010
  friction: 0.8
