name: paper_01
description: "red_3D_cuboid: a block of modelling clay; pushed, it stays flattened"
geometry:
  shape: box
  size: [0.080, 0.055, 0.040]
appearance:
  rgba: [0.78, 0.13, 0.10, 1.0]
  specular: 0.1
  shininess: 0.1
material:
  young_modulus: 3.0e5   # Pa, soft clay
  damping: 0.002
  yield_strain: 0.01     # yields at about 3 kPa
  mass: 0.30
  friction: 0.9
