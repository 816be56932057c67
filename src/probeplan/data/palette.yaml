# Named colours for object names (the `color` part of color_dimension_shape).
#
# Each colour lists one or more reference appearances as sRGB 0-255. An object's
# colour is the reference nearest to its measured top-view colour in CIE Lab,
# with lightness weighted by `lightness_weight` (< 1: shading and exposure change
# lightness far more than hue). Names must be lower-case letters only.
#
# `transparent` has no reference colour: an object is transparent when it changes
# the empty-table image only faintly (see `transparent` below), whatever its tint.
lightness_weight: 0.5
transparent:
  # median colour distance |I - B| / 255 between the object's pixels and the empty
  # table at the same pixels; opaque objects on a contrasting table are far above this.
  max_table_difference: 0.16
colors:
  black:  [[20, 20, 20], [45, 45, 45]]
  gray:   [[128, 128, 128], [95, 95, 95], [165, 165, 165]]
  white:  [[245, 245, 245], [215, 215, 215]]
  red:    [[200, 30, 30], [150, 20, 25], [230, 60, 50]]
  orange: [[240, 130, 20], [210, 110, 30]]
  yellow: [[235, 210, 30], [200, 180, 40], [245, 230, 90]]
  beige:  [[225, 200, 160], [200, 175, 135], [235, 220, 185]]
  brown:  [[130, 80, 40], [100, 60, 30], [155, 100, 60]]
  green:  [[40, 160, 60], [30, 110, 40], [110, 190, 80]]
  cyan:   [[40, 190, 200], [30, 150, 160]]
  blue:   [[30, 70, 200], [20, 40, 140], [70, 120, 220]]
  purple: [[120, 50, 160], [90, 40, 120], [170, 100, 200]]
  pink:   [[235, 130, 170], [220, 90, 140]]
