name: lookalike_C
description: "yellow_2D_rectangle: looks like paper_07 but is a sheet that keeps a crease"
geometry:
  shape: sheet
  length: 0.250
  width: 0.180
  thickness: 0.0015
appearance:
  rgba: [0.97, 0.80, 0.15, 1.0]
  specular: 0.02
  shininess: 0.02
material:
  young_modulus: 2.0e8   # Pa, soft plastic sheet
  damping: 0.01
  yield_strain: 0.002
  mass: 0.050
  friction: 0.9
