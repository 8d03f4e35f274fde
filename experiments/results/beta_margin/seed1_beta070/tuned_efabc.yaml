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
  w0_rad_per_s: 1718.126440090761
  k1_per_s: 93.59065460163688
  k2_per_s: 326.55520918002185
  lambda1: 0.00121831922184503
  lambda2: 0.1618050291406461
  tau_s: 0.0006815730161005949
  kappa: 0.009985344338262273
  gamma: 8.51240925092912e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 3.647742060335125e-06
  scale_de3_s_per_pa: 1.0041080842051335e-06
  centres_e3: [-4.5652542422163656, -1.3931576454776948, 2.2831471251594206, 5.486414096683716, 8.400962293401292,
    11.223844518920707, 13.775171880905479]
  widths_e3: [1.5458270528262594, 0.25372216590254265, 1.4933841268012542, 0.6876712496758594, 0.5052337704774784,
    0.3443662161761641, 0.4508887858454437]
  centres_de3: [-4.606262196937722, -1.361114939352702, 1.7486724214476168, 4.747569990506642, 6.242097472928168,
    7.2407952646474625, 8.35959669384096]
  widths_de3: [5.062104225492582, 3.836814554819198, 3.3447939555410127, 0.132692497581939, 0.5927121245666568,
    2.021716341467842, 2.0154070741571175]
  centres_u1: [-3.0, -1.3695941649841443, 0.4036672718828713, 1.8360652490891631, 2.5257955098729097,
    2.8633267763846373, 3.0]
  centres_u2: [-1.0, -0.8659619938107034, -0.7669633736172689, 0.14849741245551518, 0.7632518068719425,
    0.8829077336095943, 1.0]
  delta_k1_per_s: 6.604566223368934
  delta_k2_per_s: 948.4967683307713
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 176.15983597507474
  prefilter_tau_x_p_s: 0.00142982170979243
  prefilter_tau_p_s: 0.019272331362857272
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T01:32:13Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.4553927521177305
  iterations: 160
  best_iteration: 150
  seed: 1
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
  wall_s: 236.73354300699975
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
        t_s_s: 0.07
        e_s_pct: 8.947154128691182e-14
        delta_pct: 0.1114671317180978
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 8.833467290969566e-14
        delta_pct: 2.0463630789890886e-13
        finite: true
      sine:
        M_e_n: 19.750783331927014
        mu_n: 0.20265009581401022
        sigma_n: 3.146416911354134
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 24.99178574498268
        mu_n: 0.21246878690832746
        sigma_n: 4.149599043369018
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
        t_s_s: 0.11
        e_s_pct: 3.4106051316484814e-14
        delta_pct: 2.501110429875553e-13
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.11
        e_s_pct: 3.5242919693700975e-14
        delta_pct: 2.0463630789890886e-13
        finite: true
      sine:
        M_e_n: 20.973212261745516
        mu_n: 0.189137951909244
        sigma_n: 3.348419846401178
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.467896244204063
        mu_n: 0.19099606072787162
        sigma_n: 3.795830547305438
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
        t_s_s: 0.2
        e_s_pct: 4.661160346586258e-13
        delta_pct: 0.0066962179011397895
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.14
        e_s_pct: 1.0231815394945443e-13
        delta_pct: 0.07841125674381147
        finite: true
      sine:
        M_e_n: 43.38701627378521
        mu_n: 0.28063750015506
        sigma_n: 30.323318617127455
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 11.414076648270726
        mu_n: 0.17842294897003882
        sigma_n: 3.4197425015131806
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
        worst_value: 2.082952388429851
        worst_margin: 0.9170476115701489
        median_value: 1.0561019280826316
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
        run: square
        pass_rate: 1.0
        worst_value: 0.21
        worst_margin: 0.09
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
        pass_rate: 0.875
        worst_value: 70.86098340812941
        worst_margin: -10.860983408129414
        median_value: 54.04166672572728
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
    pass_all: 0.875
    diverged: 0
