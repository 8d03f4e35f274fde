# `hydrajax verify --uncertainty` file: the default rig (model.md §15) restricted to the corner
# where the committed robust EFABC fell into a 50 Hz limit cycle on the 1,000-rig whole-range
# verify (experiments/results/verify_robust_efabc_seed20261222/, seed 20261222: t_s 9.99 s on
# #328 and #780, bulk modulus x0.72 and load stiffness x0.58-0.75).  Every other range is the default.  Under the default uniform draws
# this corner is (0.1 / 0.6) x (0.3 / 1.5) = 3.3 % of the rigs (experiments/corner_verify.py).
uncertainty:
  beta_scale: [0.7, 0.8]
  stiffness_scale: [0.5, 0.8]
