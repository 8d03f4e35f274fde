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
  w0_rad_per_s: 23.11768896612248
  k1_per_s: 43.3367573167301
  k2_per_s: 1075.914244876687
  lambda1: 0.003632413695972834
  lambda2: 0.1302093196105562
  tau_s: 0.001478396484358876
  kappa: 0.9884226118458392
  gamma: 3.70983391230447e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 2.812674150857497e-06
  scale_de3_s_per_pa: 2.0011276590060263e-07
  centres_e3: [-6.404503273239753, -4.65499479800554, -2.354810460395113, -1.2348724666274222, 2.0066654206396963,
    4.5803197058951035, 7.21229903325071]
  widths_e3: [0.46710858596783905, 0.1998937731513823, 4.026687707362317, 0.41412188634952185, 0.2173266511198955,
    0.4997425944095694, 0.4313392500163013]
  centres_de3: [-5.074869170682838, -2.348232063687976, 0.26777697512542753, 2.7918336673215443, 5.577646498103773,
    7.6007973831474605, 9.358262360306739]
  widths_de3: [0.13160041950094842, 0.41482405270333966, 2.7037580806786012, 1.6618586785742722, 0.3834726591645678,
    0.2338098742028159, 0.6148053040802842]
  centres_u1: [-3.0, -1.5526591333961783, 0.2207845836691802, 1.9513155085995137, 2.4050835932900014,
    2.721764611928273, 3.0]
  centres_u2: [-1.0, -0.26677817746736066, 0.3693738910691209, 0.6660638981651175, 0.7508765144897613,
    0.8739910772102517, 1.0]
  delta_k1_per_s: 11.92760438863586
  delta_k2_per_s: 159.26088433558232
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-16T10:07:11Z'
  source: hydrajax tune
  start: baseline
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.021903862464908035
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
  wall_s: 185.1430615900008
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
        e_s_pct: 0.0028724665938425456
        delta_pct: 22.834995343687
        finite: true
      square_estimated:
        t_s_s: 0.19
        e_s_pct: 0.002092225232183182
        delta_pct: 20.10157841022981
        finite: true
      sine:
        M_e_n: 14.14382138888859
        mu_n: -0.1447660820023894
        sigma_n: 0.7554401372445713
        finite: true
      sine_estimated:
        M_e_n: 13.825992326834161
        mu_n: -0.14261802885804123
        sigma_n: 0.7474070257134457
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
        e_s_pct: 0.0007462008122195129
        delta_pct: 20.874409220312465
        finite: true
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 0.00019393672425428574
        delta_pct: 22.345423531990605
        finite: true
      sine:
        M_e_n: 11.307286728268
        mu_n: -0.02288385824152585
        sigma_n: 0.4554477668625334
        finite: true
      sine_estimated:
        M_e_n: 11.361545197989098
        mu_n: -0.022370275154303346
        sigma_n: 0.4513835367469847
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
        e_s_pct: 0.00048637324350875137
        delta_pct: 56.32040764980846
        finite: true
      square_estimated:
        t_s_s: 0.18
        e_s_pct: 0.00013271256093514694
        delta_pct: 55.8684126252748
        finite: true
      sine:
        M_e_n: 10.78632147051655
        mu_n: 0.05124722074234933
        sigma_n: 0.5198369348119687
        finite: true
      sine_estimated:
        M_e_n: 10.679353081576561
        mu_n: 0.051420908305379785
        sigma_n: 0.5142749943268045
        finite: true
