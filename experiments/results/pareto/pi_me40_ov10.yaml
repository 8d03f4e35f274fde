# Robust-tuned pi gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: pi_me40_ov10.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: jw
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 503.5955962632251
  kp_ma_per_n: 0.00047073147798585164
  ki_ma_per_n_s: 0.0035321816954220434
frontend:
  dc_anchor_rad_per_s: 88.41284568181564
  prefilter_tau_x_p_s: 0.00665126255943399
  prefilter_tau_p_s: 0.000922601598730152
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:03:10Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 10.199144223335825
  iterations: 40
  best_iteration: 40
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
        overshoot_pct: 10.0
        settling_time_s: 0.3
        sine_max_error_n: 40.0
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
  wall_s: 211.74158555899976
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
        t_s_s: 0.22
        e_s_pct: 1.297166818403639e-13
        delta_pct: 9.22976947656648
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.22
        e_s_pct: 8.878942026058211e-14
        delta_pct: 11.644170348825856
        finite: true
      sine:
        M_e_n: 28.266369381120654
        mu_n: -0.17159255849554847
        sigma_n: 6.577424931659848
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.60102923349342
        mu_n: -0.1816212168500915
        sigma_n: 1.8084212947454978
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
        t_s_s: 0.23
        e_s_pct: 8.753886504564434e-14
        delta_pct: 7.298705655162234
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.22
        e_s_pct: 1.1823431123048068e-14
        delta_pct: 8.126110388475126
        finite: true
      sine:
        M_e_n: 34.5339648820795
        mu_n: -0.14995989629433445
        sigma_n: 12.96468649747528
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.788426132746196
        mu_n: -0.17519256032744698
        sigma_n: 1.7017463415958072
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
        t_s_s: 0.14
        e_s_pct: 0.02282169703233592
        delta_pct: 4.215424733175951
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: .inf
        e_s_pct: 2.054261949524516e-08
        delta_pct: 44.170594264069855
        finite: true
      sine:
        M_e_n: 79.30853446301154
        mu_n: -2.798617297539202
        sigma_n: 42.60186602319611
        finite: true
        healthy: false
        health_reasons: 'estimated force departs from the true one: RMS 399.5 N over [19.00, 20.00) s
          > 100 N (2.5 % of A)'
      sine_estimated:
        M_e_n: 459.90620565004383
        mu_n: -0.14473218399856466
        sigma_n: 317.11968834686144
        finite: true
  robust_validation:
    rigs: 32
    seed: 7001
    horizon_s: 20.0
    specs:
      overshoot_pct:
        limit: 10.0
        unit: '%'
        run: square
        pass_rate: 0.875
        worst_value: 11.677323211652448
        worst_margin: -1.677323211652448
        median_value: 6.502739233702698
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
        worst_value: 0.34
        worst_margin: -0.040000000000000036
        median_value: 0.195
        worst_rig:
          depth_m: 5758.79167357623
          temperature_c: 12.325639441129015
          beta_scale: 0.8110924998708066
          stiffness_scale: 0.5969578411654269
          kq_scale: 1.0098930739599332
          p_supply_pa: 14663062.431123734
          line_length_m: 3.474
          coulomb_n: 235.57172428772364
          damping_scale: 1.7511546905845528
          noise_x_p_m: 5.0e-07
          noise_p_pa: 10000.0
          quant_x_p_m: 1.0e-06
          quant_p_pa: 0.0
          filter_tau_x_p_s: 0.0
          filter_tau_p_s: 0.0
      sine_max_error_n:
        limit: 40.0
        unit: N
        run: sine
        pass_rate: 0.0
        worst_value: 81.45681395074598
        worst_margin: -41.45681395074598
        median_value: 65.23703694431435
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
    pass_all: 0.0
    diverged: 0
