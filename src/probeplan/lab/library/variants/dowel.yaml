name: dowel
geometry: {"shape": "rod", "length": 0.3, "diameter": 0.01}
appearance: {rgba: [0.85, 0.7, 0.45, 1]}
material: {"young_modulus": 10000000000.0, "damping": 0.002, "yield_strain": 0.005, "poisson": 0.3, "mass": 0.0141, "friction": 0.6}
