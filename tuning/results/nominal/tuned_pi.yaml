# Tuned pi gains (hydrajax tune): start baseline, depths 0, 4500, 11000 m, references square, sine.
# Report: tuned_pi.md.  metrics: Table 3/4 indices per depth, before/after, 20 s.
schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 30.0
  kp_ma_per_n: 0.0015183243653129714
  ki_ma_per_n_s: 0.032791935992953256
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-13T04:33:47Z'
  source: hydrajax tune
  start: baseline
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.29756259656341
  iterations: 275
  best_iteration: 275
  seed: 0
  optax_version: 0.2.9
  config:
    controller: pi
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
  wall_s: 510.64821994999875
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.17
        e_s_pct: 0.002202917220354152
        delta_pct: 12.839107624855185
        finite: true
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 3.6526946587400743e-09
        delta_pct: 13.426115416924631
        finite: true
      sine:
        M_e_n: 20.78511985408532
        mu_n: -0.13473373963945565
        sigma_n: 1.4159174109519388
        finite: true
      sine_estimated:
        M_e_n: 20.606548361168343
        mu_n: -0.12927390365952882
        sigma_n: 1.3924119743597527
        finite: true
    after:
      square:
        t_s_s: 0.08
        e_s_pct: 0.0011954321445543884
        delta_pct: 46.342936679623634
        finite: true
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 3.0162118491716685e-10
        delta_pct: 39.19627384091045
        finite: true
      sine:
        M_e_n: 12.566349954396129
        mu_n: -0.025215938608517775
        sigma_n: 0.4293774586937063
        finite: true
      sine_estimated:
        M_e_n: 12.566349945581306
        mu_n: -0.019755615101886094
        sigma_n: 0.4000959536073365
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 0.001194081079397506
        delta_pct: 13.416009853332936
        finite: true
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 4.074782964380574e-10
        delta_pct: 14.18271100042548
        finite: true
      sine:
        M_e_n: 20.319464172871257
        mu_n: -0.12574857779358253
        sigma_n: 1.3564928610739724
        finite: true
      sine_estimated:
        M_e_n: 20.368190576530935
        mu_n: -0.12446153541337711
        sigma_n: 1.345951630306321
        finite: true
    after:
      square:
        t_s_s: 0.1
        e_s_pct: 0.0012361404500734353
        delta_pct: 37.73733657789455
        finite: true
      square_estimated:
        t_s_s: 0.12
        e_s_pct: 6.426125764846801e-11
        delta_pct: 35.04348252630639
        finite: true
      sine:
        M_e_n: 12.566349912618819
        mu_n: -0.020307227876847158
        sigma_n: 0.3979050993728637
        finite: true
      sine_estimated:
        M_e_n: 12.56634993540556
        mu_n: -0.019020234191994834
        sigma_n: 0.399351081259984
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.17
        e_s_pct: 0.0005784487130142679
        delta_pct: 19.004460097861898
        finite: true
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 1.7525167095300278e-11
        delta_pct: 18.956532241248826
        finite: true
      sine:
        M_e_n: 21.832258905399634
        mu_n: -0.12019463054974097
        sigma_n: 1.3269630570417987
        finite: true
      sine_estimated:
        M_e_n: 21.735145027903215
        mu_n: -0.11994180053652448
        sigma_n: 1.321999753297906
        finite: true
    after:
      square:
        t_s_s: 0.13
        e_s_pct: 0.001799306932351442
        delta_pct: 60.265919313549574
        finite: true
      square_estimated:
        t_s_s: 0.13
        e_s_pct: 8.312099453178235e-12
        delta_pct: 58.33828294390844
        finite: true
      sine:
        M_e_n: 14.010220416265284
        mu_n: -0.018581005295792704
        sigma_n: 0.4735188504233347
        finite: true
      sine_estimated:
        M_e_n: 13.497828045149616
        mu_n: -0.018329328096710087
        sigma_n: 0.46034272208621463
        finite: true
