name: clay_cube
description: "a cube of red modelling clay; pushed, it keeps the dent"
geometry: {shape: box, size: [0.050, 0.050, 0.050]}
appearance: {rgba: [0.78, 0.13, 0.10, 1.0], specular: 0.1, shininess: 0.1}
material:
  young_modulus: 3.0e5   # Pa, plasticine
  damping: 0.002
  yield_strain: 0.01
  poisson: 0.4
  mass: 0.21             # 1700 kg/m^3
  friction: 0.9
