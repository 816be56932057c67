name: white_towel
description: "a small white terry-cloth towel square"
geometry:
  shape: sheet
  length: 0.200
  width: 0.200
  thickness: 0.003
appearance:
  rgba: [0.95, 0.95, 0.93, 1.0]
  specular: 0.02
  shininess: 0.02
material:
  young_modulus: 2.0e4   # Pa, effective bending modulus of loose terry cloth
  damping: 0.05
  yield_strain: 0
  mass: 0.020
  friction: 1.0
