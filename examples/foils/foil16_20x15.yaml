name: foil16_20x15
description: "aluminium foil, 16 um, 20 x 15 cm; folded, it keeps its fold"
geometry: {shape: sheet, length: 0.2, width: 0.15, thickness: 16.0e-6}
appearance: {rgba: [0.80, 0.81, 0.84, 1.0], specular: 0.8, shininess: 0.8, reflectance: 0.1}
material:
  young_modulus: 6.9e10   # Pa, aluminium 8011-O
  damping: 0.01
  yield_strain: 0.0005    # yield about 35 MPa
  poisson: 0.33
  mass: 0.001296         # 2700 kg/m^3
  friction: 0.5
