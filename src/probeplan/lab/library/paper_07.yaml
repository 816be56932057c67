name: paper_07
description: "yellow_2D_rectangle: a piece of cloth"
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
  young_modulus: 2.0e5   # Pa, effective bending modulus of woven cotton
  damping: 0.05
  yield_strain: 0
  mass: 0.012
  friction: 0.9
