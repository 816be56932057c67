name: neoprene_a
geometry: {"shape": "sheet", "length": 0.3, "width": 0.2, "thickness": 0.002}
appearance: {rgba: [0.1, 0.1, 0.1, 1]}
material: {"young_modulus": 1000000.0, "damping": 0.03, "yield_strain": 0, "poisson": 0.4, "mass": 0.148, "friction": 0.9}
