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
  lambda1: 0.0010000000474974513
  lambda2: 10.0
  tau_s: 0.009999999776482582
  kappa: 0.05000000074505806
  gamma: 1.0000000195414814e-24
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 6.000000212225132e-06
  scale_de3_s_per_pa: 3.000000106112566e-07
  centres_e3: [-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 6.0]
  widths_e3: [0.8493217825889587, 0.8493217825889587, 0.8493217825889587, 0.8493217825889587, 0.8493217825889587,
    0.8493217825889587, 0.8493217825889587]
  centres_de3: [-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 6.0]
  widths_de3: [0.8493217825889587, 0.8493217825889587, 0.8493217825889587, 0.8493217825889587, 0.8493217825889587,
    0.8493217825889587, 0.8493217825889587]
  centres_u1: [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]
  centres_u2: [-1.0, -0.6666666865348816, -0.3333333432674408, 0.0, 0.3333333432674408, 0.6666666865348816,
    1.0]
  delta_k1_per_s: 2.0
  delta_k2_per_s: 100.0
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 30.0
  prefilter_tau_x_p_s: 0.0020000000949949026
  prefilter_tau_p_s: 0.0020000000949949026
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:06:28Z'
  source: 'robust_start preset, options.estimator_lines: fitted'
metrics: {}
