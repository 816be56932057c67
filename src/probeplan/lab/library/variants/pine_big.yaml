name: pine_big
geometry: {"shape": "box", "size": [0.15, 0.1, 0.05]}
appearance: {rgba: [0.8, 0.65, 0.4, 1]}
material: {"young_modulus": 10000000000.0, "damping": 0.002, "yield_strain": 0.004, "poisson": 0.35, "mass": 0.34, "friction": 0.6}
