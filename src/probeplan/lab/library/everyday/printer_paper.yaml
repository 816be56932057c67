name: printer_paper
description: "a sheet of blue 80 g/m^2 printer paper, A5; folded and creased, it keeps its fold"
geometry: {shape: sheet, length: 0.210, width: 0.148, thickness: 0.0001}
appearance: {rgba: [0.25, 0.45, 0.90, 1.0], specular: 0.05, shininess: 0.05}
material:
  young_modulus: 4.0e9   # Pa, office paper along the grain
  damping: 0.02
  yield_strain: 0.004    # creases past about 0.4 % outer-fibre strain
  poisson: 0.3
  mass: 0.0025           # 80 g/m^2
  friction: 0.5
