name: cloth_big
geometry: {"shape": "sheet", "length": 0.4, "width": 0.4, "thickness": 0.0003}
appearance: {rgba: [0.9, 0.9, 0.9, 1]}
material: {"young_modulus": 200000.0, "damping": 0.05, "yield_strain": 0, "poisson": 0.3, "mass": 0.029, "friction": 0.9}
