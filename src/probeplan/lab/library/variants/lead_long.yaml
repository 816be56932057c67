name: lead_long
geometry: {"shape": "rod", "length": 0.4, "diameter": 0.002}
appearance: {rgba: [0.35, 0.35, 0.4, 1]}
material: {"young_modulus": 16000000000.0, "damping": 0.01, "yield_strain": 0.0004, "poisson": 0.44, "mass": 0.0143, "friction": 0.5}
