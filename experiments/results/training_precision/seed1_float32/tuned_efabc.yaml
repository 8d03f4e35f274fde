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
  w0_rad_per_s: 1657.305589193735
  k1_per_s: 93.5902797921572
  k2_per_s: 320.51643061743073
  lambda1: 0.001223983263316443
  lambda2: 0.1586903934680376
  tau_s: 0.0006506223566444372
  kappa: 0.009998633210350405
  gamma: 8.479263347934251e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 3.637750123834237e-06
  scale_de3_s_per_pa: 1.0235290045383053e-06
  centres_e3: [-4.635909660183555, -1.649882204490766, 2.039965238573563, 5.243220993854081, 8.157768843046433,
    10.980650336867086, 13.531977967355827]
  widths_e3: [1.4381715324495228, 0.2034432322237143, 1.3551080050477795, 0.6876956804155935, 0.5052265279969562,
    0.34436642882401897, 0.45088829664384]
  centres_de3: [-4.551212572776493, -1.248944042742799, 1.9195032841224573, 5.000695468748431, 6.651353183396677,
    7.695067096588117, 8.819486482236108]
  widths_de3: [5.008295160851297, 3.8579572421649133, 3.083848882311271, 0.16698026824833329, 0.9912869056201261,
    1.5231901404954873, 1.7673282079884263]
  centres_u1: [-3.0, -1.369599893248088, 0.4036526339810149, 1.8360669715045885, 2.525794192870415, 2.8633264418435447,
    3.0]
  centres_u2: [-1.0, -0.8599584179970879, -0.753042124560335, 0.11913142296332624, 0.7885591465999406,
    0.8954440665489045, 1.0]
  delta_k1_per_s: 6.604502336952503
  delta_k2_per_s: 912.6158001342568
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 166.18513215347923
  prefilter_tau_x_p_s: 0.0016426426056679565
  prefilter_tau_p_s: 0.020753408265686547
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T01:36:17Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.5072846891346704
  iterations: 160
  best_iteration: 160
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
      training_plant_precision: float32
  wall_s: 208.47830563000025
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
        e_s_pct: 2.2885160433361306e-13
        delta_pct: 3.4106051316484814e-14
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 1.7200818547280507e-13
        delta_pct: 2.2737367544323207e-14
        finite: true
      sine:
        M_e_n: 19.19139545370292
        mu_n: 0.20166999646715547
        sigma_n: 4.383003943187074
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 25.29220515719254
        mu_n: 0.21328031882583454
        sigma_n: 4.160882052241073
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
        e_s_pct: 1.2505552149377764e-13
        delta_pct: 7.958078640513123e-14
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.11
        e_s_pct: 1.3642420526593926e-13
        delta_pct: 1.2505552149377764e-13
        finite: true
      sine:
        M_e_n: 20.403133108727793
        mu_n: 0.18767600462233044
        sigma_n: 2.1420678211948876
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.758819051536282
        mu_n: 0.19183721279457566
        sigma_n: 3.805286686152695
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
        e_s_pct: 9.549694368615747e-13
        delta_pct: 0.000888091184390305
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.14
        e_s_pct: 2.2737367544323206e-13
        delta_pct: 0.04169289350033978
        finite: true
      sine:
        M_e_n: 41.557610098706135
        mu_n: 0.27700488702345655
        sigma_n: 29.045673865395717
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 11.495283987834014
        mu_n: 0.17934629826514767
        sigma_n: 3.4276480455201765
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
        worst_value: 1.7592554131045746
        worst_margin: 1.2407445868954254
        median_value: 1.0462633412852427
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
        median_value: 0.11499999999999999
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
        pass_rate: 0.84375
        worst_value: 69.62141848256624
        worst_margin: -9.621418482566241
        median_value: 55.146842922340355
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
    pass_all: 0.84375
    diverged: 0
