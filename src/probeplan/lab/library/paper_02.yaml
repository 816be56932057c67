name: paper_02
description: "white_3D_cuboid: a hard plastic block"
geometry:
  shape: box
  size: [0.090, 0.060, 0.050]
appearance:
  rgba: [0.93, 0.93, 0.91, 1.0]
  specular: 0.4
  shininess: 0.5
material:
  rigid: true
  mass: 0.25
  friction: 0.6
