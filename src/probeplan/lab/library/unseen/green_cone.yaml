name: green_cone
description: "a green hard-plastic traffic cone toy"
geometry:
  shape: cone
  radius: 0.032
  height: 0.085
appearance:
  rgba: [0.20, 0.70, 0.30, 1.0]
  specular: 0.4
  shininess: 0.5
material:
  rigid: true
  mass: 0.06
  friction: 0.7
