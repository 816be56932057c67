name: large_napkin
description: "a large white cotton napkin; folded, it lies flat again"
geometry: {shape: sheet, length: 0.320, width: 0.300, thickness: 0.0008}
appearance: {rgba: [0.95, 0.95, 0.92, 1.0], specular: 0.02, shininess: 0.02}
material:
  young_modulus: 5.0e5   # Pa, effective bending modulus of cotton cloth
  damping: 0.05
  yield_strain: 0
  poisson: 0.3
  mass: 0.031            # 400 kg/m^3 with its air, 320 g/m^2
  friction: 0.9
