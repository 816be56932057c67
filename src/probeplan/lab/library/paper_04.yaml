name: paper_04
description: "blue_3D_cylinder: a hard plastic cylinder"
geometry:
  shape: cylinder
  radius: 0.030
  height: 0.090
appearance:
  rgba: [0.10, 0.25, 0.80, 1.0]
  specular: 0.4
  shininess: 0.5
material:
  rigid: true
  mass: 0.15
  friction: 0.6
