name: lookalike_dough
description: "a white play-dough cylinder; pushed, it stays squashed"
geometry: {shape: cylinder, radius: 0.030, height: 0.070}
appearance: {rgba: [0.93, 0.93, 0.90, 1.0], specular: 0.1, shininess: 0.1}
material:
  young_modulus: 5.0e4   # Pa, salt dough
  damping: 0.003
  yield_strain: 0.02
  poisson: 0.35
  mass: 0.27
  friction: 0.9
