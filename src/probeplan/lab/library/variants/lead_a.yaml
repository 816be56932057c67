name: lead_a
geometry: {"shape": "rod", "length": 0.3, "diameter": 0.002}
appearance: {rgba: [0.4, 0.4, 0.45, 1]}
material: {"young_modulus": 16000000000.0, "damping": 0.01, "yield_strain": 0.0003, "poisson": 0.44, "mass": 0.0107, "friction": 0.5}
