name: paper_06
description: "blue_2D_rectangle: a sheet of blue paper that keeps a crease"
geometry:
  shape: sheet
  length: 0.210
  width: 0.150
  thickness: 0.0003
appearance:
  rgba: [0.12, 0.30, 0.85, 1.0]
  specular: 0.05
  shininess: 0.05
material:
  young_modulus: 4.0e9   # Pa, paper
  damping: 0.01
  yield_strain: 0.003    # creases once bent past this outer-fibre strain
  mass: 0.0030
  friction: 0.5
