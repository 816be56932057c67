# Ground truth of the flex examples in this directory, for scoring only (no prober reads it).
# Every spec here uses the flex material model (material.model: flex).
labels:
  flex_cloth: is_foldable
  flex_felt_disc: is_foldable
  flex_paper: is_plastic
  flex_foam_block: is_compressible
  flex_foam_cylinder: is_compressible
  flex_clay_block: is_plastic
