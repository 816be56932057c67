name: cord_a
geometry: {"shape": "rod", "length": 0.3, "diameter": 0.006}
appearance: {rgba: [0.9, 0.5, 0.1, 1]}
material: {"young_modulus": 25000000.0, "damping": 0.02, "yield_strain": 0, "poisson": 0.45, "mass": 0.0102, "friction": 0.8}
