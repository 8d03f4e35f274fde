# Robust-tuned eabc gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: tuned_eabc.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: eabc
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: jw
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 1662.6763850826364
  k1_per_s: 115.0001159343242
  k2_per_s: 458.21865248010255
  lambda1: 0.00023743699292180906
  lambda2: 0.29666817806187556
  tau_s: 0.0014699330076420355
  kappa: 0.01315320977988041
  gamma: 1.1723382412925956e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
frontend:
  dc_anchor_rad_per_s: 232.14653577308817
  prefilter_tau_x_p_s: 0.0057698683235369065
  prefilter_tau_p_s: 0.008158148856332436
  line_drop_weight: 0.6250166962258892
  line_drop_rad_per_s: 0.6109659969155836
  edge_shaping_tau_s: 0.023000013110839622
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T15:13:55Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 1.0662511785254956
  iterations: 160
  best_iteration: 160
  seed: 0
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
    physics_hash: sha256:2dca5889576e2fa7bdfcbb4b8720b1c066398d15a31dc41b369ebfff7a76b130
    truth_lines: fitted, n = 6
    estimator_lines: jw, n = 4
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
      training_plant_precision: default
      starts: 1
  wall_s: 407.2883094259996
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.29
        e_s_pct: 5.858571268038305e-05
        delta_pct: 0.2704584765339291
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.29
        e_s_pct: 9.474807399101337e-06
        delta_pct: 0.0341388854813772
        finite: true
      sine:
        M_e_n: 121.52595920696581
        mu_n: -2.35107985776012
        sigma_n: 67.6003219746353
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 116.05868766330502
        mu_n: -2.0338927545691945
        sigma_n: 65.96558170251636
        finite: true
    after:
      square:
        t_s_s: 0.06
        e_s_pct: 0.0008808340680330958
        delta_pct: 0.2526323996706196
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.05
        e_s_pct: 7.957537275615323e-06
        delta_pct: 0.005039605464537545
        finite: true
      sine:
        M_e_n: 17.451975947323792
        mu_n: -0.43882045987733104
        sigma_n: 5.678595076178438
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 15.386339754423442
        mu_n: -0.06334634426606063
        sigma_n: 5.871147699642202
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.3
        e_s_pct: 0.00011527568455176152
        delta_pct: 0.5999228572808875
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.3
        e_s_pct: 1.8193783776951022e-05
        delta_pct: 0.07598129925914919
        finite: true
      sine:
        M_e_n: 120.10797719209575
        mu_n: -2.7028609671221027
        sigma_n: 64.56956854196956
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 108.63595249956165
        mu_n: -2.03746723319308
        sigma_n: 61.07317606303123
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 0.0018262348644235546
        delta_pct: 0.5283651147597311
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 1.595494813602727e-05
        delta_pct: 0.004363436859580361
        finite: true
      sine:
        M_e_n: 22.45686748349945
        mu_n: -0.8502416406400625
        sigma_n: 9.09897144253037
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 10.79162121377998
        mu_n: -0.0702969062701981
        sigma_n: 5.4116874997709
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 0.0003763344309122658
        delta_pct: 1.8351111913481306
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.39
        e_s_pct: 0.0001346853781809614
        delta_pct: 0.20301072260119782
        finite: true
      sine:
        M_e_n: 138.53976363553784
        mu_n: -4.063774993350092
        sigma_n: 68.37924190067343
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 102.41014969907394
        mu_n: -1.944931324510315
        sigma_n: 56.55216942976663
        finite: true
    after:
      square:
        t_s_s: 0.17
        e_s_pct: 0.005643520324737437
        delta_pct: 1.5199199352950814
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 4.808019473318836e-05
        delta_pct: 0.011987236075549391
        finite: true
      sine:
        M_e_n: 56.78692732511985
        mu_n: -2.5319046725320815
        sigma_n: 25.050697497682865
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 9.355138534389027
        mu_n: -0.07307314758578333
        sigma_n: 4.98102583641125
        finite: true
  robust_validation:
    rigs: 32
    seed: 7001
    horizon_s: 20.0
    specs:
      overshoot_pct:
        limit: 3.0
        unit: '%'
        run: square+staircase
        pass_rate: 0.9375
        worst_value: 3.1897031752794645
        worst_margin: -0.18970317527946445
        median_value: 2.6145197972984873
        worst_rig:
          depth_m: 4166.165206609466
          temperature_c: 9.323443974107919
          beta_scale: 1.125815364346114
          stiffness_scale: 1.4979012703901624
          kq_scale: 0.9832373209389439
          p_supply_pa: 15748899.473059341
          line_length_m: 3.747
          coulomb_n: 289.1262258623544
          damping_scale: 1.018692661315944
          noise_x_p_m: 5.0e-07
          noise_p_pa: 10000.0
          quant_x_p_m: 1.0e-06
          quant_p_pa: 0.0
          filter_tau_x_p_s: 0.0
          filter_tau_p_s: 0.0
      settling_time_s:
        limit: 0.3
        unit: s
        run: square+staircase
        pass_rate: 1.0
        worst_value: 0.18000000000000016
        worst_margin: 0.11999999999999983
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
        pass_rate: 0.71875
        worst_value: 71.0198315811312
        worst_margin: -11.0198315811312
        median_value: 57.78367306095731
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
    pass_all: 0.65625
    diverged: 0
    never_settled: 0
    zero_gradient:
      horizon_s: 4.0
      batches: 2
      parameters: {}
