name: paper_12
description: "red_3D_polyhedron: a foam block cut as a twisted, tapered hexagonal prism"
geometry:
  shape: polyhedron
  vertices:
    - [0.04, 0.0, 0.0]
    - [0.02, 0.0346, 0.0]
    - [-0.02, 0.0346, 0.0]
    - [-0.04, 0.0, 0.0]
    - [-0.02, -0.0346, 0.0]
    - [0.02, -0.0346, 0.0]
    - [0.0208, 0.012, 0.055]
    - [0.0, 0.024, 0.055]
    - [-0.0208, 0.012, 0.055]
    - [-0.0208, -0.012, 0.055]
    - [-0.0, -0.024, 0.055]
    - [0.0208, -0.012, 0.055]
appearance:
  rgba: [0.82, 0.16, 0.20, 1.0]
  specular: 0.05
  shininess: 0.05
material:
  young_modulus: 8.0e3
  damping: 0.05
  yield_strain: 0
  mass: 0.012
  friction: 1.0
