# Robust-tuned pi gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: pi_me60_ov5.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: jw
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 206.18042626840995
  kp_ma_per_n: 0.0005034369944733435
  ki_ma_per_n_s: 0.0015279636988699274
frontend:
  dc_anchor_rad_per_s: 79.47264100743608
  prefilter_tau_x_p_s: 0.0011128742519148293
  prefilter_tau_p_s: 0.0008721331218655411
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:05:54Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 5.356350977998276
  iterations: 40
  best_iteration: 25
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
    stages: [{horizon_s: 2.0, iterations: 25}, {horizon_s: 4.0, iterations: 15}]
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
        overshoot_pct: 5.0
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
  wall_s: 147.42908284399937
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
        t_s_s: 0.06
        e_s_pct: 3.6544000749927363e-09
        delta_pct: 4.6119075117320785
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.15
        e_s_pct: 7.641290267201839e-11
        delta_pct: 5.9497338161570035
        finite: true
      sine:
        M_e_n: 29.939022385210308
        mu_n: -0.4042890938581217
        sigma_n: 7.444873269306826
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 22.33130079022417
        mu_n: -0.41495541341136516
        sigma_n: 3.0291637724168172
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
        t_s_s: 0.08
        e_s_pct: 5.894391973697566e-07
        delta_pct: 3.958546712920838
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 1.8031249737759934e-09
        delta_pct: 4.160166014695323
        finite: true
      sine:
        M_e_n: 36.995829526413516
        mu_n: -0.37370944287343494
        sigma_n: 13.644362324038035
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.20692558781232
        mu_n: -0.4002105460751171
        sigma_n: 2.898844115639673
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
        t_s_s: 0.16
        e_s_pct: 0.010051379557587666
        delta_pct: 3.1329221551048474
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 2.2800000000000002
        e_s_pct: 2.053678158517869e-07
        delta_pct: 46.45974462321442
        finite: true
      sine:
        M_e_n: 71.6005104511272
        mu_n: -1.419586418390661
        sigma_n: 42.175870780121485
        finite: true
        healthy: false
        health_reasons: 'estimated force departs from the true one: RMS 225.8 N over [19.00, 20.00) s
          > 100 N (2.5 % of A)'
      sine_estimated:
        M_e_n: 224.31111694447384
        mu_n: -0.27231818427759713
        sigma_n: 140.20328237319285
        finite: true
  robust_validation:
    rigs: 32
    seed: 7001
    horizon_s: 20.0
    specs:
      overshoot_pct:
        limit: 5.0
        unit: '%'
        run: square
        pass_rate: 0.78125
        worst_value: 5.998209449140108
        worst_margin: -0.9982094491401083
        median_value: 3.9253998750771872
        worst_rig:
          depth_m: 108.77504502940873
          temperature_c: 4.078532185642554
          beta_scale: 0.87577300871756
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
        pass_rate: 0.9375
        worst_value: 0.33
        worst_margin: -0.030000000000000027
        median_value: 0.1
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
      sine_max_error_n:
        limit: 60.0
        unit: N
        run: sine
        pass_rate: 0.25
        worst_value: 95.6681883847163
        worst_margin: -35.6681883847163
        median_value: 67.26624366204715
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
