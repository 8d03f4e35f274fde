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
  w0_rad_per_s: 2365.5138778046235
  k1_per_s: 82.59546257384451
  k2_per_s: 303.0916382946051
  lambda1: 0.0009250525450345288
  lambda2: 0.15335342047434697
  tau_s: 0.0010735416438640108
  kappa: 0.009495601612504677
  gamma: 1.174963188273897e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
frontend:
  dc_anchor_rad_per_s: 197.55468410005523
  prefilter_tau_x_p_s: 0.002140947576670013
  prefilter_tau_p_s: 0.008549697676537255
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T12:23:04Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 2.4593372836273235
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
      training_plant_precision: default
      starts: 1
  wall_s: 18.51923946399984
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.43
        e_s_pct: 5.063270691607614e-12
        delta_pct: 3.2452536356686326e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.42
        e_s_pct: 5.0457629185984846e-12
        delta_pct: 3.47284538634085e-05
        finite: true
      sine:
        M_e_n: 123.4837453629317
        mu_n: -1.9333514924966544
        sigma_n: 71.73428886943768
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 115.18770933335497
        mu_n: -1.982495825998158
        sigma_n: 65.81980855817042
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 2.4158453015843406e-13
        delta_pct: 0.21161831369753373
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 2.3430857254425063e-13
        delta_pct: 0.21308959325764365
        finite: true
      sine:
        M_e_n: 21.066911927167354
        mu_n: 0.00798514261855695
        sigma_n: 9.894427471247333
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.478325044226864
        mu_n: 0.003944259161340796
        sigma_n: 7.852302315730664
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.45
        e_s_pct: 1.621401065676764e-07
        delta_pct: 0.0023821830097972454
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.43
        e_s_pct: 1.672901829579132e-07
        delta_pct: 0.002549878233776326
        finite: true
      sine:
        M_e_n: 124.24004093411907
        mu_n: -1.8262935210630427
        sigma_n: 73.15672216316779
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 106.89965618344218
        mu_n: -1.9274226807698347
        sigma_n: 60.78432581374537
        finite: true
    after:
      square:
        t_s_s: 0.11
        e_s_pct: 1.8872015061788263e-13
        delta_pct: 0.02275185112608824
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 1.0550138540565967e-13
        delta_pct: 0.03295424628064438
        finite: true
      sine:
        M_e_n: 26.47519783910839
        mu_n: 0.020230552299024852
        sigma_n: 15.780818737773995
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 14.912352059516337
        mu_n: 0.0020462194047960337
        sigma_n: 7.209558874050615
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.54
        e_s_pct: 8.573221583401392e-05
        delta_pct: 0.0011849216548057485
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.48
        e_s_pct: 8.918164189913115e-05
        delta_pct: 0.0012694457693555707
        finite: true
      sine:
        M_e_n: 152.4315883091167
        mu_n: -1.2006194725083335
        sigma_n: 95.1379478990552
        finite: true
        healthy: false
        health_reasons: error RMS 125.9 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 97.47647464466945
        mu_n: -1.5855024484948788
        sigma_n: 55.69126195180949
        finite: true
    after:
      square:
        t_s_s: 0.2
        e_s_pct: 4.661160346586258e-13
        delta_pct: 1.0686562745831907e-12
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.12
        e_s_pct: 3.410605131648481e-13
        delta_pct: 7.796660543135659e-06
        finite: true
      sine:
        M_e_n: 62.008752942618685
        mu_n: 0.16670190094231976
        sigma_n: 42.49977846276812
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 11.413651490023085
        mu_n: 0.01850403826904565
        sigma_n: 6.551985085180079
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
        worst_value: 3.4631944019742606
        worst_margin: -0.46319440197426065
        median_value: 1.7744182712806207
        worst_rig:
          depth_m: 369.8356602988813
          temperature_c: 4.181275904849446
          beta_scale: 0.7354214621573683
          stiffness_scale: 1.726190773562545
          kq_scale: 0.9878833293382389
          p_supply_pa: 15137153.517107585
          line_length_m: 3.474
          coulomb_n: 231.77719813554447
          damping_scale: 1.1548365974879915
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
        worst_value: 0.22
        worst_margin: 0.07999999999999999
        median_value: 0.11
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
        pass_rate: 0.4375
        worst_value: 85.41143373794455
        worst_margin: -25.41143373794455
        median_value: 60.99196938938232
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
    pass_all: 0.40625
    diverged: 0
    never_settled: 0
    zero_gradient:
      horizon_s: 4.0
      batches: 2
      parameters: {}
