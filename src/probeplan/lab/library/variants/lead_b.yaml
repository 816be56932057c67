name: lead_b
geometry: {"shape": "rod", "length": 0.2, "diameter": 0.005}
appearance: {rgba: [0.35, 0.35, 0.4, 1]}
material: {"young_modulus": 16000000000.0, "damping": 0.01, "yield_strain": 0.0004, "poisson": 0.44, "mass": 0.0445, "friction": 0.5}
