name: steel_b
geometry: {"shape": "rod", "length": 0.2, "diameter": 0.006}
appearance: {rgba: [0.5, 0.5, 0.55, 1]}
material: {"young_modulus": 200000000000.0, "damping": 0.001, "yield_strain": 0.0012, "poisson": 0.29, "mass": 0.0444, "friction": 0.5}
