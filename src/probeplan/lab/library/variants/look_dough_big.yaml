name: look_dough_big
geometry: {"shape": "cylinder", "radius": 0.04, "height": 0.1}
appearance: {rgba: [0.2, 0.6, 0.9, 1]}
material: {"young_modulus": 50000.0, "damping": 0.003, "yield_strain": 0.02, "poisson": 0.35, "mass": 0.6, "friction": 0.9}
