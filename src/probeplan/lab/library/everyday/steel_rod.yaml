name: steel_rod
description: "a steel rod, 1 cm thick"
geometry: {shape: rod, length: 0.250, diameter: 0.010}
appearance: {rgba: [0.62, 0.63, 0.66, 1.0], specular: 0.8, shininess: 0.8}
material:
  young_modulus: 2.0e11  # Pa
  damping: 0.001
  yield_strain: 0.0015   # yield about 300 MPa
  poisson: 0.29
  mass: 0.154            # 7850 kg/m^3
  friction: 0.5
