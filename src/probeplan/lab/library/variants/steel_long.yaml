name: steel_long
geometry: {"shape": "rod", "length": 0.4, "diameter": 0.012}
appearance: {rgba: [0.55, 0.55, 0.6, 1]}
material: {"young_modulus": 200000000000.0, "damping": 0.001, "yield_strain": 0.0015, "poisson": 0.29, "mass": 0.355, "friction": 0.5}
