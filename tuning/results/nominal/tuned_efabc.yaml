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
  w0_rad_per_s: 23.176157544177425
  k1_per_s: 43.59382470925121
  k2_per_s: 1070.590175963669
  lambda1: 0.003621245251239969
  lambda2: 0.13180224901673213
  tau_s: 0.0014895483567186549
  kappa: 0.9884239056112722
  gamma: 3.722954147342896e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 2.8103825892049854e-06
  scale_de3_s_per_pa: 1.9972006015380366e-07
  centres_e3: [-6.414901888098629, -4.674107444738281, -2.3879817879060172, -1.2842683130885253, 1.9357993312188877,
    4.489474286658261, 7.141959162555144]
  widths_e3: [0.4671266428932317, 0.20227921184573405, 4.1585475557739136, 0.4133509453735577, 0.21570440243249114,
    0.4762978002519594, 0.4211308990203414]
  centres_de3: [-5.0780277364531665, -2.353364423958258, 0.2594840225674373, 2.779097258433182, 5.558731429603512,
    7.581895991156124, 9.339363985882192]
  widths_de3: [0.13100810058642837, 0.4160799240766936, 2.7340133792115564, 1.667058856420355, 0.381938361391364,
    0.23380570902148687, 0.6148023957991877]
  centres_u1: [-3.0, -1.5462765892207204, 0.23142971138444413, 1.9566322326427548, 2.4072498559291304,
    2.722768089824508, 3.0]
  centres_u2: [-1.0, -0.26671467512426605, 0.3685607259473904, 0.664810337443805, 0.7498578620466483,
    0.8734910700997673, 1.0]
  delta_k1_per_s: 11.9712398146581
  delta_k2_per_s: 157.53363075656495
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-17T05:22:38Z'
  source: hydrajax tune
  start: baseline
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.02182556558607971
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
  wall_s: 203.43225615099982
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.52
        e_s_pct: 0.04700601464298972
        delta_pct: 21.504353273377614
        finite: true
      square_estimated:
        t_s_s: 0.52
        e_s_pct: 0.04533730919823665
        delta_pct: 21.502657239693168
        finite: true
      sine:
        M_e_n: 68.63498588242126
        mu_n: -0.8811610875726854
        sigma_n: 13.355157145341174
        finite: true
      sine_estimated:
        M_e_n: 68.64837740653518
        mu_n: -0.875685760579071
        sigma_n: 13.348553810816371
        finite: true
    after:
      square:
        t_s_s: 0.19
        e_s_pct: 0.002878852462676264
        delta_pct: 25.339938528932
        finite: true
      square_estimated:
        t_s_s: 0.19
        e_s_pct: 0.002094224151397043
        delta_pct: 22.768890229622933
        finite: true
      sine:
        M_e_n: 14.07247620490606
        mu_n: -0.14503782514557953
        sigma_n: 0.755516485276617
        finite: true
      sine_estimated:
        M_e_n: 13.766130875028693
        mu_n: -0.14286968255881127
        sigma_n: 0.747628846809799
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.67
        e_s_pct: 0.011084182717380486
        delta_pct: 27.17604481593873
        finite: true
      square_estimated:
        t_s_s: 0.67
        e_s_pct: 0.010265762232751854
        delta_pct: 27.173085126908653
        finite: true
      sine:
        M_e_n: 53.59000785190433
        mu_n: -0.4525442033070559
        sigma_n: 5.377045470629621
        finite: true
      sine_estimated:
        M_e_n: 53.59097940978471
        mu_n: -0.4512546381529319
        sigma_n: 5.365638275777116
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 0.000737204201873169
        delta_pct: 20.44043843676725
        finite: true
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 0.00017539176996046992
        delta_pct: 21.872529898525205
        finite: true
      sine:
        M_e_n: 11.31071902714289
        mu_n: -0.02300766051247357
        sigma_n: 0.45578954314978937
        finite: true
      sine_estimated:
        M_e_n: 11.363952308745711
        mu_n: -0.022489588487452954
        sigma_n: 0.45169685879418586
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.64
        e_s_pct: 0.0011967113106943544
        delta_pct: 35.28632384539312
        finite: true
      square_estimated:
        t_s_s: 0.64
        e_s_pct: 0.0009477657296251892
        delta_pct: 35.27874238983259
        finite: true
      sine:
        M_e_n: 46.73619909568819
        mu_n: -0.2777585798885807
        sigma_n: 8.511809725703493
        finite: true
      sine_estimated:
        M_e_n: 46.71884284996045
        mu_n: -0.27750584336055634
        sigma_n: 8.508238219355594
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 0.00048776022462084266
        delta_pct: 56.54952341067171
        finite: true
      square_estimated:
        t_s_s: 0.18
        e_s_pct: 0.00013272647885332844
        delta_pct: 56.09762486911356
        finite: true
      sine:
        M_e_n: 10.827569893514525
        mu_n: 0.05085771114048866
        sigma_n: 0.5220509929544986
        finite: true
      sine_estimated:
        M_e_n: 10.719510395199444
        mu_n: 0.051031959236297324
        sigma_n: 0.5164663574452841
        finite: true
