# Calibrated by hydrajax calibrate from 3 log(s) at 0 m: fluid.beta_e_scale, valve.k_q, cylinder.f_coulomb_n, cylinder.stiffness_n_per_m.
# Start: /work/main/experiments/results/calibration/nominal.yaml.  The calibration: record holds the logs' hashes, standard errors, correlations and cost before / after.
schema: hydrajax.rig/v1
name: nominal rig (Table 2, v_s 3 mm/s)
fluid:
  beta_e_scale: 0.7999565529904975
  temperature_c: 2.0
line:
  diameter_m: 0.004
  length_m: 3.474
  n_modes: 6
  modal_method: jw
cylinder:
  a1_m2: 0.002375
  a2_m2: 0.001885
  v10_m3: 7.55e-05
  v20_m3: 7.55e-05
  c_internal_m3_per_s_pa: 0.0
  c_external_m3_per_s_pa: 0.0
  mass_kg: 17.8
  damping_n_s_per_m: 25.0
  stiffness_n_per_m: 59830834.23115925
  f_coulomb_n: 122.91281726301963
  v_coulomb_m_per_s: 0.003
  b_load_n_s_per_m: 0.0
  f_external_n: 0.0
valve:
  tau_v_s: 0.0009363295880149813
  k_i_m_per_ma: 6.0e-06
  k_q: 0.0004983229154341862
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
    hash: sha256:0db4a1e7f7dd4430a654c8cf096f9fdc49bcd5b89992d1c07c97d4b85d2660ff
  - file: /work/main/experiments/results/calibration/chirp.csv
    hash: sha256:1e8731daf3cde2df4d051bc0031800f6e7173db2ff7f4f09a237c4a27900e6a9
  - file: /work/main/experiments/results/calibration/mixed.csv
    hash: sha256:86a8e80ca10c0beb139f675f56b33b306f3e39846a5b5b895d58e7b8ecd6abe7
  fitted:
    fluid.beta_e_scale:
      start: 1.0
      value: 0.7999565529904975
      standard_error: 0.002068497967022356
      identifiable: true
    valve.k_q:
      start: 0.000466
      value: 0.0004983229154341862
      standard_error: 7.777815336661965e-07
      identifiable: true
    cylinder.f_coulomb_n:
      start: 10.0
      value: 122.91281726301963
      standard_error: 5.4377658208894255
      identifiable: true
    cylinder.stiffness_n_per_m:
      start: 50000000.0
      value: 59830834.23115925
      standard_error: 48193.20427047533
      identifiable: true
  correlation:
  - - 1.0
    - -0.9763252573992653
    - -0.13869569465369294
    - 0.04497829858842097
  - - -0.9763252573992653
    - 1.0
    - 0.13021525793118185
    - -0.25591580244057327
  - - -0.1386956946536996
    - 0.1302152579311855
    - 1.0
    - 0.019718062287338245
  - - 0.0449782985884196
    - -0.25591580244057294
    - 0.019718062287325235
    - 1.0
  cost_before: 48.165840730081406
  cost_after: 0.9999999999999999
  residual_rms:
    x_p_m:
    - 3.076898088715517e-06
    - 5.879486856220471e-07
    p1s_pa:
    - 32855.72263616935
    - 10157.861195198559
    p2s_pa:
    - 15279.035118609028
    - 10088.824765647068
    force_n:
    - 70.84107306071031
    - 5.736155964851298
  problems: []
  warnings:
  - 'fluid.beta_e_scale and valve.k_q: correlation -0.976 (|rho| > 0.95): these logs
    fix mainly a combination of the two; each alone is known only to its standard
    error'
