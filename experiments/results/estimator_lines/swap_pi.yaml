schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: fitted
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 44.11827608470479
  kp_ma_per_n: 0.0005020132739171374
  ki_ma_per_n_s: 0.0006951269776541668
frontend:
  dc_anchor_rad_per_s: 71.56940500745488
  prefilter_tau_x_p_s: 0.0007535780755161209
  prefilter_tau_p_s: 0.0006240695947727748
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T09:24:44Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 5.920474357910755
  iterations: 160
  best_iteration: 100
  seed: 0
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
    truth_lines: fitted, n = 6
    estimator_lines: jw, n = 4
  config:
    controller: pi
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
  wall_s: 288.0259286400001
  estimator_lines_experiment: 'swap: committed gains, fitted estimator'
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 3.376499080331996e-14
        delta_pct: 6.079797498285347
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 6.332356861094013e-14
        delta_pct: 9.64919113114845
        finite: true
      sine:
        M_e_n: 21.29659397745801
        mu_n: -0.10871188120269736
        sigma_n: 6.283279951465464
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.8085056742399
        mu_n: -0.12836292197992727
        sigma_n: 1.3391502794848595
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 2.823427013709079e-06
        delta_pct: 2.39554987053657
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.05
        e_s_pct: 4.16536337627349e-06
        delta_pct: 2.6667216555290225
        finite: true
      sine:
        M_e_n: 31.550984480565432
        mu_n: -0.8612493482817222
        sigma_n: 9.574387126571372
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 23.606441170774715
        mu_n: -0.8726952708076726
        sigma_n: 5.354761054223502
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.06
        e_s_pct: 1.930050189002941e-08
        delta_pct: 3.948063117942547
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 7.550863756478066e-11
        delta_pct: 7.478989245120737
        finite: true
      sine:
        M_e_n: 26.69709120122569
        mu_n: -0.0790542111369885
        sigma_n: 12.72097164115471
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.724863987951338
        mu_n: -0.12381892434037997
        sigma_n: 1.2537011004286216
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 3.861148241639967e-06
        delta_pct: 2.1781859889539303
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 4.139868802326419e-06
        delta_pct: 2.2270450423482546
        finite: true
      sine:
        M_e_n: 39.11350685040421
        mu_n: -0.8131440007842137
        sigma_n: 15.428104816602815
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.848368672709853
        mu_n: -0.8414485789642483
        sigma_n: 5.152274861433459
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 1.5620597745964914e-05
        delta_pct: 1.1538777604711754
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.03
        e_s_pct: 4.8801880438986696e-09
        delta_pct: 13.47359848926278
        finite: true
      sine:
        M_e_n: 59.5796105638685
        mu_n: 0.10281800682566485
        sigma_n: 39.99316651793959
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349943462534
        mu_n: -0.11928533902737153
        sigma_n: 1.1015408970122054
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 4.508362098704311e-06
        delta_pct: 1.7240778590273862
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.13
        e_s_pct: 4.298560620327407e-06
        delta_pct: 37.955907030808405
        finite: true
      sine:
        M_e_n: 74.43410122436805
        mu_n: -0.6377181415868438
        sigma_n: 42.24428165715021
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.64789594563439
        mu_n: -0.8093483119179808
        sigma_n: 5.724029443147931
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
        pass_rate: 0.75
        worst_value: 3.4249688160004323
        worst_margin: -0.42496881600043235
        median_value: 2.569790616500177
        worst_rig:
          depth_m: 2389.689541036555
          temperature_c: 9.123343472322416
          beta_scale: 1.0064602649792118
          stiffness_scale: 0.7073612937056225
          kq_scale: 0.9314507735323172
          p_supply_pa: 14778287.219960125
          line_length_m: 3.474
          coulomb_n: 22.6714510694475
          damping_scale: 0.5742864652860122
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
        pass_rate: 0.15625
        worst_value: 98.61324467052246
        worst_margin: -38.61324467052246
        median_value: 68.26260761567022
        worst_rig:
          depth_m: 9841.977103168556
          temperature_c: 14.369688457382734
          beta_scale: 1.2159580231916212
          stiffness_scale: 0.5994584620455133
          kq_scale: 1.0531357461502395
          p_supply_pa: 15036516.5966977
          line_length_m: 3.474
          coulomb_n: 228.9862693221342
          damping_scale: 1.6069819947685702
          noise_x_p_m: 5.0e-07
          noise_p_pa: 10000.0
          quant_x_p_m: 1.0e-06
          quant_p_pa: 0.0
          filter_tau_x_p_s: 0.0
          filter_tau_p_s: 0.0
    pass_all: 0.125
    diverged: 0
