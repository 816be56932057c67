# Ground-truth property of each object, for scoring only. The reasoner never reads this file.
# Look-alikes (paper Fig. 8): A and B look like object 5, C looks like object 7.
labels:
  paper_01: {name: red_3D_cuboid, property: is_plastic}
  paper_02: {name: white_3D_cuboid, property: is_rigid}
  paper_03: {name: yellow_3D_cuboid, property: is_compressible}
  paper_04: {name: blue_3D_cylinder, property: is_rigid}
  paper_05: {name: white_3D_cylinder, property: is_compressible}
  paper_06: {name: blue_2D_rectangle, property: is_plastic}
  paper_07: {name: yellow_2D_rectangle, property: is_foldable}
  paper_08: {name: transparent_2D_circle, property: is_foldable}
  paper_09: {name: beige_1D_line, property: is_rigid}
  paper_10: {name: black_1D_line, property: is_bendable}
  paper_11: {name: gray_1D_line, property: is_plastic}
  paper_12: {name: red_3D_polyhedron, property: is_compressible}
  paper_13: {name: brown_3D_cylinder, property: is_compressible}
  paper_14: {name: green_3D_cylinder, property: is_rigid}
  lookalike_A: {name: white_3D_cylinder, property: is_rigid}
  lookalike_B: {name: white_3D_cylinder, property: is_plastic}
  lookalike_C: {name: yellow_2D_rectangle, property: is_plastic}
