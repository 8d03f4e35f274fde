# Robust-tuned efabc gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: tuned_efabc.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: efabc
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: jw
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 2383.343862208507
  k1_per_s: 112.6232178379475
  k2_per_s: 814.5781873067442
  lambda1: 0.0002506890877397678
  lambda2: 0.05644440263256772
  tau_s: 0.0007300860373585635
  kappa: 0.011532311445131706
  gamma: 1.775314827772725e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 1.757279667323753e-06
  scale_de3_s_per_pa: 3.5167144786877674e-07
  centres_e3: [-4.511398487617457, -1.1462027783797848, 2.2390305180602565, 5.560322412563684, 8.662094659391656,
    11.608077958819184, 14.45102520985172]
  widths_e3: [5.718968111104818, 0.1765661322451325, 4.167444934659981, 0.9392851925580226, 0.32340607085558537,
    0.39730105938814586, 0.3224165364737664]
  centres_de3: [-4.658143324611708, -1.4350809017161255, 1.6858458244175538, 4.840945045100696, 6.792905435283498,
    7.59857068747865, 9.486169491663205]
  widths_de3: [0.2065654214278281, 2.7254839640950212, 3.8045697953909805, 0.18724706017918952, 0.2689257107714122,
    2.405637404890758, 0.9340443397316818]
  centres_u1: [-3.0, -1.282557358560838, 0.5793497023392136, 2.0839108435445217, 2.5688069574314945, 2.854429198011549,
    3.0]
  centres_u2: [-1.0, -0.8375464974138004, -0.7650411785093023, 0.390828924859294, 0.8354640725857032,
    0.9233499363055393, 1.0]
  delta_k1_per_s: 6.919983351330766
  delta_k2_per_s: 249.00607135396777
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 197.16425677330727
  prefilter_tau_x_p_s: 0.011976018283662668
  prefilter_tau_p_s: 0.019198654695215256
  line_drop_weight: 0.539533409428408
  line_drop_rad_per_s: 0.537575626915739
  edge_shaping_tau_s: 0.03271727000806479
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T15:07:00Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.2961713750538287
  iterations: 160
  best_iteration: 130
  seed: 0
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
    physics_hash: sha256:2dca5889576e2fa7bdfcbb4b8720b1c066398d15a31dc41b369ebfff7a76b130
    truth_lines: fitted, n = 6
    estimator_lines: jw, n = 4
  config:
    controller: efabc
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
    freeze: [k1_max_per_s, k2_max_per_s]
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
      starts: 1
  wall_s: 483.8917431159989
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.26
        e_s_pct: 5.8234800734680905e-05
        delta_pct: 0.28142140726773734
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.26
        e_s_pct: 9.412464163915502e-06
        delta_pct: 0.035638114025869076
        finite: true
      sine:
        M_e_n: 119.69568366315048
        mu_n: -1.7030098125995439
        sigma_n: 67.53370298467311
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 114.17778425838185
        mu_n: -1.3857113982965785
        sigma_n: 65.90032341435267
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 0.0013485308104037586
        delta_pct: 0.18370782068689095
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 1.3009896416519952e-05
        delta_pct: 0.0016199386442508513
        finite: true
      sine:
        M_e_n: 12.403194737155957
        mu_n: -0.09567534994015324
        sigma_n: 2.760799126454492
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 17.78278825939081
        mu_n: 0.2629113910354076
        sigma_n: 6.928925268678799
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.28
        e_s_pct: 0.00011477982990447799
        delta_pct: 0.615781057093625
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.28
        e_s_pct: 1.8105367266230134e-05
        delta_pct: 0.07804642376495395
        finite: true
      sine:
        M_e_n: 118.55117039614152
        mu_n: -2.144674352289377
        sigma_n: 64.50376449987738
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 106.9831347793837
        mu_n: -1.4790850425247217
        sigma_n: 61.0092403842629
        finite: true
    after:
      square:
        t_s_s: 0.1
        e_s_pct: 0.0028054829576583417
        delta_pct: 0.3888436153464454
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 2.5818178337658537e-05
        delta_pct: 0.003282882515577512
        finite: true
      sine:
        M_e_n: 13.442392966773149
        mu_n: -0.49004837749453883
        sigma_n: 3.2157774937025625
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 13.40288155405016
        mu_n: 0.24092059063287205
        sigma_n: 6.366992014073765
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.36
        e_s_pct: 0.0003753721767861862
        delta_pct: 1.866796204519301
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 0.00013432941197254425
        delta_pct: 0.20659919969821205
        finite: true
      sine:
        M_e_n: 137.30914927295748
        mu_n: -3.583375442321128
        sigma_n: 68.31490366514396
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 100.94220772485028
        mu_n: -1.4639997396164448
        sigma_n: 56.48953018538984
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 0.008815041212061487
        delta_pct: 1.1611972472706271
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.13
        e_s_pct: 7.886651742308005e-05
        delta_pct: 0.009344261184173775
        finite: true
      sine:
        M_e_n: 43.9099953273502
        mu_n: -2.04178809422948
        sigma_n: 20.123317554633235
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 8.820634538555566
        mu_n: 0.22760562804977374
        sigma_n: 5.834805955247932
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
        pass_rate: 1.0
        worst_value: 2.7849687757624904
        worst_margin: 0.21503122423750964
        median_value: 2.274964650975278
        worst_rig:
          depth_m: 10016.2027645728
          temperature_c: 16.52778777751017
          beta_scale: 1.094739639287968
          stiffness_scale: 1.325264907225736
          kq_scale: 1.0480533871871367
          p_supply_pa: 14743610.046917329
          line_length_m: 3.747
          coulomb_n: 181.30849557853236
          damping_scale: 1.9810401272258207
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
        worst_value: 0.20000000000000107
        worst_margin: 0.09999999999999892
        median_value: 0.10000000000000098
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
        pass_rate: 0.90625
        worst_value: 63.33389871236852
        worst_margin: -3.333898712368523
        median_value: 50.26849390540622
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
    pass_all: 0.90625
    diverged: 0
    never_settled: 0
    scheduled_gains_at_limits:
      k1f_per_s:
        min: 1.0
        max: 60.0
        at_min: 0.0
        at_max: 1.0
        median: 60.0
      k2f_per_s:
        min: 100.0
        max: 1500.0
        at_min: 0.0
        at_max: 0.0
        median: 603.33944564695
    zero_gradient:
      horizon_s: 4.0
      batches: 2
      parameters:
        centres_e3[6]: 0.0
        widths_e3[6]: 0.0
