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
  w0_rad_per_s: 1633.63571892055
  k1_per_s: 60.06960700678571
  k2_per_s: 608.2392846716542
  lambda1: 0.00041664671647107334
  lambda2: 0.23771343039382373
  tau_s: 0.0009209083597065427
  kappa: 0.011072217496216147
  gamma: 1.4508605076073525e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 2.6154362652785236e-06
  scale_de3_s_per_pa: 3.2246325103129806e-07
  centres_e3: [-4.851966438268873, -2.0341269633397108, 1.2684929885155398, 4.352665031510439, 7.2266918394382476,
    9.746814775312435, 12.244139403273575]
  widths_e3: [1.4405919563927627, 0.13682186977689792, 2.5985187270083734, 0.7686260859412287, 0.3410646063965319,
    0.45494428454166896, 0.48687676543437103]
  centres_de3: [-5.3237079908192415, -2.773994266105058, -0.4040871035039886, 1.9790555623310895, 3.787677688192766,
    5.079773878923618, 6.477350466757648]
  widths_de3: [3.984695913703929, 3.116759824571521, 2.1293265562418497, 0.192547573417325, 0.536623714528779,
    1.1502076997751345, 1.2205727866145815]
  centres_u1: [-3.0, -1.5461400538197254, -0.02121451926296203, 1.577449003172637, 2.373917480231393,
    2.810933035001173, 3.0]
  centres_u2: [-1.0, -0.8827561631770241, -0.8012659882623155, 0.484156266042725, 0.902276237825004, 0.9513868912660268,
    1.0]
  delta_k1_per_s: 6.296177281324463
  delta_k2_per_s: 1071.2369822925023
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 245.28624048809772
  prefilter_tau_x_p_s: 0.0014603918479034455
  prefilter_tau_p_s: 0.011081637146992989
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T01:23:48Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 1.6703957985580136
  iterations: 160
  best_iteration: 120
  seed: 0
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
  wall_s: 226.17530497400003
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
        e_s_pct: 2.671640686457977e-14
        delta_pct: 1.1430013924748097
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 1.978150976356119e-14
        delta_pct: 1.5147368056484538
        finite: true
      sine:
        M_e_n: 21.04071232297171
        mu_n: 0.16088532335062988
        sigma_n: 2.883603345977776
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.00601891638178
        mu_n: 0.16085688559273853
        sigma_n: 2.899104364199766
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
        t_s_s: 0.09
        e_s_pct: 2.887645678129047e-14
        delta_pct: 0.5802182220695727
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 4.2177816794719547e-14
        delta_pct: 0.7862621107959399
        finite: true
      sine:
        M_e_n: 22.822748427597595
        mu_n: 0.1546010138413014
        sigma_n: 9.114532371662767
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.89484034419415
        mu_n: 0.1442197876188111
        sigma_n: 2.6455749732514953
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
        e_s_pct: 9.322320693172516e-13
        delta_pct: 0.003210049302231255
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 2.5409008230781186e-13
        delta_pct: 6.055474997257261
        finite: true
      sine:
        M_e_n: 51.646442046132734
        mu_n: 0.2624546909948723
        sigma_n: 36.26771595613715
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 10.73106666228006
        mu_n: 0.13715921859079072
        sigma_n: 2.378856688666845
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
        worst_value: 1.7857949098711403
        worst_margin: 1.2142050901288597
        median_value: 1.1896945875854386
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
        worst_value: 0.19
        worst_margin: 0.10999999999999999
        median_value: 0.09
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
        worst_value: 79.40775245265377
        worst_margin: -19.407752452653767
        median_value: 61.28455163428015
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
    pass_all: 0.4375
    diverged: 0
