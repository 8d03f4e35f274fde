# Tuned pi gains (hydrajax tune): start baseline, depths 0, 4500, 11000 m, references square, sine.
# Report: tuned_pi.md.  metrics: Table 3/4 indices per depth, before/after, 20 s.
schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: jw
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 15.975803459955516
  kp_ma_per_n: 0.0014147855036520547
  ki_ma_per_n_s: 0.027015959471721515
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T09:38:13Z'
  source: hydrajax tune
  start: baseline
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.32955506727902006
  iterations: 275
  best_iteration: 275
  seed: 0
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
    truth_lines: fitted, n = 6
    estimator_lines: jw, n = 4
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
  wall_s: 239.844714674
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.17
        e_s_pct: 0.001618450666961394
        delta_pct: 13.113172398455822
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 2.665180772964959e-09
        delta_pct: 13.178161135487379
        finite: true
      sine:
        M_e_n: 20.94486117992039
        mu_n: -0.13105997356530488
        sigma_n: 1.3985170439492585
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.9162644799735
        mu_n: -0.12839269701025444
        sigma_n: 1.388010619279693
        finite: true
    after:
      square:
        t_s_s: 0.08
        e_s_pct: 0.0007326303476871772
        delta_pct: 35.63111746706238
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 1.793910087144468e-11
        delta_pct: 38.54401204665962
        finite: true
      sine:
        M_e_n: 12.56634997855311
        mu_n: -0.024052988568569314
        sigma_n: 0.4323304136363638
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349944894558
        mu_n: -0.023812007113537526
        sigma_n: 0.4342781884259379
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 0.0009811590458451746
        delta_pct: 14.193399431069952
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 3.332329470140394e-10
        delta_pct: 14.553086402430948
        finite: true
      sine:
        M_e_n: 20.716943951079983
        mu_n: -0.12467102682661295
        sigma_n: 1.3519453490228595
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.71797624300394
        mu_n: -0.12387763443544147
        sigma_n: 1.3452138178438107
        finite: true
    after:
      square:
        t_s_s: 0.08
        e_s_pct: 0.0005483284325251815
        delta_pct: 45.2463052292386
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 2.768615559034515e-12
        delta_pct: 43.682874044129925
        finite: true
      sine:
        M_e_n: 12.566350015704483
        mu_n: -0.02312342537064836
        sigma_n: 0.4315584046265686
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349943854505
        mu_n: -0.02297476078933171
        sigma_n: 0.42864664537892416
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 0.0005363362340281129
        delta_pct: 20.350407045027826
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 1.6178773876163174e-11
        delta_pct: 20.434276905479123
        finite: true
      sine:
        M_e_n: 22.363580268918287
        mu_n: -0.11970273801026712
        sigma_n: 1.3272319734566964
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 22.233332537788705
        mu_n: -0.11947799780646805
        sigma_n: 1.3228594460728391
        finite: true
    after:
      square:
        t_s_s: 0.14
        e_s_pct: 0.0004987523397205677
        delta_pct: 63.56571180138669
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.14
        e_s_pct: 2.1907453628955407e-13
        delta_pct: 61.37074942874049
        finite: true
      sine:
        M_e_n: 15.79643347949135
        mu_n: -0.022290528903907886
        sigma_n: 0.5267865311758853
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 15.387331617658235
        mu_n: -0.022158635817846942
        sigma_n: 0.5150304521736749
        finite: true
