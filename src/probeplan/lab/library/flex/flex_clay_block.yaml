name: flex_clay_block
description: "a block of blue modelling clay, simulated as a flex solid; pushed, it stays flattened"
geometry:
  shape: box
  size: [0.070, 0.050, 0.055]
appearance:
  rgba: [0.15, 0.35, 0.80, 1.0]
  specular: 0.1
  shininess: 0.1
material:
  model: flex
  young_modulus: 2.0e5   # Pa, soft clay
  poisson: 0.4           # nearly incompressible: squashed, it spreads sideways
  damping: 0.002
  yield_strain: 0.005    # flows past about 1 kPa
  mass: 0.30
  friction: 0.9
