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
  w0_rad_per_s: 1846.347427750226
  k1_per_s: 119.28692482140274
  k2_per_s: 237.68757127327186
  lambda1: 0.00034775861475566666
  lambda2: 0.1466592821590444
  tau_s: 0.0009477462407273098
  kappa: 0.009928268432662432
  gamma: 1.9313558586953827e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
frontend:
  dc_anchor_rad_per_s: 240.8090414430559
  prefilter_tau_x_p_s: 0.00274726434378108
  prefilter_tau_p_s: 0.019265432524589864
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T09:19:10Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.7301455346592685
  iterations: 160
  best_iteration: 160
  seed: 0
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
  wall_s: 266.71531361100006
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.43
        e_s_pct: 7.188418749137781e-12
        delta_pct: 3.2452538209781776e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.42
        e_s_pct: 7.187964001786896e-12
        delta_pct: 3.472845585292816e-05
        finite: true
      sine:
        M_e_n: 123.48374536288497
        mu_n: -1.9333514923879906
        sigma_n: 71.73428886944914
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 115.18770933330813
        mu_n: -1.9824958258898795
        sigma_n: 65.81980855818225
        finite: true
    after:
      square:
        t_s_s: 0.06
        e_s_pct: 8.344613888766616e-14
        delta_pct: 3.524291969370097e-13
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 1.0379608283983545e-13
        delta_pct: 3.410605131648481e-13
        finite: true
      sine:
        M_e_n: 15.544124892960905
        mu_n: -0.013894304011876404
        sigma_n: 1.8412864027588285
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.406137364600077
        mu_n: -0.0027382128303514437
        sigma_n: 5.344528017023837
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.45
        e_s_pct: 1.6214191236940679e-07
        delta_pct: 0.0023821830117526587
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.43
        e_s_pct: 1.672919613611157e-07
        delta_pct: 0.002549878235925007
        finite: true
      sine:
        M_e_n: 124.24004093403346
        mu_n: -1.8262935210046463
        sigma_n: 73.15672216316702
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 106.89965618333986
        mu_n: -1.9274226807113728
        sigma_n: 60.784325813743834
        finite: true
    after:
      square:
        t_s_s: 0.1
        e_s_pct: 1.8837909010471776e-13
        delta_pct: 5.684341886080802e-14
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 1.6746071196394042e-13
        delta_pct: 7.958078640513123e-14
        finite: true
      sine:
        M_e_n: 16.608344032711667
        mu_n: -0.009198286994207393
        sigma_n: 4.454443550437097
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.09001093305636
        mu_n: -0.006307391658789683
        sigma_n: 4.904636403059106
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.54
        e_s_pct: 8.573221620838466e-05
        delta_pct: 0.0011849216547716423
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.48
        e_s_pct: 8.918164224337488e-05
        delta_pct: 0.0012694457692873583
        finite: true
      sine:
        M_e_n: 152.4315883091017
        mu_n: -1.2006194724850534
        sigma_n: 95.13794789905731
        finite: true
        healthy: false
        health_reasons: error RMS 125.9 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 97.47647464465854
        mu_n: -1.5855024484715219
        sigma_n: 55.691261951812066
        finite: true
    after:
      square:
        t_s_s: 0.19
        e_s_pct: 1.0345502232667058e-12
        delta_pct: -1.0345502232667058e-12
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.12
        e_s_pct: 4.0927261579781767e-13
        delta_pct: -1.1368683772161603e-13
        finite: true
      sine:
        M_e_n: 45.777086317513806
        mu_n: 0.10344092781926793
        sigma_n: 31.385695900498973
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 9.601657482662759
        mu_n: 0.001538854866467247
        sigma_n: 4.450014539652985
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
        worst_value: 1.5811234887714933
        worst_margin: 1.4188765112285067
        median_value: 1.089814170898586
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
        pass_rate: 0.8125
        worst_value: 71.44994209645165
        worst_margin: -11.44994209645165
        median_value: 55.19753669197431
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
    pass_all: 0.8125
    diverged: 0
