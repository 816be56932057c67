name: neoprene_sheet
description: "a black neoprene sheet, 3 mm; folded, it lies flat again"
geometry: {shape: sheet, length: 0.240, width: 0.180, thickness: 0.003}
appearance: {rgba: [0.12, 0.12, 0.14, 1.0], specular: 0.2, shininess: 0.2}
material:
  young_modulus: 3.0e6   # Pa, about 55 Shore A
  damping: 0.03
  yield_strain: 0
  poisson: 0.4
  mass: 0.16             # 1230 kg/m^3
  friction: 0.9
