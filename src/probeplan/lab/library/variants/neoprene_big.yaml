name: neoprene_big
geometry: {"shape": "sheet", "length": 0.4, "width": 0.3, "thickness": 0.004}
appearance: {rgba: [0.05, 0.3, 0.7, 1]}
material: {"young_modulus": 3000000.0, "damping": 0.03, "yield_strain": 0, "poisson": 0.4, "mass": 0.59, "friction": 0.9}
