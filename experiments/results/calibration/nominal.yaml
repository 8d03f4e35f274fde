# Nominal rig of experiments/calibration.py.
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
  f_coulomb_n: 0.0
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
