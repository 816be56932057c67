name: paper_09
description: "beige_1D_line: a wooden stick"
geometry:
  shape: rod
  length: 0.250
  diameter: 0.014
appearance:
  rgba: [0.86, 0.74, 0.52, 1.0]
  specular: 0.1
  shininess: 0.2
material:
  young_modulus: 1.1e10  # Pa, hardwood along the grain
  damping: 0.01
  yield_strain: 0         # brittle: no plastic range
  mass: 0.022
  friction: 0.6
