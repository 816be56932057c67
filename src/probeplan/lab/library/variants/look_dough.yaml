name: look_dough
geometry: {"shape": "cylinder", "radius": 0.025, "height": 0.06}
appearance: {rgba: [0.9, 0.9, 0.1, 1]}
material: {"young_modulus": 100000.0, "damping": 0.003, "yield_strain": 0.015, "poisson": 0.35, "mass": 0.16, "friction": 0.9}
