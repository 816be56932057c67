# Ground truth of the objects in this directory, for scoring only (the prober never reads it).
# Written with the spec files, after the measured prober had been calibrated on the paper's objects.
labels:
  orange_ball: is_compressible
  green_cone: is_rigid
  white_towel: is_foldable
  copper_wire: is_plastic
  pink_pyramid: is_compressible
  purple_sheet: is_plastic
  gray_lid: is_rigid
  blue_tube: is_bendable
  yellow_clay_ball: is_plastic
