name: lookalike_A
description: "white_3D_cylinder: looks like paper_05 but is hard plastic"
geometry:
  shape: cylinder
  radius: 0.035
  height: 0.070
appearance:
  rgba: [0.92, 0.92, 0.88, 1.0]
  specular: 0.1
  shininess: 0.1
material:
  rigid: true
  mass: 0.10
  friction: 1.0
