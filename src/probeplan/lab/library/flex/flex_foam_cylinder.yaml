name: flex_foam_cylinder
description: "a round plug of yellow foam, simulated as a flex solid; pushed, it springs back"
geometry:
  shape: cylinder
  radius: 0.032
  height: 0.060
appearance:
  rgba: [0.95, 0.85, 0.20, 1.0]
  specular: 0.05
  shininess: 0.05
material:
  model: flex
  young_modulus: 5.0e3   # Pa, soft foam
  poisson: 0.2
  damping: 0.05
  yield_strain: 0
  mass: 0.010
  friction: 1.0
