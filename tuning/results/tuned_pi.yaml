# Robust-tuned pi gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: tuned_pi.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: jw
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 86.80045149662469
  kp_ma_per_n: 0.0005939641495796878
  ki_ma_per_n_s: 0.011283623353819688
frontend:
  dc_anchor_rad_per_s: 83.04106314408602
  prefilter_tau_x_p_s: 0.03473608795380759
  prefilter_tau_p_s: 0.010517618317023738
  line_drop_weight: 0.7331748224179792
  line_drop_rad_per_s: 0.5080505287892896
  edge_shaping_tau_s: 0.04961224262097656
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T15:20:13Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 2.7383039180160167
  iterations: 160
  best_iteration: 160
  seed: 1
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
    physics_hash: sha256:2dca5889576e2fa7bdfcbb4b8720b1c066398d15a31dc41b369ebfff7a76b130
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
    seed: 1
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
  wall_s: 371.3153601619997
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.11
        e_s_pct: 4.5821698612030564e-05
        delta_pct: 4.020523752563782
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 1.1218569534321431e-07
        delta_pct: 4.171827862361738
        finite: true
      sine:
        M_e_n: 21.10430635184761
        mu_n: -0.4518232854632002
        sigma_n: 3.1523371964334475
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.851891891708963
        mu_n: -0.1284514901281035
        sigma_n: 1.34490899895638
        finite: true
    after:
      square:
        t_s_s: 0.11
        e_s_pct: 0.002375119217437941
        delta_pct: 0.24642844350497628
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 5.790175886204452e-07
        delta_pct: 0.23889170188490427
        finite: true
      sine:
        M_e_n: 18.790268831256558
        mu_n: -0.5324129599420486
        sigma_n: 3.427955983125475
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 22.997355646321587
        mu_n: -0.05706115662318993
        sigma_n: 1.0006150272829506
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.13
        e_s_pct: 9.1829621490092e-05
        delta_pct: 3.733644841521482
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 2.1981578800023274e-07
        delta_pct: 3.714977074924855
        finite: true
      sine:
        M_e_n: 25.970903183661704
        mu_n: -0.8013458978743359
        sigma_n: 5.495955074782754
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.818708031737053
        mu_n: -0.1239984710763265
        sigma_n: 1.2644725461834772
        finite: true
    after:
      square:
        t_s_s: 0.13
        e_s_pct: 0.004784779343313176
        delta_pct: 0.5548648704096877
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 1.1570570484309428e-06
        delta_pct: 0.46840818400424955
        finite: true
      sine:
        M_e_n: 20.276744239834848
        mu_n: -1.049696949696471
        sigma_n: 4.518091786242101
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 19.102730380944926
        mu_n: -0.05509598140004015
        sigma_n: 0.8636210244593742
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.19
        e_s_pct: 0.0002373348408078755
        delta_pct: 4.045308523992844
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.11
        e_s_pct: 5.925793384449208e-07
        delta_pct: 2.7184178543185453
        finite: true
      sine:
        M_e_n: 53.99515325077337
        mu_n: -2.2744869956862694
        sigma_n: 15.853869638648492
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349943401876
        mu_n: -0.11985004940345594
        sigma_n: 1.127698858588656
        finite: true
    after:
      square:
        t_s_s: 0.19
        e_s_pct: 0.014697502513000248
        delta_pct: 1.6602550329685188
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.12
        e_s_pct: 3.562665825825207e-06
        delta_pct: 1.0352093344022932
        finite: true
      sine:
        M_e_n: 46.91419242508459
        mu_n: -3.2227327175609917
        sigma_n: 19.921564769473452
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.56634994344808
        mu_n: -0.05330495757608285
        sigma_n: 0.6577775353710289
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
        pass_rate: 0.625
        worst_value: 3.6894341672784776
        worst_margin: -0.6894341672784776
        median_value: 2.8881172888895206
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
      settling_time_s:
        limit: 0.3
        unit: s
        run: square+staircase
        pass_rate: 1.0
        worst_value: 0.20000000000000107
        worst_margin: 0.09999999999999892
        median_value: 0.13000000000000078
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
        pass_rate: 0.59375
        worst_value: 72.79128400462628
        worst_margin: -12.791284004626277
        median_value: 57.599536376075974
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
    pass_all: 0.34375
    diverged: 0
    never_settled: 0
    zero_gradient:
      horizon_s: 4.0
      batches: 2
      parameters: {}
