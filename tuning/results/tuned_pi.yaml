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
  w0_rad_per_s: 97.08437494921722
  kp_ma_per_n: 0.0006681572102069498
  ki_ma_per_n_s: 0.007224698942370355
frontend:
  dc_anchor_rad_per_s: 147.66534505350268
  prefilter_tau_x_p_s: 0.061834237408552054
  prefilter_tau_p_s: 0.019242416837413238
  line_drop_weight: 0.0
  line_drop_rad_per_s: 0.0
  edge_shaping_tau_s: 0.0601224526133727
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T15:59:36Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 2.4322415974878875
  iterations: 160
  best_iteration: 150
  seed: 0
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
    freeze: [line_drop_weight, line_drop_rad_per_s]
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
  wall_s: 380.45811429600144
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.11
        e_s_pct: 7.662492862436921e-14
        delta_pct: 3.457372289912246
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 7.651124178664759e-14
        delta_pct: 4.132108994282407
        finite: true
      sine:
        M_e_n: 21.296617616181138
        mu_n: -0.10871178658505605
        sigma_n: 6.283305003469788
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.808509724249717
        mu_n: -0.12836283961475128
        sigma_n: 1.339153484562722
        finite: true
    after:
      square:
        t_s_s: 0.13
        e_s_pct: 6.881964373792471e-05
        delta_pct: 0.4526072595547703
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.14
        e_s_pct: 8.738509791328397e-09
        delta_pct: 0.5936125453477189
        finite: true
      sine:
        M_e_n: 17.831535838623857
        mu_n: -0.09201481210458869
        sigma_n: 6.940136365087154
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 24.316734810927546
        mu_n: -0.08895961966518007
        sigma_n: 1.2073663679291002
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.13
        e_s_pct: 9.103740467253374e-09
        delta_pct: 2.606254224585678
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 3.5618086258182303e-11
        delta_pct: 3.648917906694601
        finite: true
      sine:
        M_e_n: 26.697120187490924
        mu_n: -0.07905410311787364
        sigma_n: 12.720997135753805
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.724869371878928
        mu_n: -0.12381884197723758
        sigma_n: 1.2537044981247236
        finite: true
    after:
      square:
        t_s_s: 0.14
        e_s_pct: 6.303925680640531e-05
        delta_pct: 0.5228718816374794
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.14
        e_s_pct: 1.632896328374045e-09
        delta_pct: 0.7011236278761089
        finite: true
      sine:
        M_e_n: 18.552143375341174
        mu_n: -0.07995820451813382
        sigma_n: 1.0359342901480786
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 19.42774493393937
        mu_n: -0.08581435130428494
        sigma_n: 1.0742919702786387
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.21
        e_s_pct: 5.44521313020141e-06
        delta_pct: 0.8844351189078452
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.11
        e_s_pct: 1.7011902855301743e-09
        delta_pct: 2.6110332971277104
        finite: true
      sine:
        M_e_n: 59.579645773520554
        mu_n: 0.10281817112519388
        sigma_n: 39.9931920708684
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349943393353
        mu_n: -0.11928525665893952
        sigma_n: 1.1015449521535745
        finite: true
    after:
      square:
        t_s_s: 0.21
        e_s_pct: 1.3937891488922106e-05
        delta_pct: 0.5185129870980859
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.15
        e_s_pct: 3.19359969580546e-11
        delta_pct: 1.1143442410881563
        finite: true
      sine:
        M_e_n: 42.02612634972343
        mu_n: 0.02339646658428512
        sigma_n: 27.092047303274615
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349943279324
        mu_n: -0.08268856908338401
        sigma_n: 0.8711877579501633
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
        pass_rate: 0.96875
        worst_value: 3.7224548604699974
        worst_margin: -0.7224548604699974
        median_value: 2.2702132624969806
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
        worst_value: 0.21000000000000085
        worst_margin: 0.08999999999999914
        median_value: 0.15000000000000036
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
        pass_rate: 0.65625
        worst_value: 78.40085296960706
        worst_margin: -18.400852969607058
        median_value: 55.19920633568336
        worst_rig:
          depth_m: 1310.148293151136
          temperature_c: 18.911094869001364
          beta_scale: 1.163451534622923
          stiffness_scale: 1.0666543924009115
          kq_scale: 0.9156339242095483
          p_supply_pa: 15243914.265373087
          line_length_m: 3.474
          coulomb_n: 241.37862796335776
          damping_scale: 0.5002212761541801
          noise_x_p_m: 5.0e-07
          noise_p_pa: 10000.0
          quant_x_p_m: 1.0e-06
          quant_p_pa: 0.0
          filter_tau_x_p_s: 0.0
          filter_tau_p_s: 0.0
    pass_all: 0.625
    diverged: 0
    never_settled: 0
    zero_gradient:
      horizon_s: 4.0
      batches: 2
      parameters: {}
