name: hose_a
geometry: {"shape": "rod", "length": 0.25, "diameter": 0.025}
appearance: {rgba: [0.1, 0.6, 0.2, 1]}
material: {"young_modulus": 5000000.0, "damping": 0.03, "yield_strain": 0, "poisson": 0.4, "mass": 0.08, "friction": 0.8}
