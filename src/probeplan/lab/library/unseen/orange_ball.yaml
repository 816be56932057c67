name: orange_ball
description: "an orange foam-rubber stress ball"
geometry:
  shape: sphere
  radius: 0.032
appearance:
  rgba: [0.98, 0.50, 0.08, 1.0]
  specular: 0.15
  shininess: 0.2
material:
  young_modulus: 2.0e4   # Pa, soft foamed rubber
  damping: 0.05
  yield_strain: 0
  mass: 0.020
  friction: 1.0
