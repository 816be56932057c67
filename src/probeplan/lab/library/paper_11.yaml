name: paper_11
description: "gray_1D_line: a soft metal wire that keeps its bend"
geometry:
  shape: rod
  length: 0.250
  diameter: 0.004
appearance:
  rgba: [0.55, 0.56, 0.58, 1.0]
  specular: 0.7
  shininess: 0.8
material:
  young_modulus: 1.0e11  # Pa, annealed copper
  damping: 0.01
  yield_strain: 0.0008
  mass: 0.028
  friction: 0.4
