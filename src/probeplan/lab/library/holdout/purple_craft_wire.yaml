name: purple_craft_wire
description: "a length of purple anodised aluminium craft wire; bent, it stays bent"
geometry:
  shape: rod
  length: 0.280
  diameter: 0.0035
appearance:
  rgba: [0.50, 0.20, 0.70, 1.0]
  specular: 0.7
  shininess: 0.8
material:
  young_modulus: 7.0e10  # Pa, aluminium
  damping: 0.01
  yield_strain: 0.0012   # soft-temper aluminium
  mass: 0.007
  friction: 0.4
