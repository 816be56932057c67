name: clay_a
geometry: {"shape": "box", "size": [0.04, 0.04, 0.04]}
appearance: {rgba: [0.7, 0.4, 0.2, 1]}
material: {"young_modulus": 1000000.0, "damping": 0.002, "yield_strain": 0.005, "poisson": 0.4, "mass": 0.109, "friction": 0.9}
