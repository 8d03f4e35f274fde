# Tuned eabc gains (hydrajax tune): start baseline, depths 0, 4500, 11000 m, references square, sine.
# Report: tuned_eabc.md.  metrics: Table 3/4 indices per depth, before/after, 20 s.
schema: hydrajax.gains/v1
controller: eabc
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: jw
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 55.145251148265686
  k1_per_s: 122.37624764767565
  k2_per_s: 1282.295007604833
  lambda1: 0.0016196626871130943
  lambda2: 0.11819843255164379
  tau_s: 0.001170431753727938
  kappa: 0.9596202497154417
  gamma: 2.6307663429576004e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T09:34:10Z'
  source: hydrajax tune
  start: baseline
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.025816293226009285
  iterations: 275
  best_iteration: 250
  seed: 0
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
    truth_lines: fitted, n = 6
    estimator_lines: jw, n = 4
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
  wall_s: 258.36258022599986
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.71
        e_s_pct: 0.02421463124602087
        delta_pct: 24.142745787918578
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.71
        e_s_pct: 0.023355366863631617
        delta_pct: 24.142598338495734
        finite: true
      sine:
        M_e_n: 63.16754041089723
        mu_n: -0.6860972840296635
        sigma_n: 8.13931233878348
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 63.175966845323146
        mu_n: -0.683424205474269
        sigma_n: 8.132668222183607
        finite: true
    after:
      square:
        t_s_s: 0.13
        e_s_pct: 0.0032377498413608237
        delta_pct: 17.66050934579016
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.13
        e_s_pct: 0.0022098050084875926
        delta_pct: 19.062374236491678
        finite: true
      sine:
        M_e_n: 13.373996297459763
        mu_n: -0.1096634871693606
        sigma_n: 0.6545843142620148
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 13.12639943912054
        mu_n: -0.09345966661223128
        sigma_n: 0.6214384492511585
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.66
        e_s_pct: 0.006561808870488222
        delta_pct: 28.563068928617575
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.66
        e_s_pct: 0.006077620346744652
        delta_pct: 28.55763219041992
        finite: true
      sine:
        M_e_n: 51.84759167398008
        mu_n: -0.4008903820477023
        sigma_n: 5.562569992169264
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 51.840735417047654
        mu_n: -0.4000961836165867
        sigma_n: 5.5547248357006245
        finite: true
    after:
      square:
        t_s_s: 0.17
        e_s_pct: 0.003992155291711242
        delta_pct: 42.02779743559754
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 0.001987157782252211
        delta_pct: 43.29146703665499
        finite: true
      sine:
        M_e_n: 11.029674632867788
        mu_n: -0.01708884791452931
        sigma_n: 0.44131183228192084
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 11.08227414084826
        mu_n: -0.011179564272074942
        sigma_n: 0.4264794596268769
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.62
        e_s_pct: 0.0009373838428875841
        delta_pct: 35.06366916332388
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.62
        e_s_pct: 0.0007424876097559263
        delta_pct: 35.05326302064022
        finite: true
      sine:
        M_e_n: 46.64375440277995
        mu_n: -0.2795837252619366
        sigma_n: 9.158025545913281
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 46.626557267965765
        mu_n: -0.2793591915561879
        sigma_n: 9.155157610184345
        finite: true
    after:
      square:
        t_s_s: 0.43
        e_s_pct: 0.002814267936849319
        delta_pct: 75.90551972100424
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.43
        e_s_pct: 0.0006506294777971107
        delta_pct: 74.96552305100673
        finite: true
      sine:
        M_e_n: 10.331050840579575
        mu_n: 0.04725628909569102
        sigma_n: 0.524806953594672
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 10.219705814910578
        mu_n: 0.04831605774036001
        sigma_n: 0.5157935869488954
        finite: true
