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
  w0_rad_per_s: 2495.1561398401277
  k1_per_s: 92.52564823238087
  k2_per_s: 455.8050024834421
  lambda1: 0.0009379636200923232
  lambda2: 0.12085056162233383
  tau_s: 0.0008373237163061931
  kappa: 0.009159825621532322
  gamma: 3.4324961109365894e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 1.8645348055301006e-06
  scale_de3_s_per_pa: 5.730486108440227e-07
  centres_e3: [-4.732882610009328, -1.5802677472809274, 1.5901442220986919, 4.676527266919514, 7.557383249127186,
    10.344586925843126, 13.185619470607227]
  widths_e3: [3.6894935803886524, 0.18940715022312077, 3.3997537680411636, 0.6841437648503195, 0.28256945576723336,
    0.8162418336543937, 0.3190258988477371]
  centres_de3: [-4.467339327595969, -1.041503426149346, 2.34707061503822, 5.8618292274961945, 9.309463162957044,
    11.68130258917976, 14.124152011126439]
  widths_de3: [6.838418250843609, 4.783064255918182, 3.3176517226048854, 0.20423252203785905, 0.2940408453170846,
    0.46300341970790115, 0.5675430795167588]
  centres_u1: [-3.0, -1.3641967839089686, 0.40453366346164366, 1.9999516878752024, 2.495396810503885,
    2.8420913157801113, 3.0]
  centres_u2: [-1.0, -0.31936263904636886, -0.18586372045259392, 0.1683598116655769, 0.4629172956201202,
    0.7232101720462489, 1.0]
  delta_k1_per_s: 5.745907868094461
  delta_k2_per_s: 30.681117137758655
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 286.4209494758447
  prefilter_tau_x_p_s: 0.0021930807699777543
  prefilter_tau_p_s: 0.01181288626554238
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T11:24:36Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 2.244294620398087
  iterations: 160
  best_iteration: 160
  seed: 0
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
    seed: 0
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
        beta_scale: [0.62, 1.3]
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
  wall_s: 638.0836689390001
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 5.311676432029345e-12
        delta_pct: 5.6682039041788815e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 5.290416993375402e-12
        delta_pct: 6.067184522180469e-05
        finite: true
      sine:
        M_e_n: 121.63022656447174
        mu_n: -1.2882248168987116
        sigma_n: 71.67416710763248
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 113.32756681051819
        mu_n: -1.3369648032850143
        sigma_n: 65.75709301216374
        finite: true
    after:
      square:
        t_s_s: 0.08
        e_s_pct: 1.4358647604240106e-13
        delta_pct: 6.833217366875033e-06
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 1.438138497178443e-13
        delta_pct: 0.0026451803766462945
        finite: true
      sine:
        M_e_n: 18.537652319319612
        mu_n: 0.11925637473195527
        sigma_n: 9.136168278843721
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 19.164471917581466
        mu_n: 0.12057636075738498
        sigma_n: 9.755533017577433
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.4
        e_s_pct: 1.6032308212743373e-07
        delta_pct: 0.0025580228674812137
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 1.6542238768124661e-07
        delta_pct: 0.0027383453976199236
        finite: true
      sine:
        M_e_n: 122.63976937447615
        mu_n: -1.273641215051594
        sigma_n: 73.10249643840376
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 105.28885140067757
        mu_n: -1.3740648602414345
        sigma_n: 60.72514263147011
        finite: true
    after:
      square:
        t_s_s: 0.11
        e_s_pct: 5.935589797445573e-13
        delta_pct: -3.410605131648481e-13
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 5.709352990379557e-13
        delta_pct: -2.0463630789890886e-13
        finite: true
      sine:
        M_e_n: 23.96070269493879
        mu_n: 0.12433459680629383
        sigma_n: 14.864990963134005
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 15.685843631951897
        mu_n: 0.11235777558736701
        sigma_n: 8.954992417934472
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.5
        e_s_pct: 8.564098370413832e-05
        delta_pct: 0.001204842464437661
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 8.90904094474081e-05
        delta_pct: 0.0012908177731333127
        finite: true
      sine:
        M_e_n: 151.11315396090788
        mu_n: -0.7357519030286829
        sigma_n: 95.10027751193762
        finite: true
        healthy: false
        health_reasons: error RMS 125.1 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 96.12616828688977
        mu_n: -1.1187952739065055
        sigma_n: 55.64175331729818
        finite: true
    after:
      square:
        t_s_s: 0.2
        e_s_pct: 1.6484591469634324e-12
        delta_pct: -1.6484591469634324e-12
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.13
        e_s_pct: 7.275957614183426e-13
        delta_pct: -7.048583938740194e-13
        finite: true
      sine:
        M_e_n: 60.09013559093961
        mu_n: 0.2657634970747373
        sigma_n: 41.42713295600795
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 13.300424468991253
        mu_n: 0.1281905000409604
        sigma_n: 8.141224542711024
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
        worst_value: 1.2257425473021726
        worst_margin: 1.7742574526978274
        median_value: 0.8948585278050813
        worst_rig:
          depth_m: 6370.52650120247
          temperature_c: 19.650579757092444
          beta_scale: 1.2293769694138974
          stiffness_scale: 1.4209823778723822
          kq_scale: 1.0100741805160836
          p_supply_pa: 15347576.504428988
          line_length_m: 3.747
          coulomb_n: 52.66059093680895
          damping_scale: 1.2218652068212277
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
        worst_value: 0.23
        worst_margin: 0.06999999999999998
        median_value: 0.11
        worst_rig:
          depth_m: 10626.479577585633
          temperature_c: 2.0309824830908774
          beta_scale: 0.8155479989447082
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
        pass_rate: 0.625
        worst_value: 87.30371330165724
        worst_margin: -27.30371330165724
        median_value: 56.11615932091979
        worst_rig:
          depth_m: 10626.479577585633
          temperature_c: 2.0309824830908774
          beta_scale: 0.8155479989447082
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
    pass_all: 0.625
    diverged: 0
    never_settled: 0
