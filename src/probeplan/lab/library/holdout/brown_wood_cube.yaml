name: brown_wood_cube
description: "a small brown wooden cube"
geometry:
  shape: box
  size: [0.045, 0.045, 0.045]
appearance:
  rgba: [0.50, 0.30, 0.14, 1.0]
  specular: 0.1
  shininess: 0.2
material:
  rigid: true
  mass: 0.060
  friction: 0.7
