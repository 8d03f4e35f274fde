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
  w0_rad_per_s: 1391.7957378322265
  k1_per_s: 130.9291368877318
  k2_per_s: 379.45758442081245
  lambda1: 0.001160926868279654
  lambda2: 0.1512196024604452
  tau_s: 0.0012366743060324443
  kappa: 0.012120708841835868
  gamma: 9.636428469977849e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 1.54617840193155e-06
  scale_de3_s_per_pa: 7.809215307352796e-07
  centres_e3: [-4.808515226725402, -1.7558573829923554, 1.8029022403298476, 4.9994714382702625, 7.915238238461158,
    10.66323035162827, 13.34177294180226]
  widths_e3: [1.0761501828994937, 0.6581584213728097, 2.091130588930741, 0.7414718241855602, 0.5029820059753546,
    0.35919748950274555, 0.4003472218594289]
  centres_de3: [-4.995725307753208, -2.1055958865434152, 0.664305810974771, 3.585408609052981, 4.981679744455755,
    5.704430786542925, 6.524427764828913]
  widths_de3: [6.247920271040605, 2.870528512500312, 2.2004517674929565, 0.10643612150910192, 0.9335555318786255,
    2.448433001495382, 2.734844334572567]
  centres_u1: [-3.0, -1.3440156863200459, 0.536211364050684, 1.9491257660245473, 2.568557545224646, 2.879411183764348,
    3.0]
  centres_u2: [-1.0, -0.8490330038804899, -0.7479884129148371, 0.20828068065910865, 0.7642571448967499,
    0.8834520528596062, 1.0]
  delta_k1_per_s: 7.619395008564083
  delta_k2_per_s: 636.3137918744687
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 85.10576719014297
  prefilter_tau_x_p_s: 0.014699302834654579
  prefilter_tau_p_s: 0.0007323987231025612
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T01:45:22Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 2.6709721781910156
  iterations: 160
  best_iteration: 100
  seed: 2
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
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
    seed: 2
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
      training_plant_precision: float32
  wall_s: 227.28083889700065
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 5.412744030763861e-12
        delta_pct: 5.668203406230532e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 5.4124029702506964e-12
        delta_pct: 6.067184065159382e-05
        finite: true
      sine:
        M_e_n: 121.63022752982238
        mu_n: -1.2882246512629785
        sigma_n: 71.67416794327383
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 113.32756777975783
        mu_n: -1.3369646379475213
        sigma_n: 65.75709384760246
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 9.174527804134414e-14
        delta_pct: 2.3139237840264855
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.05
        e_s_pct: 3.9676706364844e-14
        delta_pct: 2.328006721441136
        finite: true
      sine:
        M_e_n: 25.953180245896604
        mu_n: 0.21675077231220086
        sigma_n: 9.778628863393514
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 22.46931556723009
        mu_n: 0.2049646175601702
        sigma_n: 3.803449195649603
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.4
        e_s_pct: 1.6032303210522514e-07
        delta_pct: 0.0025580228477792843
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 1.654223610785266e-07
        delta_pct: 0.0027383453736774758
        finite: true
      sine:
        M_e_n: 122.6397703007051
        mu_n: -1.273641084322426
        sigma_n: 73.10249719765845
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 105.28885233014103
        mu_n: -1.3740647300970055
        sigma_n: 60.725143390366725
        finite: true
    after:
      square:
        t_s_s: 0.1
        e_s_pct: 5.820766091346741e-14
        delta_pct: 1.5379859081020528
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 3.069544618483633e-15
        delta_pct: 2.0636725674199057
        finite: true
      sine:
        M_e_n: 29.182048925059732
        mu_n: 0.2131339450129065
        sigma_n: 15.991715578785827
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.15829691183464
        mu_n: 0.18453016220624074
        sigma_n: 3.48256755069323
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.5
        e_s_pct: 8.56409850439377e-05
        delta_pct: 0.0012048424735212394
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 8.909041076776703e-05
        delta_pct: 0.001290817781602982
        finite: true
      sine:
        M_e_n: 151.11315482794475
        mu_n: -0.7357518006256476
        sigma_n: 95.10027819499038
        finite: true
        healthy: false
        health_reasons: error RMS 125.1 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 96.12616916533955
        mu_n: -1.1187951732336154
        sigma_n: 55.64175400103411
        finite: true
    after:
      square:
        t_s_s: 0.19
        e_s_pct: 6.934897101018578e-13
        delta_pct: 0.03543908037460142
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.11
        e_s_pct: 1.8189894035458566e-13
        delta_pct: 0.42489620579624443
        finite: true
      sine:
        M_e_n: 61.37077135938411
        mu_n: 0.3431753813621866
        sigma_n: 43.04140561172005
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 10.58067496646892
        mu_n: 0.17225439083332464
        sigma_n: 3.137999528187556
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
        worst_value: 2.715886632152774
        worst_margin: 0.2841133678472261
        median_value: 1.3593236537320368
        worst_rig:
          depth_m: 2455.368816403579
          temperature_c: 13.961268381258428
          beta_scale: 1.163100337153972
          stiffness_scale: 0.7292665718042776
          kq_scale: 0.9475443256041083
          p_supply_pa: 15315324.112372654
          line_length_m: 3.747
          coulomb_n: 114.7144907207784
          damping_scale: 1.6511009113121817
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
        worst_value: 0.21
        worst_margin: 0.09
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
        pass_rate: 0.1875
        worst_value: 85.18104051891078
        worst_margin: -25.181040518910777
        median_value: 64.67161875601727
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
    pass_all: 0.1875
    diverged: 0
