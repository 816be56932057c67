# Ground truth of the variant objects in this directory, for scoring only (no prober reads it).
# Everyday objects written again with other sizes, textbook values and colours (blues and cyans among them),
# to look for what the lab and the prober get wrong; never used to tune the prober.
labels:
  cord_a: is_bendable
  cord_b: is_bendable
  hose_a: is_bendable
  hose_b: is_bendable
  lead_a: is_plastic
  lead_b: is_plastic
  sponge_a: is_compressible
  sponge_b: is_compressible
  foam_a: is_compressible
  clay_a: is_plastic
  clay_b: is_plastic
  pine_a: is_rigid
  steel_a: is_rigid
  steel_b: is_rigid
  napkin_a: is_foldable
  napkin_b: is_foldable
  neoprene_a: is_foldable
  neoprene_b: is_foldable
  look_hard: is_rigid
  look_foam: is_compressible
  look_dough: is_plastic
  steel_long: is_rigid
  lead_long: is_plastic
  copper_wire: is_plastic
  dowel: is_rigid
  cord_short: is_bendable
  clay_big: is_plastic
  foam_big: is_compressible
  sponge_big: is_compressible
  cloth_big: is_foldable
  neoprene_big: is_foldable
  rubber_thin: is_foldable
  pine_big: is_rigid
  look_hard_big: is_rigid
  look_foam_big: is_compressible
  look_dough_big: is_plastic
