name: gray_lid
description: "a round gray lid of hard plastic"
geometry:
  shape: disc
  diameter: 0.120
  thickness: 0.004
appearance:
  rgba: [0.50, 0.52, 0.55, 1.0]
  specular: 0.3
  shininess: 0.4
material:
  rigid: true
  mass: 0.040
  friction: 0.6
