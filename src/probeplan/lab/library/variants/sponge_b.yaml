name: sponge_b
geometry: {"shape": "box", "size": [0.12, 0.08, 0.05]}
appearance: {rgba: [0.2, 0.8, 0.3, 1]}
material: {"model": "flex", "young_modulus": 10000.0, "damping": 0.04, "yield_strain": 0, "poisson": 0.25, "mass": 0.0144, "friction": 1.0}
