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
  w0_rad_per_s: 1345.2867493164986
  k1_per_s: 146.4171249108008
  k2_per_s: 196.27080718371786
  lambda1: 0.0014595260407320432
  lambda2: 0.14463504667631116
  tau_s: 0.0016036810095916667
  kappa: 0.011884884780133926
  gamma: 2.650641352013478e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
frontend:
  dc_anchor_rad_per_s: 75.78983150226048
  prefilter_tau_x_p_s: 0.0054866134724495825
  prefilter_tau_p_s: 0.0007097643243191621
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T04:54:01Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 3.147174355444119
  iterations: 160
  best_iteration: 150
  seed: 2
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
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
    seed: 2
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
        beta_scale: [0.62, 1.3]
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
  wall_s: 117.03827041300246
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.43
        e_s_pct: 5.063270691607614e-12
        delta_pct: 3.2452536356686326e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.42
        e_s_pct: 5.0457629185984846e-12
        delta_pct: 3.47284538634085e-05
        finite: true
      sine:
        M_e_n: 123.4837453629317
        mu_n: -1.9333514924966544
        sigma_n: 71.73428886943768
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 115.18770933335497
        mu_n: -1.982495825998158
        sigma_n: 65.81980855817042
        finite: true
    after:
      square:
        t_s_s: 0.08
        e_s_pct: 1.2232703738845886e-13
        delta_pct: 1.3622170339676019
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.06
        e_s_pct: 9.85664883046411e-14
        delta_pct: 1.4419795594963034
        finite: true
      sine:
        M_e_n: 19.976627651213274
        mu_n: 0.014153608996340439
        sigma_n: 10.247646648933651
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 17.960008684780497
        mu_n: 0.0013983976396648075
        sigma_n: 4.232754007436055
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.45
        e_s_pct: 1.621401065676764e-07
        delta_pct: 0.0023821830097972454
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.43
        e_s_pct: 1.672901829579132e-07
        delta_pct: 0.002549878233776326
        finite: true
      sine:
        M_e_n: 124.24004093411907
        mu_n: -1.8262935210630427
        sigma_n: 73.15672216316779
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 106.89965618344218
        mu_n: -1.9274226807698347
        sigma_n: 60.78432581374537
        finite: true
    after:
      square:
        t_s_s: 0.1
        e_s_pct: 1.876969690783881e-13
        delta_pct: 0.28331853391456435
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 1.0550138540565967e-13
        delta_pct: 0.62025518228279
        finite: true
      sine:
        M_e_n: 26.004197608297787
        mu_n: 0.027769785761747587
        sigma_n: 16.430807038756104
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 13.859397603260142
        mu_n: -0.0027585843065535943
        sigma_n: 3.8852808779304566
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.54
        e_s_pct: 8.573221583401392e-05
        delta_pct: 0.0011849216548057485
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.48
        e_s_pct: 8.918164189913115e-05
        delta_pct: 0.0012694457693555707
        finite: true
      sine:
        M_e_n: 152.4315883091167
        mu_n: -1.2006194725083335
        sigma_n: 95.1379478990552
        finite: true
        healthy: false
        health_reasons: error RMS 125.9 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 97.47647464466945
        mu_n: -1.5855024484948788
        sigma_n: 55.69126195180949
        finite: true
    after:
      square:
        t_s_s: 0.19
        e_s_pct: 6.506297722808085e-13
        delta_pct: 0.0015908196275063347
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 3.110471880063415e-13
        delta_pct: 0.030009765473789685
        finite: true
      sine:
        M_e_n: 62.48029650956158
        mu_n: 0.17873187227241272
        sigma_n: 43.43943424115055
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 8.869164592219416
        mu_n: 0.0019437785534482757
        sigma_n: 3.526108654634309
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
        pass_rate: 0.96875
        worst_value: 3.281583235551989
        worst_margin: -0.28158323555198894
        median_value: 1.147400586000566
        worst_rig:
          depth_m: 108.77504502940873
          temperature_c: 4.078532185642554
          beta_scale: 0.8192094098799014
          stiffness_scale: 0.7475580149207491
          kq_scale: 0.9648005270165224
          p_supply_pa: 15264429.371288657
          line_length_m: 3.747
          coulomb_n: 53.98180055109194
          damping_scale: 1.974754634793202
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
        worst_value: 0.21
        worst_margin: 0.09
        median_value: 0.1
        worst_rig:
          depth_m: 10626.479577585633
          temperature_c: 2.0309824830908774
          beta_scale: 0.8155479989447082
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
        pass_rate: 0.09375
        worst_value: 88.38943776424901
        worst_margin: -28.38943776424901
        median_value: 68.63747335278055
        worst_rig:
          depth_m: 10626.479577585633
          temperature_c: 2.0309824830908774
          beta_scale: 0.8155479989447082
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
    pass_all: 0.09375
    diverged: 0
