name: paper_05
description: "white_3D_cylinder: a foam cylinder"
geometry:
  shape: cylinder
  radius: 0.035
  height: 0.070
appearance:
  rgba: [0.92, 0.92, 0.88, 1.0]
  specular: 0.1
  shininess: 0.1
material:
  young_modulus: 8.0e3
  damping: 0.05
  yield_strain: 0
  mass: 0.010
  friction: 1.0
