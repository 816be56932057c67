name: orange_silicone_tube
description: "a short, thick orange silicone tube; bent, it straightens again"
geometry:
  shape: rod
  length: 0.180
  diameter: 0.012
appearance:
  rgba: [0.95, 0.45, 0.10, 1.0]
  specular: 0.2
  shininess: 0.3
material:
  young_modulus: 2.0e6   # Pa, silicone rubber
  damping: 0.05
  yield_strain: 0
  mass: 0.020
  friction: 0.8
