schema: hydrajax.gains/v1
controller: efabc
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: fitted
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 300.0
  k1_per_s: 10.0
  k2_per_s: 400.0
  lambda1: 0.001
  lambda2: 10.0
  tau_s: 0.01
  kappa: 0.05
  gamma: 1.0e-24
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 6.0e-06
  scale_de3_s_per_pa: 3.0e-07
  centres_e3: [-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 6.0]
  widths_e3: [0.8493218002880191, 0.8493218002880191, 0.8493218002880191, 0.8493218002880191, 0.8493218002880191,
    0.8493218002880191, 0.8493218002880191]
  centres_de3: [-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 6.0]
  widths_de3: [0.8493218002880191, 0.8493218002880191, 0.8493218002880191, 0.8493218002880191, 0.8493218002880191,
    0.8493218002880191, 0.8493218002880191]
  centres_u1: [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]
  centres_u2: [-1.0, -0.6666666666666667, -0.33333333333333337, 0.0, 0.33333333333333326, 0.6666666666666665,
    1.0]
  delta_k1_per_s: 2.0
  delta_k2_per_s: 100.0
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 30.0
  prefilter_tau_x_p_s: 0.002
  prefilter_tau_p_s: 0.002
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:52:41Z'
  source: 'robust_start preset, options.estimator_lines: fitted'
metrics: {}
