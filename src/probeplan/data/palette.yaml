# Named colours for object names (the `color` part of color_dimension_shape).
#
# Each colour lists one or more reference appearances as sRGB 0-255. An object's
# colour is the reference nearest to its measured top-view colour in CIE Lab,
# with lightness weighted by `lightness_weight` (< 1: shading and exposure change
# lightness far more than hue). Names must be lower-case letters only.
#
# `transparent` has no reference colour: an object is transparent when the table
# shows through it, i.e. its pixels I are the empty-table pixels B behind them seen
# through a neutral tint, I = a*B + b, with the table still contributing a share `a`.
# An opaque object is not explained that way (its pixels do not follow the table's),
# or only with a near 0.
lightness_weight: 0.5
transparent:
  min_table_share: 0.2      # a at least this …
  max_table_share: 0.95     # … and at most this (above: the table itself)
  max_residual: 0.02        # RMS misfit of I = a*B + b on the 70 % best-fitting pixels, as a share of the
                            # RMS of I - B (measured: a clear film 0.002-0.003; an opaque pink sheet on the
                            # magenta table 0.037-0.119)
colors:
  black:  [[20, 20, 20], [45, 45, 45]]
  gray:   [[110, 110, 110], [150, 150, 150], [185, 185, 185]]
  white:  [[250, 250, 250], [232, 232, 232]]
  red:    [[200, 30, 30], [150, 20, 25], [230, 60, 50]]
  orange: [[240, 130, 20], [210, 110, 30]]
  yellow: [[235, 210, 30], [200, 180, 40], [245, 230, 90]]
  beige:  [[225, 200, 160], [200, 175, 135], [235, 220, 185]]
  brown:  [[130, 80, 40], [100, 60, 30], [155, 100, 60]]
  green:  [[40, 160, 60], [30, 110, 40], [110, 190, 80]]
  cyan:   [[40, 190, 200], [30, 150, 160]]
  blue:   [[30, 70, 200], [20, 40, 140], [70, 120, 220]]
  purple: [[120, 50, 160], [90, 40, 120], [170, 100, 200], [135, 60, 220]]
  pink:   [[235, 130, 170], [220, 90, 140]]
