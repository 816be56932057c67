name: look_foam
geometry: {"shape": "cylinder", "radius": 0.025, "height": 0.06}
appearance: {rgba: [0.9, 0.9, 0.1, 1]}
material: {"young_modulus": 20000.0, "damping": 0.05, "yield_strain": 0, "poisson": 0.35, "mass": 0.0035, "friction": 0.9}
