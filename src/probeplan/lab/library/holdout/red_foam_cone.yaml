name: red_foam_cone
description: "a red foam cone, simulated as a flex solid; pushed, it springs back"
geometry:
  shape: cone
  radius: 0.035
  height: 0.070
appearance:
  rgba: [0.85, 0.15, 0.12, 1.0]
  specular: 0.05
  shininess: 0.05
material:
  model: flex
  young_modulus: 8.0e3   # Pa, soft foam
  poisson: 0.2
  damping: 0.05
  yield_strain: 0
  mass: 0.012
  friction: 1.0
