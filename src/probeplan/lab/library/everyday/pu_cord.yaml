name: pu_cord
description: "a yellow polyurethane cord; bent, it straightens again"
geometry: {shape: rod, length: 0.260, diameter: 0.005}
appearance: {rgba: [0.95, 0.85, 0.15, 1.0], specular: 0.2, shininess: 0.3}
material:
  young_modulus: 1.5e7   # Pa, polyurethane elastomer about 85 Shore A
  damping: 0.02
  yield_strain: 0
  poisson: 0.45
  mass: 0.0062           # 1200 kg/m^3
  friction: 0.8
