# Tuned efabc gains (hydrajax tune): start baseline, depths 0, 4500, 11000 m, references square, sine.
# Report: tuned_efabc.md.  metrics: Table 3/4 indices per depth, before/after, 20 s.
schema: hydrajax.gains/v1
controller: efabc
partial: false
options:
  inflow_model: velocity_compression
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 22.94250829841154
  k1_per_s: 43.82145832764223
  k2_per_s: 1076.70524784816
  lambda1: 0.003593177704592285
  lambda2: 0.13267795604397908
  tau_s: 0.001599138640495989
  kappa: 0.9881312052673664
  gamma: 3.791886204071917e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 2.7522188472075734e-06
  scale_de3_s_per_pa: 2.0413969178591557e-07
  centres_e3: [-6.427681648450623, -4.697701101270502, -2.4003235018315348, -1.3110651539304103, 1.8737472700909592,
    4.410074268718413, 7.174851747327827]
  widths_e3: [0.46715358447507777, 0.18955864466601563, 4.466674351137117, 0.41358019600584395, 0.21039871463769944,
    0.432281482562226, 0.3766965690388659]
  centres_de3: [-5.083386082224482, -2.3727125353360825, 0.23160143174372472, 2.7394561005171147, 5.5064082942866985,
    7.529723262841681, 9.287219031805645]
  widths_de3: [0.13938543480789786, 0.38485918479456765, 2.7719349197744907, 1.6759814073886585, 0.37906305531638884,
    0.2337625571864148, 0.6147789780480224]
  centres_u1: [-3.0, -1.5369983881987792, 0.23622587449824373, 1.961385704819775, 2.4090777620037693,
    2.7234046717402824, 3.0]
  centres_u2: [-1.0, -0.2656703399408672, 0.37086688141646507, 0.6656491082340286, 0.7507868830973528,
    0.8739485966155636, 1.0]
  delta_k1_per_s: 11.960019245290315
  delta_k2_per_s: 158.43316506809433
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-16T06:52:03Z'
  source: hydrajax tune
  start: baseline
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.021701205465394453
  iterations: 275
  best_iteration: 272
  seed: 0
  optax_version: 0.2.9
  config:
    controller: efabc
    start: baseline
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
    stages: [{horizon_s: 2.0, iterations: 120}, {horizon_s: 5.0, iterations: 80}, {horizon_s: 10.0, iterations: 45},
      {horizon_s: 20.0, iterations: 30}]
    learning_rate: 0.05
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
  wall_s: 610.7852878979998
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.52
        e_s_pct: 0.047006014643262005
        delta_pct: 21.504353273377866
        finite: true
      square_estimated:
        t_s_s: 0.52
        e_s_pct: 0.04533730919851621
        delta_pct: 21.502657239693256
        finite: true
      sine:
        M_e_n: 68.63498588242362
        mu_n: -0.8811610875835669
        sigma_n: 13.355157145338362
        finite: true
      sine_estimated:
        M_e_n: 68.64837740652348
        mu_n: -0.8756857605901339
        sigma_n: 13.348553810813554
        finite: true
    after:
      square:
        t_s_s: 0.22
        e_s_pct: 4.077660554094109e-05
        delta_pct: 19.819330979680466
        finite: true
      square_estimated:
        t_s_s: 0.22
        e_s_pct: 2.961518487404646e-05
        delta_pct: 20.48291945197368
        finite: true
      sine:
        M_e_n: 13.71093437195912
        mu_n: -0.14482719103070713
        sigma_n: 0.7544828555335364
        finite: true
      sine_estimated:
        M_e_n: 13.459867142097579
        mu_n: -0.14273881252415616
        sigma_n: 0.7472680131246536
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.67
        e_s_pct: 0.011084182717519297
        delta_pct: 27.176044815937505
        finite: true
      square_estimated:
        t_s_s: 0.67
        e_s_pct: 0.010265762232873612
        delta_pct: 27.1730851269072
        finite: true
      sine:
        M_e_n: 53.5900078518973
        mu_n: -0.452544203307254
        sigma_n: 5.3770454706288655
        finite: true
      sine_estimated:
        M_e_n: 53.59097940979055
        mu_n: -0.45125463815322964
        sigma_n: 5.365638275776401
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 0.00074843581154812
        delta_pct: 16.204700078828658
        finite: true
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 0.00018233239117057564
        delta_pct: 17.626158951235787
        finite: true
      sine:
        M_e_n: 11.270738186426234
        mu_n: -0.023209996050312546
        sigma_n: 0.4575904932980105
        finite: true
      sine_estimated:
        M_e_n: 11.324663338311545
        mu_n: -0.022709706544284124
        sigma_n: 0.45349857493042484
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.64
        e_s_pct: 0.0011967113101061387
        delta_pct: 35.28632384539274
        finite: true
      square_estimated:
        t_s_s: 0.64
        e_s_pct: 0.0009477657290599382
        delta_pct: 35.27874238983231
        finite: true
      sine:
        M_e_n: 46.736199095711726
        mu_n: -0.27775857988896613
        sigma_n: 8.511809725705328
        finite: true
      sine_estimated:
        M_e_n: 46.71884284997958
        mu_n: -0.2775058433611023
        sigma_n: 8.508238219357361
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 0.00048118043487386326
        delta_pct: 57.08462590262611
        finite: true
      square_estimated:
        t_s_s: 0.18
        e_s_pct: 0.00013041000978842023
        delta_pct: 56.62771256232229
        finite: true
      sine:
        M_e_n: 10.87583212215435
        mu_n: 0.05021836078361844
        sigma_n: 0.5264438615451063
        finite: true
      sine_estimated:
        M_e_n: 10.773312165738423
        mu_n: 0.05039080111016957
        sigma_n: 0.5208900283424628
        finite: true
