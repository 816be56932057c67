name: cord_short
geometry: {"shape": "rod", "length": 0.1, "diameter": 0.003}
appearance: {rgba: [0.9, 0.1, 0.5, 1]}
material: {"young_modulus": 10000000.0, "damping": 0.02, "yield_strain": 0, "poisson": 0.45, "mass": 0.00085, "friction": 0.8}
