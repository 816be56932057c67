# Ground truth of the limp cloths in this directory, for scoring only (no prober reads it).
# Large, thin cloths written to find where the chain model stops representing a sheet; they were used to set
# the bound past which the lab simulates a sheet as a flex (lab/ranges.py, LIMP_SHEET_RATIO), so they are
# not held out. The variant cloth_big (library/variants/) found the problem.
labels:
  cloth40: is_foldable
  silk40: is_foldable
  scarf35: is_foldable
  towel40: is_foldable
  napkin38: is_foldable
