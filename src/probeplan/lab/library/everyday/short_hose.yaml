name: short_hose
description: "a 12 cm piece of green garden hose, 2 cm thick (six diameters long); bent, it straightens again"
geometry: {shape: rod, length: 0.120, diameter: 0.020}
appearance: {rgba: [0.10, 0.50, 0.15, 1.0], specular: 0.3, shininess: 0.3}
material:
  young_modulus: 6.0e6   # Pa, plasticised PVC; a tube as a solid rod of the same bending stiffness
  damping: 0.03
  yield_strain: 0
  poisson: 0.45
  mass: 0.030            # a tube with its bore, about 800 kg/m^3 over the outer volume
  friction: 0.8
