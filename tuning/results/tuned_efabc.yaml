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
  w0_rad_per_s: 23.143256595369273
  k1_per_s: 42.365294585117134
  k2_per_s: 1072.574855345964
  lambda1: 0.0036368258615180164
  lambda2: 0.13496822819096685
  tau_s: 0.001592769698991187
  kappa: 0.98815771915321
  gamma: 3.6438432532862907e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 2.3503836680683717e-06
  scale_de3_s_per_pa: 2.0338237042659436e-07
  centres_e3: [-6.382888499473594, -4.615141431827689, -2.2823029316516346, -1.0947583889732275, 2.25431521615299,
    4.835071224629095, 7.281518652405577]
  widths_e3: [0.4671910158154057, 0.1907241200890445, 3.4409942987766824, 0.4131805660379211, 0.23522059652158697,
    0.5975516701601247, 0.52911909768111]
  centres_de3: [-5.059996816164999, -2.3261054700235206, 0.30115172207844854, 2.8420421509533274, 5.649156173733463,
    7.672293343984348, 9.429750141254669]
  widths_de3: [0.12990361069735393, 0.38725263601575244, 2.6088382715402174, 1.632806574747491, 0.3890536912792037,
    0.23381323240624555, 0.6148143145398589]
  centres_u1: [-3.0, -1.5871804807999645, 0.1795072808494047, 1.9298175323444573, 2.3970869608520156,
    2.7186815236201944, 3.0]
  centres_u2: [-1.0, -0.26949124636676036, 0.36455719976796885, 0.6657496952517115, 0.7505757218317219,
    0.8738377671743243, 1.0]
  delta_k1_per_s: 11.93462406444995
  delta_k2_per_s: 160.6836782924513
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-16T13:00:30Z'
  source: hydrajax tune
  start: baseline
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.023304419074069337
  iterations: 275
  best_iteration: 275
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
  wall_s: 184.72471304900319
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
        t_s_s: 0.13
        e_s_pct: 4.428685392304032e-05
        delta_pct: 19.748009641725027
        finite: true
      square_estimated:
        t_s_s: 0.14
        e_s_pct: 3.229028609723628e-05
        delta_pct: 18.401783590811373
        finite: true
      sine:
        M_e_n: 13.948053738348001
        mu_n: -0.14730878843553594
        sigma_n: 0.7673055349351601
        finite: true
      sine_estimated:
        M_e_n: 13.69632730948949
        mu_n: -0.1451520387860019
        sigma_n: 0.7599450107272948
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
        e_s_pct: 0.0007634633806931105
        delta_pct: 17.257163630723586
        finite: true
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 0.00018745266533949233
        delta_pct: 18.628648336077504
        finite: true
      sine:
        M_e_n: 11.358499392230593
        mu_n: -0.023547008817986204
        sigma_n: 0.46504796678568555
        finite: true
      sine_estimated:
        M_e_n: 11.412708405083066
        mu_n: -0.02303152147169345
        sigma_n: 0.46089365072680155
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
        e_s_pct: 0.0004937173735104352
        delta_pct: 56.57274306495147
        finite: true
      square_estimated:
        t_s_s: 0.18
        e_s_pct: 0.00013529844284903447
        delta_pct: 56.124026140346295
        finite: true
      sine:
        M_e_n: 10.960770907414005
        mu_n: 0.051278795629850056
        sigma_n: 0.5337171933594752
        finite: true
      sine_estimated:
        M_e_n: 10.860210056636749
        mu_n: 0.05145280209160738
        sigma_n: 0.5281961113823855
        finite: true
