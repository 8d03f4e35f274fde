# `hydrajax verify --uncertainty` file: the default rig (model.md §15) restricted to the corner
# where robust EFABC's overshoot failures gathered in the training-precision study
# (experiments/results/training_precision/: every verify rig over 5 % lay at 240-3,240 m with
# load stiffness x1.1-2.0).  Every other range is
# the default.  Under the default uniform draws this corner is (3500 / 11000) x (0.9 / 1.5) =
# 19.1 % of the rigs (experiments/corner_verify.py).
uncertainty:
  depth_m: [0.0, 3500.0]
  stiffness_scale: [1.1, 2.0]
