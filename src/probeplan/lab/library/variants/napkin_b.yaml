name: napkin_b
geometry: {"shape": "sheet", "length": 0.25, "width": 0.25, "thickness": 0.001}
appearance: {rgba: [0.2, 0.3, 0.9, 1]}
material: {"young_modulus": 300000.0, "damping": 0.05, "yield_strain": 0, "poisson": 0.3, "mass": 0.025, "friction": 0.9}
