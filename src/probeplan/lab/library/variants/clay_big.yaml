name: clay_big
geometry: {"shape": "box", "size": [0.1, 0.1, 0.08]}
appearance: {rgba: [0.6, 0.5, 0.4, 1]}
material: {"young_modulus": 500000.0, "damping": 0.002, "yield_strain": 0.01, "poisson": 0.4, "mass": 1.36, "friction": 0.9}
