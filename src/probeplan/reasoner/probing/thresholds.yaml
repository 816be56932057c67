# Thresholds of the measured prober's decision tree (probeplan.reasoner.probing.measured).
# Written by: probeplan calibrate probing --seeds 1-10 --out /tmp/calibrate-probing --workers 2 --install
# Seeds: 1, 2, 3, 4, 5, 6, 7, 8, 9, 10
# Date: 2026-12-13 19:08 UTC
# Fitted on the paper's 14 objects only (ground truth used to fit, never by the prober);
# each threshold is the middle of the widest gap between the two classes of its node.
thresholds:
  change_during: 0.0852
  residual: 0.3503
fit:
  change_during:
    threshold: 0.0852
    below: rigid
    above: deformed (bendable, foldable, compressible or plastic)
    lower_class_max: 0.0054
    upper_class_min: 0.165
    margin: 0.1597
    errors: 0
    samples: 140
    by_dimension:
      1D:
        lower_class_max: 0.0011
        upper_class_min: 0.165
      2D:
        lower_class_max: null
        upper_class_min: 0.4774
      3D:
        lower_class_max: 0.0054
        upper_class_min: 0.3119
  residual:
    threshold: 0.3503
    below: recovered (bendable, foldable or compressible)
    above: plastic
    lower_class_max: 0.0311
    upper_class_min: 0.6695
    margin: 0.6384
    errors: 0
    samples: 100
    by_dimension:
      1D:
        lower_class_max: 0.0311
        upper_class_min: 1.1855
      2D:
        lower_class_max: 0.027
        upper_class_min: 1.5388
      3D:
        lower_class_max: 0.0002
        upper_class_min: 0.6695
