name: pine_block
description: "a pine wood block"
geometry: {shape: box, size: [0.090, 0.060, 0.040]}
appearance: {rgba: [0.82, 0.66, 0.42, 1.0], specular: 0.1, shininess: 0.2}
material:
  young_modulus: 1.0e10  # Pa, along the grain
  damping: 0.002
  yield_strain: 0.004
  poisson: 0.35
  mass: 0.097            # 450 kg/m^3
  friction: 0.6
