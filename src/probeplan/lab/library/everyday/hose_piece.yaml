name: hose_piece
description: "a short green piece of garden hose, 2 cm thick; bent, it straightens again"
geometry: {shape: rod, length: 0.180, diameter: 0.020}
appearance: {rgba: [0.20, 0.60, 0.20, 1.0], specular: 0.3, shininess: 0.3}
material:
  young_modulus: 8.0e6   # Pa, plasticised PVC; a tube as a solid rod of the same bending stiffness
  damping: 0.03
  yield_strain: 0
  poisson: 0.4
  mass: 0.040            # a tube with its bore, about 700 kg/m^3 over the outer volume
  friction: 0.8
