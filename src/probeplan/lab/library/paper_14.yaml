name: paper_14
description: "green_3D_cylinder: a hard plastic cylinder"
geometry:
  shape: cylinder
  radius: 0.025
  height: 0.110
appearance:
  rgba: [0.12, 0.60, 0.22, 1.0]
  specular: 0.4
  shininess: 0.5
material:
  rigid: true
  mass: 0.12
  friction: 0.6
