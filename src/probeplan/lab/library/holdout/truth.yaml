# Ground truth of the objects in this directory, for scoring only (no prober reads it).
# Written with the spec files after the last calibration of the measured prober
# (thresholds.yaml, 2026-12-13 19:08 UTC), and never used to choose anything.
labels:
  orange_silicone_tube: is_bendable
  purple_craft_wire: is_plastic
  green_foil_card: is_plastic
  red_silicone_mat: is_foldable
  brown_wood_cube: is_rigid
  white_putty_cylinder: is_plastic
  red_foam_cone: is_compressible
