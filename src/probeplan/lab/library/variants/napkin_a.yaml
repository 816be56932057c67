name: napkin_a
geometry: {"shape": "sheet", "length": 0.4, "width": 0.4, "thickness": 0.0005}
appearance: {rgba: [0.9, 0.2, 0.2, 1]}
material: {"young_modulus": 1000000.0, "damping": 0.05, "yield_strain": 0, "poisson": 0.3, "mass": 0.032, "friction": 0.9}
