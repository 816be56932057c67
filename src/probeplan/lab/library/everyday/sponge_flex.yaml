name: sponge_flex
description: "a yellow kitchen sponge, simulated as a flex solid; pushed, it springs back"
geometry: {shape: box, size: [0.110, 0.070, 0.035]}
appearance: {rgba: [0.96, 0.84, 0.12, 1.0], specular: 0.05, shininess: 0.05}
material:
  model: flex
  young_modulus: 1.5e4   # Pa, wet PU sponge
  poisson: 0.25
  damping: 0.04
  yield_strain: 0
  mass: 0.011            # 40 kg/m^3
  friction: 1.0
