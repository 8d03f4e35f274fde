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
  w0_rad_per_s: 1159.897288948154
  k1_per_s: 130.94160078661525
  k2_per_s: 435.8826741581505
  lambda1: 0.0011581379608547975
  lambda2: 0.14114666302141565
  tau_s: 0.001605037038438831
  kappa: 0.012560666523956515
  gamma: 1.1828699042983347e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 2.229794108314116e-06
  scale_de3_s_per_pa: 4.874858477570974e-07
  centres_e3: [-4.586342182422097, -1.4125677922991762, 1.8650634891672282, 5.061450645833558, 7.977230392102104,
    10.725232392726546, 13.403790128696329]
  widths_e3: [0.9921270907152407, 0.3369298253042228, 4.11906448881, 0.7410991867617869, 0.5029300866262265,
    0.3591976214926431, 0.400341028886924]
  centres_de3: [-5.065882599597555, -2.220684273493455, 0.4859604862733704, 3.349774454265656, 4.79626101445311,
    5.838008231349118, 6.936635483544348]
  widths_de3: [3.8043641835732585, 2.6560485242002105, 1.590436897014349, 0.15994010432666475, 0.43330938490161774,
    1.146989036074347, 1.472479357984699]
  centres_u1: [-3.0, -1.3440820507669116, 0.5361650297319178, 1.949249650285946, 2.5685121871050267, 2.8794268756790444,
    3.0]
  centres_u2: [-1.0, -0.8481399382189552, -0.7404702011975913, 0.5384758877953435, 0.8707017682113427,
    0.9360817732751858, 1.0]
  delta_k1_per_s: 7.61981791321644
  delta_k2_per_s: 965.7854432622665
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 116.1758058924836
  prefilter_tau_x_p_s: 0.008607751331584963
  prefilter_tau_p_s: 0.0007496441707174539
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T01:40:57Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 2.6555866726505717
  iterations: 160
  best_iteration: 110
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
      training_plant_precision: default
  wall_s: 243.2328122459985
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
        t_s_s: 0.08
        e_s_pct: 1.2880718713859096e-13
        delta_pct: 1.6552916188850988
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 6.923528417246416e-14
        delta_pct: 3.103812028500147
        finite: true
      sine:
        M_e_n: 26.980194214060255
        mu_n: 0.19990722862766996
        sigma_n: 9.289874981895842
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.903903552176853
        mu_n: 0.18964884185313088
        sigma_n: 3.3252684904784386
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
        e_s_pct: 1.6416379367001354e-13
        delta_pct: 2.0079498818343384
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 8.253664418589324e-14
        delta_pct: 2.890695817978758
        finite: true
      sine:
        M_e_n: 30.09539015186943
        mu_n: 0.19601475078515562
        sigma_n: 15.542341057193104
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 17.53844026663309
        mu_n: 0.17048469380739636
        sigma_n: 3.0359236708783803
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
        t_s_s: 0.17
        e_s_pct: 4.552020982373506e-13
        delta_pct: 0.010292040442573126
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 1.8349055608268828e-13
        delta_pct: 23.7546108266743
        finite: true
      sine:
        M_e_n: 60.77032713841828
        mu_n: 0.31976717423438517
        sigma_n: 42.639632124121256
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 10.20402008873005
        mu_n: 0.15837582568932668
        sigma_n: 2.7248733270861054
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
        worst_value: 2.915533120012242
        worst_margin: 0.08446687998775815
        median_value: 1.2953110649348674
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
        run: square
        pass_rate: 1.0
        worst_value: 0.19
        worst_margin: 0.10999999999999999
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
        worst_value: 85.32866270751128
        worst_margin: -25.328662707511285
        median_value: 65.31764810499914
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
