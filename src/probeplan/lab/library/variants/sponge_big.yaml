name: sponge_big
geometry: {"shape": "box", "size": [0.15, 0.1, 0.05]}
appearance: {rgba: [0.3, 0.85, 0.95, 1]}
material: {"model": "flex", "young_modulus": 20000.0, "damping": 0.04, "yield_strain": 0, "poisson": 0.25, "mass": 0.024, "friction": 1.0}
