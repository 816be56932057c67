name: paper_10
description: "black_1D_line: a rubber-sheathed cable"
geometry:
  shape: rod
  length: 0.300
  diameter: 0.007
appearance:
  rgba: [0.06, 0.06, 0.07, 1.0]
  specular: 0.3
  shininess: 0.4
material:
  young_modulus: 3.0e7   # Pa, effective modulus of a sheathed cable
  damping: 0.05
  yield_strain: 0
  mass: 0.015
  friction: 0.4
