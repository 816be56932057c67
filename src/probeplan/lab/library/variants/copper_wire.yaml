name: copper_wire
geometry: {"shape": "rod", "length": 0.3, "diameter": 0.003}
appearance: {rgba: [0.8, 0.45, 0.2, 1]}
material: {"young_modulus": 120000000000.0, "damping": 0.01, "yield_strain": 0.0006, "poisson": 0.34, "mass": 0.019, "friction": 0.5}
