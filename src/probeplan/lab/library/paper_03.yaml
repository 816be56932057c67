name: paper_03
description: "yellow_3D_cuboid: a kitchen sponge"
geometry:
  shape: box
  size: [0.110, 0.075, 0.045]
appearance:
  rgba: [0.96, 0.84, 0.12, 1.0]
  specular: 0.05
  shininess: 0.05
material:
  young_modulus: 6.0e3   # Pa, open-cell foam
  damping: 0.05
  yield_strain: 0
  mass: 0.015
  friction: 1.0
