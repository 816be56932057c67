name: lookalike_foam
description: "a white foam cylinder; pushed, it springs back"
geometry: {shape: cylinder, radius: 0.030, height: 0.070}
appearance: {rgba: [0.93, 0.93, 0.90, 1.0], specular: 0.1, shininess: 0.1}
material:
  young_modulus: 8.0e3   # Pa, PU foam
  damping: 0.05
  yield_strain: 0
  poisson: 0.35
  mass: 0.005
  friction: 0.9
