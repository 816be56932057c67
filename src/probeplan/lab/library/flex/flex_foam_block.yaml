name: flex_foam_block
description: "a block of white packing foam, simulated as a flex solid; pushed, it springs back"
geometry:
  shape: box
  size: [0.080, 0.060, 0.060]
appearance:
  rgba: [0.92, 0.92, 0.86, 1.0]
  specular: 0.05
  shininess: 0.05
material:
  model: flex
  young_modulus: 6.0e3   # Pa, open-cell foam
  poisson: 0.2
  damping: 0.05
  yield_strain: 0
  mass: 0.015
  friction: 1.0
