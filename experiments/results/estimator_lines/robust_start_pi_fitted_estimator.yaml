schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: fitted
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 300.0
  kp_ma_per_n: 0.0006
  ki_ma_per_n_s: 0.005
frontend:
  dc_anchor_rad_per_s: 30.0
  prefilter_tau_x_p_s: 0.002
  prefilter_tau_p_s: 0.002
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:59:47Z'
  source: 'robust_start preset, options.estimator_lines: fitted'
metrics: {}
