schema: hydrajax.gains/v1
controller: eabc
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
frontend:
  dc_anchor_rad_per_s: 30.0
  prefilter_tau_x_p_s: 0.002
  prefilter_tau_p_s: 0.002
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:56:29Z'
  source: 'robust_start preset, options.estimator_lines: fitted'
metrics: {}
