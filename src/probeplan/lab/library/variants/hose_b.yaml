name: hose_b
geometry: {"shape": "rod", "length": 0.15, "diameter": 0.016}
appearance: {rgba: [0.8, 0.8, 0.2, 1]}
material: {"young_modulus": 12000000.0, "damping": 0.03, "yield_strain": 0, "poisson": 0.4, "mass": 0.025, "friction": 0.8}
