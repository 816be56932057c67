# Ground truth of the foils in this directory, for scoring only (no prober reads it).
# Household aluminium foil is 10-25 um thick; annealed foil keeps a fold it is given.
labels:
  foil10_20x15: is_plastic
  foil10_25x20: is_plastic
  foil10_30x30: is_plastic
  foil10_35x25: is_plastic
  foil12_20x15: is_plastic
  foil12_25x20: is_plastic
  foil12_30x30: is_plastic
  foil12_35x25: is_plastic
  foil16_20x15: is_plastic
  foil16_25x20: is_plastic
  foil16_30x30: is_plastic
  foil16_35x25: is_plastic
  foil20_20x15: is_plastic
  foil20_25x20: is_plastic
  foil20_30x30: is_plastic
  foil20_35x25: is_plastic
  foil24_20x15: is_plastic
  foil24_25x20: is_plastic
  foil24_30x30: is_plastic
  foil24_35x25: is_plastic
