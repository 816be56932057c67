name: cord_b
geometry: {"shape": "rod", "length": 0.2, "diameter": 0.004}
appearance: {rgba: [0.2, 0.5, 0.9, 1]}
material: {"young_modulus": 8000000.0, "damping": 0.02, "yield_strain": 0, "poisson": 0.45, "mass": 0.003, "friction": 0.8}
