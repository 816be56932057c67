name: paper_13
description: "brown_3D_cylinder: a short foam cylinder"
geometry:
  shape: cylinder
  radius: 0.040
  height: 0.050
appearance:
  rgba: [0.45, 0.28, 0.13, 1.0]
  specular: 0.05
  shininess: 0.05
material:
  young_modulus: 1.0e4
  damping: 0.05
  yield_strain: 0
  mass: 0.012
  friction: 1.0
