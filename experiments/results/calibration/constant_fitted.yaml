# Calibrated by hydrajax calibrate from 1 log(s) at 0 m: fluid.beta_e_scale, valve.k_q, cylinder.f_coulomb_n, cylinder.stiffness_n_per_m.
# Start: /work/main/experiments/results/calibration/nominal.yaml.  The calibration: record holds the logs' hashes, standard errors, correlations and cost before / after.
schema: hydrajax.rig/v1
name: nominal rig (Table 2, v_s 3 mm/s)
fluid:
  beta_e_scale: 1.0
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
  stiffness_n_per_m: 50000000.0
  f_coulomb_n: 10.0
  v_coulomb_m_per_s: 0.003
  b_load_n_s_per_m: 0.0
  f_external_n: 0.0
valve:
  tau_v_s: 0.0009363295880149813
  k_i_m_per_ma: 6.0e-06
  k_q: 0.000466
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
  - file: /work/main/experiments/results/calibration/constant.csv
    hash: sha256:fb65e3cd436159af50f85c019a5c89c92a7f9df00141ea99d896e49c618b1d3e
  fitted:
    fluid.beta_e_scale:
      start: 1.0
      value: 1.0
      standard_error: 2973580924.917795
      identifiable: false
    valve.k_q:
      start: 0.000466
      value: 0.000466
      standard_error: null
      identifiable: false
    cylinder.f_coulomb_n:
      start: 10.0
      value: 10.0
      standard_error: 4136999235830816.5
      identifiable: false
    cylinder.stiffness_n_per_m:
      start: 50000000.0
      value: 50000000.0
      standard_error: 7.515323211188229e+19
      identifiable: false
  correlation:
  - - 1.0
    - null
    - 0.005163059398991384
    - 0.14317887210519223
  - - null
    - 1.0
    - null
    - null
  - - 0.005163059398999763
    - null
    - 1.0
    - 0.04438635662986344
  - - 0.1431788721073012
    - null
    - 0.044386356629735814
    - 1.0
  cost_before: 1.0
  cost_after: 1.0
  residual_rms:
    x_p_m:
    - 5.637410753173836e-07
    - 5.637410753173836e-07
    p1s_pa:
    - 10880.122245126271
    - 10880.122245126271
    p2s_pa:
    - 10657.110782354079
    - 10657.110782354079
    force_n:
    - 11.645222351700783
    - 11.645222351700783
  problems:
  - 'fluid.beta_e_scale: standard error 3e+09 times the value: not identifiable from
    these logs'
  - 'valve.k_q: the logs do not depend on it (zero sensitivity)'
  - 'cylinder.f_coulomb_n: standard error 4.1e+14 times the value: not identifiable
    from these logs'
  - 'cylinder.stiffness_n_per_m: standard error 1.5e+12 times the value: not identifiable
    from these logs'
  - 'nothing is identifiable from these logs: the rig file is unchanged'
  warnings: []
