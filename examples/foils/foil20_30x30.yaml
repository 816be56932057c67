name: foil20_30x30
description: "aluminium foil, 20 um, 30 x 30 cm; folded, it keeps its fold"
geometry: {shape: sheet, length: 0.3, width: 0.3, thickness: 20.0e-6}
appearance: {rgba: [0.80, 0.81, 0.84, 1.0], specular: 0.8, shininess: 0.8, reflectance: 0.1}
material:
  young_modulus: 6.9e10   # Pa, aluminium 8011-O
  damping: 0.01
  yield_strain: 0.0005    # yield about 35 MPa
  poisson: 0.33
  mass: 0.00486         # 2700 kg/m^3
  friction: 0.5
