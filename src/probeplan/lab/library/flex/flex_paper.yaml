name: flex_paper
description: "a sheet of orange craft paper, simulated as a flex shell; folded, it keeps a crease"
geometry:
  shape: sheet
  length: 0.210
  width: 0.150
  thickness: 0.0003
appearance:
  rgba: [0.95, 0.50, 0.12, 1.0]
  specular: 0.05
  shininess: 0.05
material:
  model: flex
  young_modulus: 4.0e9   # Pa, paper
  poisson: 0.3
  damping: 0.01
  yield_strain: 0.002    # bent past this outer-fibre strain (paper: 0.2-0.3 %), it creases
  mass: 0.0030
  friction: 0.5
