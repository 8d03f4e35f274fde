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
  w0_rad_per_s: 1569.7855700304008
  k1_per_s: 61.04274195835858
  k2_per_s: 590.276108981877
  lambda1: 0.0004203307844902862
  lambda2: 0.23977050272528352
  tau_s: 0.0006813511880565625
  kappa: 0.011095167853855607
  gamma: 1.6325778544145868e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 2.1747313678886664e-06
  scale_de3_s_per_pa: 4.043465062048267e-07
  centres_e3: [-5.0502969656622945, -2.5370666181822523, 0.612055936941768, 3.7088657009726482, 6.582903933125806,
    9.103034222622314, 11.600365323644155]
  widths_e3: [3.3978270826568413, 0.10678437681663648, 3.1049819228243822, 0.7632631100917238, 0.34105882180569147,
    0.4549404725427295, 0.48687355995125114]
  centres_de3: [-5.389321799099933, -2.901067275795455, -0.6038769977988161, 1.6810545442616336, 3.4118172635049677,
    4.457071512030914, 5.691960781043225]
  widths_de3: [3.6397309923188157, 3.04887081721842, 2.1661052481817262, 0.2897828793307826, 0.3396280141203307,
    1.4178895274746393, 1.4361247249275364]
  centres_u1: [-3.0, -1.5256082834326017, 0.005042575788752224, 1.5862444299221083, 2.375539013630333,
    2.810915032500035, 3.0]
  centres_u2: [-1.0, -0.8885023455751468, -0.8131108552314044, 0.5202199407558779, 0.8932067132455888,
    0.9468895847712153, 1.0]
  delta_k1_per_s: 6.2562807680845
  delta_k2_per_s: 1012.3982760338946
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 206.11384906831898
  prefilter_tau_x_p_s: 0.0014719158611744654
  prefilter_tau_p_s: 0.014071506710987086
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T01:27:42Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 1.5511211430467275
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
      training_plant_precision: float32
  wall_s: 201.9093141529993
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
        t_s_s: 0.06
        e_s_pct: 4.547473508864642e-15
        delta_pct: 0.2192656298175166
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.06
        e_s_pct: 1.3642420526593923e-14
        delta_pct: 0.4882083808132507
        finite: true
      sine:
        M_e_n: 17.69689512864073
        mu_n: 0.15209750560995539
        sigma_n: 0.7438695799067224
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.60608457935305
        mu_n: 0.15528021863112235
        sigma_n: 2.6506881961371294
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
        e_s_pct: 7.264588930411264e-14
        delta_pct: 0.09018987785638047
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 2.239630703115836e-14
        delta_pct: 0.131699661517996
        finite: true
      sine:
        M_e_n: 19.53833070853
        mu_n: 0.14674870106867338
        sigma_n: 6.381601319353966
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.652119616052012
        mu_n: 0.14072158472393007
        sigma_n: 2.41826099905242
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
        e_s_pct: 3.7516656448133293e-13
        delta_pct: -3.4106051316484814e-14
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 1.1368683772161603e-13
        delta_pct: 0.08308513488728977
        finite: true
      sine:
        M_e_n: 47.78200461401647
        mu_n: 0.25121355332972395
        sigma_n: 33.5547655061999
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 11.055220276485246
        mu_n: 0.135145381306406
        sigma_n: 2.1769278843211772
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
        worst_value: 1.9858862777762285
        worst_margin: 1.0141137222237715
        median_value: 1.1872639934456117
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
        pass_rate: 0.5
        worst_value: 76.23158310656709
        worst_margin: -16.231583106567086
        median_value: 59.74755117580617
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
    pass_all: 0.5
    diverged: 0
