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
  w0_rad_per_s: 59.01914746605614
  kp_ma_per_n: 0.0005385127874031515
  ki_ma_per_n_s: 0.0005537156000579829
frontend:
  dc_anchor_rad_per_s: 67.6256187163705
  prefilter_tau_x_p_s: 0.0007332676501501259
  prefilter_tau_p_s: 0.0006097926055480291
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T12:23:02Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 6.921021252662989
  iterations: 160
  best_iteration: 50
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
      training_plant_precision: default
      starts: 1
  wall_s: 17.575547440000264
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 1.3983481039758771e-14
        delta_pct: 6.079797498285576
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 3.342393029015511e-14
        delta_pct: 9.64919113114886
        finite: true
      sine:
        M_e_n: 21.296593977446165
        mu_n: -0.10871188120298436
        sigma_n: 6.283279951465636
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.80850567422116
        mu_n: -0.12836292197993465
        sigma_n: 1.3391502794843042
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 9.981809937073649e-05
        delta_pct: 1.7358732585885492
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.05
        e_s_pct: 0.00010225319199264505
        delta_pct: 3.9729825184462015
        finite: true
      sine:
        M_e_n: 30.44007063037762
        mu_n: -1.0388239430763624
        sigma_n: 10.555597579867072
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 22.428695871684326
        mu_n: -1.0509070483101475
        sigma_n: 6.226441347275855
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.06
        e_s_pct: 1.930050825649232e-08
        delta_pct: 3.9480631179426156
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 7.551784619863611e-11
        delta_pct: 7.478989245119874
        finite: true
      sine:
        M_e_n: 26.697091201242202
        mu_n: -0.07905421113729068
        sigma_n: 12.720971641154712
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.724863988004806
        mu_n: -0.12381892434039304
        sigma_n: 1.25370110042945
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 0.00010151495948980483
        delta_pct: 1.5938808440236472
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 0.00010103883127510472
        delta_pct: 1.623490481980582
        finite: true
      sine:
        M_e_n: 38.220240427473186
        mu_n: -0.9835247048329896
        sigma_n: 16.335752981962667
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.82299311191835
        mu_n: -1.0131027615627024
        sigma_n: 5.996397099842325
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 1.562059774767022e-05
        delta_pct: 1.1538777604711983
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.03
        e_s_pct: 4.88019156819064e-09
        delta_pct: 13.47359848926285
        finite: true
      sine:
        M_e_n: 59.57961056386685
        mu_n: 0.10281800682559071
        sigma_n: 39.99316651793981
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349943403214
        mu_n: -0.11928533902737104
        sigma_n: 1.1015408970117009
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 0.00010913600011770086
        delta_pct: 1.3238168514056952
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.15
        e_s_pct: 0.00010419204629579327
        delta_pct: 41.70644274243337
        finite: true
      sine:
        M_e_n: 74.21415982827045
        mu_n: -0.8535340529332348
        sigma_n: 43.11178451792408
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 27.77694076847115
        mu_n: -0.9729560110389373
        sigma_n: 10.39409506251338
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
        pass_rate: 0.375
        worst_value: 4.2282664213267935
        worst_margin: -1.2282664213267935
        median_value: 3.240757969686638
        worst_rig:
          depth_m: 1485.1549946350174
          temperature_c: 17.84951401340015
          beta_scale: 0.8990897774208774
          stiffness_scale: 0.7612770239072638
          kq_scale: 0.9463090477170576
          p_supply_pa: 15958648.00812752
          line_length_m: 3.747
          coulomb_n: 82.68430864600566
          damping_scale: 0.8241026680640523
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
        median_value: 0.10000000000000142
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
        pass_rate: 0.0625
        worst_value: 101.4688357549851
        worst_margin: -41.46883575498509
        median_value: 69.84434518912988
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
    pass_all: 0.0
    diverged: 0
    never_settled: 0
    zero_gradient:
      horizon_s: 4.0
      batches: 2
      parameters: {}
