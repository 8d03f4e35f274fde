# Robust-tuned eabc gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: tuned_eabc.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: eabc
partial: false
options:
  inflow_model: velocity_compression
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 2024.646617796475
  k1_per_s: 109.33024163475224
  k2_per_s: 284.3413803897221
  lambda1: 0.00032723262158378146
  lambda2: 0.17973218609095865
  tau_s: 0.0010475276132594163
  kappa: 0.010078606824878728
  gamma: 1.7743381375871827e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
frontend:
  dc_anchor_rad_per_s: 195.11111944786313
  prefilter_tau_x_p_s: 0.001806436905231968
  prefilter_tau_p_s: 0.01491215093548966
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-17T19:54:14Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 1.2415798290363877
  iterations: 160
  best_iteration: 160
  seed: 0
  optax_version: 0.2.9
  config:
    controller: eabc
    start: robust_start
    depths_m: [0.0, 4500.0, 11000.0]
    references: [square, sine]
    reference_weights: [1.0, 1.0]
    reduction: worst
    temperature: 0.1
    settle_weight: 100.0
    settle_time_s: 0.5
    effort_weight: 0.0
    overshoot_weight: 0.0
    divergence_force_n: 1000000.0
    freeze: []
    stages: [{horizon_s: 2.0, iterations: 100}, {horizon_s: 4.0, iterations: 60}]
    learning_rate: 0.1
    schedule: cosine
    stage_lr_decay: 0.7
    warmup_iterations: 5
    final_lr_fraction: 0.1
    clip_norm: 1.0
    max_loss_increase: 1.5
    lr_recovery: 1.05
    seed: 0
    checkpoint_every: 10
    validate_every: 10
    validation_horizon_s: 20.0
    robust:
      specs:
        overshoot_pct: 3.0
        settling_time_s: 0.3
        sine_max_error_n: 60.0
        command_rms_ma: null
      uncertainty:
        depth_m: [0.0, 11000.0]
        temperature_c: [0.0, 20.0]
        beta_scale: [0.7, 1.3]
        stiffness_scale: [0.5, 2.0]
        kq_scale: [0.9, 1.1]
        p_supply_pa: [14000000.0, 16000000.0]
        line_lengths_m: [3.474, 3.747]
        coulomb_n: [0.0, 300.0]
        damping_scale: [0.5, 2.0]
        noise_x_p_m: [5.0e-07, 5.0e-07]
        noise_p_pa: [10000.0, 10000.0]
        quant_x_p_m: [1.0e-06, 1.0e-06]
        quant_p_pa: [0.0, 0.0]
        filter_tau_x_p_s: [0.0, 0.0]
        filter_tau_p_s: [0.0, 0.0]
      scenarios: 16
      validation_scenarios: 32
      validation_seed: 7001
      risk: cvar
      cvar_alpha: 0.25
      risk_temperature: 0.1
      spec_weight: 10.0
      performance_weight: 1.0
      worst_case: 4
      worst_case_steps: 4
      worst_case_step: 0.1
      falling_sine: true
  wall_s: 1185.6973695470006
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.44
        e_s_pct: 7.445692062901798e-12
        delta_pct: 0.003937312984191976
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.43
        e_s_pct: 7.462062967533711e-12
        delta_pct: 0.0042154536256703064
        finite: true
      sine:
        M_e_n: 124.70046347517155
        mu_n: -1.9300992334478437
        sigma_n: 72.38996653518099
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 116.88177421407113
        mu_n: -1.9791114396929441
        sigma_n: 66.80901525374806
        finite: true
    after:
      square:
        t_s_s: 0.06
        e_s_pct: 1.6552803572267293e-13
        delta_pct: 0.19255954071518316
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 1.4711076801177115e-13
        delta_pct: 0.0478093655644102
        finite: true
      sine:
        M_e_n: 15.301256797208675
        mu_n: -0.013392497548654462
        sigma_n: 2.4478756177432364
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.15810676958612
        mu_n: -0.009540084240670864
        sigma_n: 5.989332210481811
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.45
        e_s_pct: 3.5582872612849317e-07
        delta_pct: 0.006059507309373657
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.43
        e_s_pct: 3.672321068961537e-07
        delta_pct: 0.006487397340060852
        finite: true
      sine:
        M_e_n: 124.97626009095552
        mu_n: -1.834173654383136
        sigma_n: 73.55394771043218
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 108.00100360754061
        mu_n: -1.9358213921445915
        sigma_n: 61.43665155049012
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 3.5299763112561777e-13
        delta_pct: 0.0021502952296941656
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 2.435172063997016e-13
        delta_pct: 0.003764907018376107
        finite: true
      sine:
        M_e_n: 17.389335711532635
        mu_n: -0.006611462041112873
        sigma_n: 8.500464926980378
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 15.846699522249914
        mu_n: -0.013431825668213321
        sigma_n: 5.476046417102853
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.54
        e_s_pct: 0.0001119600345116396
        delta_pct: 0.0015693221041374271
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.48
        e_s_pct: 0.00011646888823759128
        delta_pct: 0.0016812735212852201
        finite: true
      sine:
        M_e_n: 153.05638022769438
        mu_n: -1.209427348154347
        sigma_n: 95.52118002447499
        finite: true
        healthy: false
        health_reasons: error RMS 126.5 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 98.27834643062238
        mu_n: -1.5964219353894973
        sigma_n: 56.195660698413676
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 1.1823431123048067e-12
        delta_pct: -1.0345502232667058e-12
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 5.786660040030256e-13
        delta_pct: -4.774847184307873e-13
        finite: true
      sine:
        M_e_n: 51.872114036216885
        mu_n: 0.11789222275900102
        sigma_n: 35.52148900033003
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 8.817724244484992
        mu_n: -0.004111324813909875
        sigma_n: 4.9679618700440615
        finite: true
  robust_validation:
    rigs: 32
    seed: 7001
    horizon_s: 20.0
    specs:
      overshoot_pct:
        limit: 3.0
        unit: '%'
        run: square
        pass_rate: 1.0
        worst_value: 1.7167825358350115
        worst_margin: 1.2832174641649885
        median_value: 1.06604848317603
        worst_rig:
          depth_m: 369.8356602988813
          temperature_c: 4.181275904849446
          beta_scale: 0.7354214621573683
          stiffness_scale: 1.726190773562545
          kq_scale: 0.9878833293382389
          p_supply_pa: 15137153.517107585
          line_length_m: 3.474
          coulomb_n: 231.77719813554447
          damping_scale: 1.1548365974879915
          noise_x_p_m: 5.0e-07
          noise_p_pa: 10000.0
          quant_x_p_m: 1.0e-06
          quant_p_pa: 0.0
          filter_tau_x_p_s: 0.0
          filter_tau_p_s: 0.0
      settling_time_s:
        limit: 0.3
        unit: s
        run: square
        pass_rate: 1.0
        worst_value: 0.19
        worst_margin: 0.10999999999999999
        median_value: 0.09
        worst_rig:
          depth_m: 10626.479577585633
          temperature_c: 2.0309824830908774
          beta_scale: 0.8725423520100366
          stiffness_scale: 0.9264961169733424
          kq_scale: 0.9057806006157633
          p_supply_pa: 15064565.26473075
          line_length_m: 3.474
          coulomb_n: 197.41441744971132
          damping_scale: 0.7490650603753833
          noise_x_p_m: 5.0e-07
          noise_p_pa: 10000.0
          quant_x_p_m: 1.0e-06
          quant_p_pa: 0.0
          filter_tau_x_p_s: 0.0
          filter_tau_p_s: 0.0
      sine_max_error_n:
        limit: 60.0
        unit: N
        run: sine
        pass_rate: 0.6875
        worst_value: 76.71548056874462
        worst_margin: -16.715480568744624
        median_value: 57.39703046743023
        worst_rig:
          depth_m: 10626.479577585633
          temperature_c: 2.0309824830908774
          beta_scale: 0.8725423520100366
          stiffness_scale: 0.9264961169733424
          kq_scale: 0.9057806006157633
          p_supply_pa: 15064565.26473075
          line_length_m: 3.474
          coulomb_n: 197.41441744971132
          damping_scale: 0.7490650603753833
          noise_x_p_m: 5.0e-07
          noise_p_pa: 10000.0
          quant_x_p_m: 1.0e-06
          quant_p_pa: 0.0
          filter_tau_x_p_s: 0.0
          filter_tau_p_s: 0.0
    pass_all: 0.6875
    diverged: 0
