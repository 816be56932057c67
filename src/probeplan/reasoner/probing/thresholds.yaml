# Thresholds of the measured prober's decision tree (probeplan.reasoner.probing.measured).
# Written by: probeplan calibrate probing --seeds 1-10 --out /tmp/i10p_cal --workers 2 --install
# Seeds: 1, 2, 3, 4, 5, 6, 7, 8, 9, 10
# Date: 2026-12-15 05:07 UTC
# Fitted on the paper's 14 objects only (ground truth used to fit, never by the prober);
# each threshold is the middle of the widest gap between the two classes of its node.
thresholds:
  change_during: 0.0957
  residual: 0.3771
fit:
  change_during:
    threshold: 0.0957
    below: rigid
    above: deformed (bendable, foldable, compressible or plastic)
    lower_class_max: 0.0111
    upper_class_min: 0.1804
    margin: 0.1694
    errors: 0
    samples: 140
    by_dimension:
      1D:
        lower_class_max: 0.0111
        upper_class_min: 0.1804
      2D:
        lower_class_max: null
        upper_class_min: 0.4774
      3D:
        lower_class_max: 0.0054
        upper_class_min: 0.3119
  residual:
    threshold: 0.3771
    below: recovered (bendable, foldable or compressible)
    above: plastic
    lower_class_max: 0.0847
    upper_class_min: 0.6695
    margin: 0.5848
    errors: 0
    samples: 100
    by_dimension:
      1D:
        lower_class_max: 0.0847
        upper_class_min: 1.1713
      2D:
        lower_class_max: 0.027
        upper_class_min: 1.5388
      3D:
        lower_class_max: 0.0002
        upper_class_min: 0.6695
