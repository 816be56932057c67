name: paper_08
description: "transparent_2D_circle: a disc of clear plastic film"
geometry:
  shape: disc
  diameter: 0.160
  thickness: 0.0004
appearance:
  rgba: [0.86, 0.93, 0.98, 0.35]
  specular: 0.8
  shininess: 0.9
material:
  young_modulus: 3.0e9   # Pa, polyester film
  damping: 0.01
  yield_strain: 0
  mass: 0.0100
  friction: 0.4
