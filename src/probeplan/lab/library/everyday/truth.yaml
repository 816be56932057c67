# Ground truth of the everyday objects in this directory, for scoring only (no prober reads it).
# Written from textbook material values (see the comments in each file); never used to tune the prober.
labels:
  pu_cord: is_bendable
  hose_piece: is_bendable
  kitchen_foil: is_plastic
  lead_wire: is_plastic
  sponge_flex: is_compressible
  slow_foam: is_compressible
  clay_cube: is_plastic
  pine_block: is_rigid
  steel_rod: is_rigid
  large_napkin: is_foldable
  neoprene_sheet: is_foldable
  lookalike_hard: is_rigid
  lookalike_foam: is_compressible
  lookalike_dough: is_plastic
  printer_paper: is_plastic
  short_hose: is_bendable
