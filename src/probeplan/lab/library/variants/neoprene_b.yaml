name: neoprene_b
geometry: {"shape": "sheet", "length": 0.2, "width": 0.15, "thickness": 0.005}
appearance: {rgba: [0.3, 0.3, 0.3, 1]}
material: {"young_modulus": 5000000.0, "damping": 0.03, "yield_strain": 0, "poisson": 0.4, "mass": 0.185, "friction": 0.9}
