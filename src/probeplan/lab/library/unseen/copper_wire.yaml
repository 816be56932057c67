name: copper_wire
description: "a bare copper wire, soft-annealed"
geometry:
  shape: rod
  length: 0.220
  diameter: 0.003
appearance:
  rgba: [0.72, 0.42, 0.20, 1.0]
  specular: 0.8
  shininess: 0.8
material:
  young_modulus: 1.1e11  # Pa, copper
  damping: 0.01
  yield_strain: 0.0006   # annealed copper yields early
  mass: 0.014
  friction: 0.4
