name: foam_a
geometry: {"shape": "box", "size": [0.12, 0.12, 0.08]}
appearance: {rgba: [0.9, 0.3, 0.6, 1]}
material: {"young_modulus": 10000.0, "damping": 0.2, "yield_strain": 0, "poisson": 0.2, "mass": 0.058, "friction": 1.0}
