# Robust-tuned pi gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: pi_me60_ov5.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 135.60087293193706
  kp_ma_per_n: 0.0004677017144677096
  ki_ma_per_n_s: 0.0013043674313298688
frontend:
  dc_anchor_rad_per_s: 69.9065228687516
  prefilter_tau_x_p_s: 0.0012278642706801722
  prefilter_tau_p_s: 0.000857978862707526
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-17T19:58:27Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 5.312210332315981
  iterations: 40
  best_iteration: 40
  seed: 0
  optax_version: 0.2.9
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
  wall_s: 684.7246436620007
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 1.1073097994085402e-13
        delta_pct: 6.0139171861215575
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 1.0231815394945442e-14
        delta_pct: 9.675460037705761
        finite: true
      sine:
        M_e_n: 20.71942631615277
        mu_n: -0.10853955354900649
        sigma_n: 5.95195127839068
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.873671377478775
        mu_n: -0.1292436922654237
        sigma_n: 1.346947434842633
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 1.5029994909809828e-06
        delta_pct: 4.501702658768477
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.05
        e_s_pct: 4.975829369868734e-09
        delta_pct: 4.759184144467827
        finite: true
      sine:
        M_e_n: 31.109032209409946
        mu_n: -0.47589684177503216
        sigma_n: 7.4564950999371336
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 23.791121846641204
        mu_n: -0.4882999032824457
        sigma_n: 3.47993511541294
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.06
        e_s_pct: 2.4407351588706663e-08
        delta_pct: 3.916899952327731
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 9.60167199082207e-11
        delta_pct: 7.52272549359718
        finite: true
      sine:
        M_e_n: 26.278420612908775
        mu_n: -0.0786461980670067
        sigma_n: 12.463991523905985
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.635074696298744
        mu_n: -0.12440280663553804
        sigma_n: 1.2577762231727674
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 4.711647994099621e-06
        delta_pct: 3.916984935672576
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.05
        e_s_pct: 2.8364169111227965e-09
        delta_pct: 4.096123776613217
        finite: true
      sine:
        M_e_n: 38.1678053929335
        mu_n: -0.44103920247695555
        sigma_n: 13.627536709406483
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.824557347512993
        mu_n: -0.46993207439540663
        sigma_n: 3.325807235396839
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 1.6792991553870706e-05
        delta_pct: 1.1541738082289044
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.03
        e_s_pct: 5.267901428851474e-09
        delta_pct: 11.088051708006878
        finite: true
      sine:
        M_e_n: 59.40697424520593
        mu_n: 0.10320038885145755
        sigma_n: 39.8720775705236
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349943718958
        mu_n: -0.11974835060210356
        sigma_n: 1.1045746034263553
        finite: true
    after:
      square:
        t_s_s: 0.17
        e_s_pct: 3.99498751255578e-06
        delta_pct: 2.666487453175955
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 2.0331560790509687e-10
        delta_pct: 28.489020851868602
        finite: true
      sine:
        M_e_n: 72.08001152696835
        mu_n: -0.28130157829403074
        sigma_n: 40.836071711015585
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.679170545461687
        mu_n: -0.4520634237190119
        sigma_n: 3.1303900682982113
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
        pass_rate: 0.8125
        worst_value: 5.697981367583384
        worst_margin: -0.6979813675833837
        median_value: 3.95242181877893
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
        pass_rate: 0.875
        worst_value: 0.33
        worst_margin: -0.030000000000000027
        median_value: 0.09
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
        pass_rate: 0.28125
        worst_value: 93.55703225823098
        worst_margin: -33.557032258230976
        median_value: 68.22520296176549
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
    pass_all: 0.1875
    diverged: 0
