name: pink_pyramid
description: "a pink upholstery-foam pyramid with a square base"
geometry:
  shape: polyhedron
  vertices:
    - [0.040, 0.040, 0.0]
    - [-0.040, 0.040, 0.0]
    - [-0.040, -0.040, 0.0]
    - [0.040, -0.040, 0.0]
    - [0.0, 0.0, 0.065]
appearance:
  rgba: [0.96, 0.55, 0.72, 1.0]
  specular: 0.05
  shininess: 0.05
material:
  young_modulus: 1.2e4   # Pa, upholstery foam
  damping: 0.05
  yield_strain: 0
  mass: 0.010
  friction: 1.0
