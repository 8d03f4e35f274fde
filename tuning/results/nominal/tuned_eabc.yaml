# Tuned eabc gains (hydrajax tune): start baseline, depths 0, 4500, 11000 m, references square, sine.
# Report: tuned_eabc.md.  metrics: Table 3/4 indices per depth, before/after, 20 s.
schema: hydrajax.gains/v1
controller: eabc
partial: false
options:
  inflow_model: velocity_compression
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 197.6274637256904
  k1_per_s: 147.31097200560234
  k2_per_s: 1375.4122919967203
  lambda1: 0.004165922718783782
  lambda2: 0.895189980134826
  tau_s: 0.0012387798115592859
  kappa: 0.9294455471114406
  gamma: 2.252239106482083e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-13T04:24:30Z'
  source: hydrajax tune
  start: baseline
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.03616919101715203
  iterations: 275
  best_iteration: 251
  seed: 0
  optax_version: 0.2.9
  config:
    controller: eabc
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
    freeze: []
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
  wall_s: 563.7858093020004
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.51
        e_s_pct: 0.04673453112242851
        delta_pct: 19.29634753151324
        finite: true
      square_estimated:
        t_s_s: 0.51
        e_s_pct: 0.04507619144689477
        delta_pct: 19.294824857696426
        finite: true
      sine:
        M_e_n: 68.81997355612505
        mu_n: -0.9061436096845683
        sigma_n: 13.372762866044193
        finite: true
      sine_estimated:
        M_e_n: 68.83333623362068
        mu_n: -0.9006679260593804
        sigma_n: 13.366187580485352
        finite: true
    after:
      square:
        t_s_s: 0.49
        e_s_pct: 0.000318350743924725
        delta_pct: 14.323149014823638
        finite: true
      square_estimated:
        t_s_s: 0.36
        e_s_pct: 0.0007645245500818873
        delta_pct: 16.08493548508236
        finite: true
      sine:
        M_e_n: 14.302339590813009
        mu_n: -0.10167869384249965
        sigma_n: 0.7532878924504236
        finite: true
      sine_estimated:
        M_e_n: 14.036680981865361
        mu_n: -0.07397899432190838
        sigma_n: 0.7472194589366663
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.66
        e_s_pct: 0.011018832607537776
        delta_pct: 25.812802218152886
        finite: true
      square_estimated:
        t_s_s: 0.66
        e_s_pct: 0.010205680303418944
        delta_pct: 25.809620227052825
        finite: true
      sine:
        M_e_n: 53.63309230352024
        mu_n: -0.4558641419315816
        sigma_n: 5.387279171987342
        finite: true
      sine_estimated:
        M_e_n: 53.634071159662824
        mu_n: -0.45457455252830176
        sigma_n: 5.375888554166347
        finite: true
    after:
      square:
        t_s_s: 0.16
        e_s_pct: 0.00010182183158553927
        delta_pct: 41.18292370970421
        finite: true
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 4.555597967316771e-05
        delta_pct: 43.26472419151128
        finite: true
      sine:
        M_e_n: 10.946787649522687
        mu_n: -0.10289882072221042
        sigma_n: 0.6426768777966669
        finite: true
      sine_estimated:
        M_e_n: 11.140819163937461
        mu_n: -0.053470211425309486
        sigma_n: 0.44567770780711524
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.62
        e_s_pct: 0.0011871717668719838
        delta_pct: 33.89965814380025
        finite: true
      square_estimated:
        t_s_s: 0.62
        e_s_pct: 0.0009403288081758774
        delta_pct: 33.88895538726306
        finite: true
      sine:
        M_e_n: 46.73062739574115
        mu_n: -0.287576599792033
        sigma_n: 8.512872619620222
        finite: true
      sine_estimated:
        M_e_n: 46.71333256338599
        mu_n: -0.28732384090160235
        sigma_n: 8.50930281063614
        finite: true
    after:
      square:
        t_s_s: 0.39
        e_s_pct: 0.010975268596606157
        delta_pct: 77.0724916340242
        finite: true
      square_estimated:
        t_s_s: 0.39
        e_s_pct: 0.0021540907852563578
        delta_pct: 75.712874731864
        finite: true
      sine:
        M_e_n: 9.241925786875296
        mu_n: -0.061400045016519106
        sigma_n: 0.5967575891082518
        finite: true
      sine_estimated:
        M_e_n: 9.194518524020959
        mu_n: -0.016024180280095345
        sigma_n: 0.46102952275978426
        finite: true
