# Calibrated by hydrajax calibrate from 3 log(s) at 0 m: fluid.beta_e_scale, valve.k_q, cylinder.f_coulomb_n, cylinder.stiffness_n_per_m.
# Start: /work/main/experiments/results/calibration/nominal.yaml.  The calibration: record holds the logs' hashes, standard errors, correlations and cost before / after.
schema: hydrajax.rig/v1
name: nominal rig (Table 2, v_s 3 mm/s)
fluid:
  beta_e_scale: 0.7993155501962168
  temperature_c: 2.0
line:
  diameter_m: 0.004
  length_m: 3.474
  n_modes: 6
  modal_method: fitted
cylinder:
  a1_m2: 0.002375
  a2_m2: 0.001885
  v10_m3: 7.55e-05
  v20_m3: 7.55e-05
  c_internal_m3_per_s_pa: 0.0
  c_external_m3_per_s_pa: 0.0
  mass_kg: 17.8
  damping_n_s_per_m: 25.0
  stiffness_n_per_m: 59860405.973758645
  f_coulomb_n: 124.9039315920866
  v_coulomb_m_per_s: 0.003
  b_load_n_s_per_m: 0.0
  f_external_n: 0.0
valve:
  tau_v_s: 0.0009363295880149813
  k_i_m_per_ma: 6.0e-06
  k_q: 0.0004984630652205855
  p_supply_pa: 15000000.0
  p_return_pa: 0.0
  dp_transition_pa: 10000.0
  u_max_ma: 10.0
sensors:
  noise_x_p_m: 0.0
  noise_p_pa: 0.0
  quant_x_p_m: 0.0
  quant_p_pa: 0.0
  filter_tau_x_p_s: 0.0
  filter_tau_p_s: 0.0
sampling:
  ts_s: 0.01
calibration:
  source: hydrajax calibrate
  depth_m: 0.0
  logs:
  - file: /work/main/experiments/results/calibration/steps.csv
    hash: sha256:afc3fd85a14d90bdff0a3397f9097bb5e16689613d503faeb289e518a1b9701b
  - file: /work/main/experiments/results/calibration/chirp.csv
    hash: sha256:69295207112262e6579ed3f2913348839ef09ed2160868b91c9ba7ffc49f42d9
  - file: /work/main/experiments/results/calibration/mixed.csv
    hash: sha256:bc0218b8869b1ddaab15efcdde6b7f210910a0d11fe4d2313dfb051d36caf4ff
  fitted:
    fluid.beta_e_scale:
      start: 1.0
      value: 0.7993155501962168
      standard_error: 0.0021085023888985214
      identifiable: true
    valve.k_q:
      start: 0.000466
      value: 0.0004984630652205855
      standard_error: 7.920887380423598e-07
      identifiable: true
    cylinder.f_coulomb_n:
      start: 10.0
      value: 124.9039315920866
      standard_error: 5.679897326227269
      identifiable: true
    cylinder.stiffness_n_per_m:
      start: 50000000.0
      value: 59860405.973758645
      standard_error: 47366.937897096745
      identifiable: true
  correlation:
  - - 1.0
    - -0.9776688454577002
    - -0.22622311531339823
    - 0.043874889953551995
  - - -0.9776688454576845
    - 1.0
    - 0.2157933795744575
    - -0.24882393577289239
  - - -0.22622311531342013
    - 0.21579337957447908
    - 1.0
    - 0.01712877726827118
  - - 0.043874889953473245
    - -0.24882393577281708
    - 0.01712877726827279
    - 1.0
  cost_before: 50.56801226391284
  cost_after: 1.0
  residual_rms:
    x_p_m:
    - 3.0909030481366543e-06
    - 5.815771597731345e-07
    p1s_pa:
    - 33085.691685917736
    - 10158.92712491019
    p2s_pa:
    - 14355.786886298112
    - 10087.743729306954
    force_n:
    - 72.86817409924875
    - 5.73580068818579
  problems: []
  warnings:
  - 'fluid.beta_e_scale and valve.k_q: correlation -0.978 (|rho| > 0.95): these logs
    fix mainly a combination of the two; each alone is known only to its standard
    error'
