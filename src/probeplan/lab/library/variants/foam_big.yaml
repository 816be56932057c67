name: foam_big
geometry: {"shape": "box", "size": [0.2, 0.15, 0.1]}
appearance: {rgba: [0.95, 0.9, 0.6, 1]}
material: {"young_modulus": 5000.0, "damping": 0.05, "yield_strain": 0, "poisson": 0.2, "mass": 0.09, "friction": 1.0}
