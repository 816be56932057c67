name: green_foil_card
description: "a small square of green metal foil; folded, it keeps the crease"
geometry:
  shape: sheet
  length: 0.160
  width: 0.120
  thickness: 0.0002
appearance:
  rgba: [0.15, 0.55, 0.25, 1.0]
  specular: 0.6
  shininess: 0.7
material:
  young_modulus: 7.0e10  # Pa, aluminium foil
  damping: 0.01
  yield_strain: 0.001
  mass: 0.0020
  friction: 0.5
