# Thresholds of the measured prober's decision tree (probeplan.reasoner.probing.measured).
# Written by: probeplan calibrate probing --seeds 1-10 --out /tmp/calibrate-probing --workers 2 --install
# Seeds: 1, 2, 3, 4, 5, 6, 7, 8, 9, 10
# Date: 2026-12-13 18:08 UTC
# Fitted on the paper's 14 objects only (ground truth used to fit, never by the prober);
# each threshold is the middle of the widest gap between the two classes of its node.
thresholds:
  change_during: 0.0686
  residual: 0.3535
fit:
  change_during:
    threshold: 0.0686
    below: rigid
    above: deformed (bendable, foldable, compressible or plastic)
    lower_class_max: 0.0055
    upper_class_min: 0.1316
    margin: 0.1261
    errors: 0
    samples: 140
    by_dimension:
      1D:
        lower_class_max: 0.0012
        upper_class_min: 0.1316
      2D:
        lower_class_max: null
        upper_class_min: 0.4593
      3D:
        lower_class_max: 0.0055
        upper_class_min: 0.3121
  residual:
    threshold: 0.3535
    below: recovered (bendable, foldable or compressible)
    above: plastic
    lower_class_max: 0.0375
    upper_class_min: 0.6695
    margin: 0.6319
    errors: 0
    samples: 100
    by_dimension:
      1D:
        lower_class_max: 0.0336
        upper_class_min: 1.0295
      2D:
        lower_class_max: 0.0046
        upper_class_min: 0.7835
      3D:
        lower_class_max: 0.0375
        upper_class_min: 0.6695
