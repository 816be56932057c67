name: sponge_a
geometry: {"shape": "box", "size": [0.1, 0.07, 0.04]}
appearance: {rgba: [0.95, 0.85, 0.2, 1]}
material: {"model": "flex", "young_modulus": 30000.0, "damping": 0.04, "yield_strain": 0, "poisson": 0.25, "mass": 0.0112, "friction": 1.0}
