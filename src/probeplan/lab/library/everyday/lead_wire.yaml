name: lead_wire
description: "a length of lead wire; bent, it stays bent"
geometry: {shape: rod, length: 0.220, diameter: 0.003}
appearance: {rgba: [0.45, 0.46, 0.49, 1.0], specular: 0.4, shininess: 0.4}
material:
  young_modulus: 1.6e10  # Pa, pure lead
  damping: 0.01
  yield_strain: 0.0004   # yield about 6 MPa
  poisson: 0.44
  mass: 0.0176           # 11340 kg/m^3
  friction: 0.5
