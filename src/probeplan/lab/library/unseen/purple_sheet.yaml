name: purple_sheet
description: "a purple sheet of thin PVC that keeps a crease"
geometry:
  shape: sheet
  length: 0.170
  width: 0.120
  thickness: 0.0005
appearance:
  rgba: [0.45, 0.20, 0.75, 1.0]
  specular: 0.3
  shininess: 0.4
material:
  young_modulus: 3.0e9   # Pa, rigid PVC film
  damping: 0.01
  yield_strain: 0.002
  mass: 0.014
  friction: 0.5
