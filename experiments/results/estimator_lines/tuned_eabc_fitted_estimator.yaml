# Robust-tuned eabc gains (hydrajax tune): start experiments/results/estimator_lines/robust_start_eabc_fitted_estimator.yaml, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: tuned_eabc_fitted_estimator.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: eabc
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: fitted
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 2037.8407286947688
  k1_per_s: 117.3838542684096
  k2_per_s: 257.35935464900365
  lambda1: 0.00035398365174641057
  lambda2: 0.14983727411247114
  tau_s: 0.0009483422267784446
  kappa: 0.009810680368977429
  gamma: 1.8442813960914575e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
frontend:
  dc_anchor_rad_per_s: 193.96252728207912
  prefilter_tau_x_p_s: 0.002443475026477944
  prefilter_tau_p_s: 0.017403300756335404
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:59:03Z'
  source: hydrajax tune
  start: experiments/results/estimator_lines/robust_start_eabc_fitted_estimator.yaml
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.9074069418363753
  iterations: 160
  best_iteration: 150
  seed: 0
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
    truth_lines: fitted, n = 6
    estimator_lines: fitted, n = 4
  config:
    controller: eabc
    start: experiments/results/estimator_lines/robust_start_eabc_fitted_estimator.yaml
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
  wall_s: 149.1818693389996
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.43
        e_s_pct: 9.362679520563689e-12
        delta_pct: -5.559286364587024e-12
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.42
        e_s_pct: 9.408267942490056e-12
        delta_pct: -5.4569682106375694e-12
        finite: true
      sine:
        M_e_n: 123.02005331452199
        mu_n: -1.9132123038705975
        sigma_n: 71.69155559947279
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 114.70220575612018
        mu_n: -1.9608898804099508
        sigma_n: 65.77429577258933
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 1.2289547157706692e-13
        delta_pct: 1.3642420526593923e-13
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 1.149373929365538e-13
        delta_pct: 1.4779288903810084e-13
        finite: true
      sine:
        M_e_n: 15.438385804914496
        mu_n: -0.013627012440362364
        sigma_n: 0.6494891195775832
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 19.634771334868468
        mu_n: -0.005221323995682681
        sigma_n: 5.46959124786462
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.45
        e_s_pct: 2.468939970867723e-07
        delta_pct: -1.234829028362583e-07
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.43
        e_s_pct: 2.547316266827693e-07
        delta_pct: -1.2740293868773734e-07
        finite: true
      sine:
        M_e_n: 124.01749978605949
        mu_n: -1.8122379684689898
        sigma_n: 73.12225993894803
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 106.66451629562346
        mu_n: -1.9124078897197418
        sigma_n: 60.747606098236794
        finite: true
    after:
      square:
        t_s_s: 0.1
        e_s_pct: 2.955857780762017e-13
        delta_pct: 5.684341886080802e-14
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 2.2737367544323206e-13
        delta_pct: 1.1368683772161603e-13
        finite: true
      sine:
        M_e_n: 16.68677124848422
        mu_n: -0.007392868900644672
        sigma_n: 6.169129495253952
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 15.652806347445612
        mu_n: -0.008457956736342552
        sigma_n: 5.02062025957893
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.54
        e_s_pct: 1.9043693142975827e-05
        delta_pct: -1.5643803385501085e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.48
        e_s_pct: 1.9809090749049574e-05
        delta_pct: -1.6272553932594746e-05
        finite: true
      sine:
        M_e_n: 152.34836503242173
        mu_n: -1.19173296920753
        sigma_n: 95.10176000557884
        finite: true
        healthy: false
        health_reasons: error RMS 125.8 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 97.38787087728588
        mu_n: -1.575956067391914
        sigma_n: 55.65328079701638
        finite: true
    after:
      square:
        t_s_s: 0.19
        e_s_pct: 7.958078640513123e-13
        delta_pct: -7.958078640513123e-13
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.12
        e_s_pct: 2.7284841053187846e-13
        delta_pct: -7.958078640513123e-14
        finite: true
      sine:
        M_e_n: 48.24224183131031
        mu_n: 0.11113881200100331
        sigma_n: 33.09922439754282
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 9.286770697570017
        mu_n: 0.00020712498909294653
        sigma_n: 4.5579732122196175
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
        worst_value: 1.6079089344566797
        worst_margin: 1.3920910655433203
        median_value: 1.090677819685908
        worst_rig:
          depth_m: 3047.0367937555293
          temperature_c: 3.876824238118588
          beta_scale: 1.124415438365969
          stiffness_scale: 1.0536651778043997
          kq_scale: 1.053631339209757
          p_supply_pa: 15589185.437241374
          line_length_m: 3.474
          coulomb_n: 71.872338437309
          damping_scale: 0.7954794901939529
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
        worst_value: 0.2
        worst_margin: 0.09999999999999998
        median_value: 0.1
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
        pass_rate: 0.78125
        worst_value: 73.44642532351963
        worst_margin: -13.446425323519634
        median_value: 57.11912649582371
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
    pass_all: 0.78125
    diverged: 0
