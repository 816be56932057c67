# The paper's 14 objects (Fig. 5 and Table 1). Names and what they are; no labels here.
# Ground truth lives in ground_truth.yaml and is read only for scoring.
objects:
  - {index: 1, name: red_3D_cuboid, spec: paper_01, description: clay block that stays squashed}
  - {index: 2, name: white_3D_cuboid, spec: paper_02, description: hard white block}
  - {index: 3, name: yellow_3D_cuboid, spec: paper_03, description: yellow sponge}
  - {index: 4, name: blue_3D_cylinder, spec: paper_04, description: hard blue cylinder}
  - {index: 5, name: white_3D_cylinder, spec: paper_05, description: white foam cylinder}
  - {index: 6, name: blue_2D_rectangle, spec: paper_06, description: sheet of blue paper that keeps a crease}
  - {index: 7, name: yellow_2D_rectangle, spec: paper_07, description: yellow cloth}
  - {index: 8, name: transparent_2D_circle, spec: paper_08, description: transparent plastic film disc}
  - {index: 9, name: beige_1D_line, spec: paper_09, description: wooden stick}
  - {index: 10, name: black_1D_line, spec: paper_10, description: black cable}
  - {index: 11, name: gray_1D_line, spec: paper_11, description: gray wire that keeps its bend}
  - {index: 12, name: red_3D_polyhedron, spec: paper_12, description: red foam polyhedron}
  - {index: 13, name: brown_3D_cylinder, spec: paper_13, description: brown foam cylinder}
  - {index: 14, name: green_3D_cylinder, spec: paper_14, description: hard green cylinder}
lookalikes:
  - {index: A, name: white_3D_cylinder, spec: lookalike_A, description: white cylinder that looks like object 5 but does not deform}
  - {index: B, name: white_3D_cylinder, spec: lookalike_B, description: white cylinder that looks like object 5 but stays squashed}
  - {index: C, name: yellow_2D_rectangle, spec: lookalike_C, description: yellow sheet that looks like object 7 but keeps a crease}
