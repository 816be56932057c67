name: clay_b
geometry: {"shape": "box", "size": [0.06, 0.06, 0.06]}
appearance: {rgba: [0.3, 0.6, 0.8, 1]}
material: {"young_modulus": 200000.0, "damping": 0.002, "yield_strain": 0.02, "poisson": 0.4, "mass": 0.367, "friction": 0.9}
