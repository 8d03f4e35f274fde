# Tuned efabc gains (hydrajax tune): start baseline, depths 0, 4500, 11000 m, references square, sine.
# Report: tuned_efabc.md.  metrics: Table 3/4 indices per depth, before/after, 20 s.
schema: hydrajax.gains/v1
controller: efabc
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: jw
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 98.55336277030041
  k1_per_s: 35.876601857370545
  k2_per_s: 1137.3032528434715
  lambda1: 0.0023804952018580587
  lambda2: 2.6684308899783726
  tau_s: 0.003264412857836239
  kappa: 0.999674495003383
  gamma: 3.175275467432401e-24
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 6.112150059901474e-06
  scale_de3_s_per_pa: 2.04071921671612e-07
  centres_e3: [-6.530568871445252, -4.782718328036549, -2.8051174423344785, -1.0022037721165087, 1.2833420057034908,
    3.0134364328170418, 5.068621952418957]
  widths_e3: [0.24772447310783371, 1.6374871072586683, 2.6420002161104508, 0.4735664551589258, 0.4038427963127946,
    0.8076412926155838, 0.8309316895987618]
  centres_de3: [-6.342964200354845, -4.594544761430392, -2.7966528615757134, -0.7502250765780181, 1.5769541096083706,
    3.33901740180505, 5.155876691690674]
  widths_de3: [0.3131156975112628, 0.2803295313961098, 0.39120139462458187, 2.2896696680617317, 0.3862668122505761,
    0.5138113791451387, 0.8720786479865428]
  centres_u1: [-3.0, -1.3043174706799747, 0.09056956742592304, 1.847421631354404, 2.272026870187185, 2.635215656753342,
    3.0]
  centres_u2: [-1.0, -0.3803906923893122, 0.2065527028812848, 0.6561512462335064, 0.7644042393815291,
    0.8823523319219262, 1.0]
  delta_k1_per_s: 7.067104898008617
  delta_k2_per_s: 311.2670905854034
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T09:29:47Z'
  source: hydrajax tune
  start: baseline
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.09813297703273152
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
  wall_s: 268.22645863599996
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.73
        e_s_pct: 0.024469342268291706
        delta_pct: 26.321421266854937
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.73
        e_s_pct: 0.023600567862768346
        delta_pct: 26.320941397928344
        finite: true
      sine:
        M_e_n: 63.058194499515324
        mu_n: -0.6774610974927918
        sigma_n: 8.122590877904884
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 63.0666243174761
        mu_n: -0.6747880778578426
        sigma_n: 8.115933171623764
        finite: true
    after:
      square:
        t_s_s: 0.3
        e_s_pct: 0.0074568490983417625
        delta_pct: 30.016638120572704
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.3
        e_s_pct: 0.006302933168217578
        delta_pct: 29.407189554959974
        finite: true
      sine:
        M_e_n: 22.065941457522406
        mu_n: -0.2794036843480308
        sigma_n: 1.6827522114039681
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.974881678096658
        mu_n: -0.24703844313613024
        sigma_n: 1.6461539541505938
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.67
        e_s_pct: 0.006626416659510483
        delta_pct: 29.913939959463253
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.67
        e_s_pct: 0.006137187526260391
        delta_pct: 29.90962595152928
        finite: true
      sine:
        M_e_n: 51.82661975160478
        mu_n: -0.39725613362449863
        sigma_n: 5.555359906166721
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 51.81973019663785
        mu_n: -0.3964619509473533
        sigma_n: 5.54750698915895
        finite: true
    after:
      square:
        t_s_s: 0.32
        e_s_pct: 0.008012886969866372
        delta_pct: 41.093165212910364
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.32
        e_s_pct: 0.005730339471227921
        delta_pct: 40.84842235189819
        finite: true
      sine:
        M_e_n: 16.89208485010043
        mu_n: -0.11831291915680472
        sigma_n: 1.212606779723697
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.97333558813102
        mu_n: -0.09363190920051097
        sigma_n: 1.1352026586329897
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.64
        e_s_pct: 0.0009468053291826664
        delta_pct: 36.59438553622376
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.64
        e_s_pct: 0.0007498562132268489
        delta_pct: 36.58701934773994
        finite: true
      sine:
        M_e_n: 46.65057177286013
        mu_n: -0.2680848877037263
        sigma_n: 9.1574137732211
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 46.633314266801065
        mu_n: -0.2678603743470494
        sigma_n: 9.15454426086698
        finite: true
    after:
      square:
        t_s_s: 0.44
        e_s_pct: 0.0042390503789179095
        delta_pct: 60.483059456583334
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 0.0018315500629790904
        delta_pct: 60.44685292853453
        finite: true
      sine:
        M_e_n: 15.633121832902308
        mu_n: -0.023903482479367428
        sigma_n: 1.9419914229908617
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 15.570565459511023
        mu_n: -0.016939446160964083
        sigma_n: 1.9209661300295475
        finite: true
