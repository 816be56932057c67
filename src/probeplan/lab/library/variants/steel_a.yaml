name: steel_a
geometry: {"shape": "rod", "length": 0.3, "diameter": 0.008}
appearance: {rgba: [0.6, 0.6, 0.62, 1]}
material: {"young_modulus": 200000000000.0, "damping": 0.001, "yield_strain": 0.0015, "poisson": 0.29, "mass": 0.118, "friction": 0.5}
