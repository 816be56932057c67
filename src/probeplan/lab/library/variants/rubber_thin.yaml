name: rubber_thin
geometry: {"shape": "sheet", "length": 0.2, "width": 0.15, "thickness": 0.0005}
appearance: {rgba: [0.2, 0.75, 0.8, 1]}
material: {"young_modulus": 2000000.0, "damping": 0.03, "yield_strain": 0, "poisson": 0.45, "mass": 0.0165, "friction": 0.9}
