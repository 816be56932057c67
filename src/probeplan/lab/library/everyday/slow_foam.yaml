name: slow_foam
description: "a block of white memory foam; pushed, it recovers slowly"
geometry: {shape: box, size: [0.100, 0.080, 0.060]}
appearance: {rgba: [0.95, 0.95, 0.90, 1.0], specular: 0.05, shininess: 0.05}
material:
  young_modulus: 4.0e3   # Pa, viscoelastic PU foam
  damping: 0.12          # slow to recover
  yield_strain: 0
  poisson: 0.2
  mass: 0.029            # 60 kg/m^3
  friction: 1.0
