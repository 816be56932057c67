# Thresholds of the measured prober's decision tree (probeplan.reasoner.probing.measured).
# Written by: probeplan calibrate probing --seeds 1-10 --out /tmp/calibrate-probing --workers 2 --install
# Seeds: 1, 2, 3, 4, 5, 6, 7, 8, 9, 10
# Date: 2026-12-13 17:30 UTC
# Fitted on the paper's 14 objects only (ground truth used to fit, never by the prober);
# each threshold is the middle of the widest gap between the two classes of its node.
# Not fitted (the lab failed): object 6 seed 2: only 1 of the 2 grippers closed on the object
# Not fitted (the lab failed): object 14 seed 2: simulation of green_3D_cylinder became unstable during push at t=3.18 s: a contact penetrated 6.3 mm (limit 6.0 mm)
# Not fitted (the lab failed): object 7 seed 4: only 1 of the 2 grippers closed on the object
# Not fitted (the lab failed): object 6 seed 5: only 1 of the 2 grippers closed on the object
# Not fitted (the lab failed): object 14 seed 7: simulation of green_3D_cylinder became unstable during push at t=3.18 s: a contact penetrated 6.3 mm (limit 6.0 mm)
# Not fitted (the lab failed): object 7 seed 8: only 1 of the 2 grippers closed on the object
thresholds:
  change_during: 0.0576
  residual: 0.3571
fit:
  change_during:
    threshold: 0.0576
    below: rigid
    above: deformed (bendable, foldable, compressible or plastic)
    lower_class_max: 0.0067
    upper_class_min: 0.1086
    margin: 0.1018
    errors: 0
    samples: 134
    by_dimension:
      1D:
        lower_class_max: 0.0011
        upper_class_min: 0.1086
      2D:
        lower_class_max: null
        upper_class_min: 0.4603
      3D:
        lower_class_max: 0.0067
        upper_class_min: 0.3121
  residual:
    threshold: 0.3571
    below: recovered (bendable, foldable or compressible)
    above: plastic
    lower_class_max: 0.0448
    upper_class_min: 0.6695
    margin: 0.6247
    errors: 0
    samples: 96
    by_dimension:
      1D:
        lower_class_max: 0.0448
        upper_class_min: 0.7648
      2D:
        lower_class_max: 0.0044
        upper_class_min: 0.7813
      3D:
        lower_class_max: 0.038
        upper_class_min: 0.6695
