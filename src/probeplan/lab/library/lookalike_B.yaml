name: lookalike_B
description: "white_3D_cylinder: looks like paper_05 but is soft clay that stays squashed"
geometry:
  shape: cylinder
  radius: 0.035
  height: 0.070
appearance:
  rgba: [0.92, 0.92, 0.88, 1.0]
  specular: 0.1
  shininess: 0.1
material:
  young_modulus: 3.0e5
  damping: 0.002
  yield_strain: 0.012
  mass: 0.45
  friction: 1.0
