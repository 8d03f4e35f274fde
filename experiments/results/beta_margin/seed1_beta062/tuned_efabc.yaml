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
  w0_rad_per_s: 1733.7458976501216
  k1_per_s: 92.59964418002954
  k2_per_s: 343.79513887219446
  lambda1: 0.0014029932115836217
  lambda2: 0.15925119155881387
  tau_s: 0.0007617282893081269
  kappa: 0.010466897134985073
  gamma: 3.2064486219693757e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 3.221332061563259e-06
  scale_de3_s_per_pa: 9.508340487039944e-07
  centres_e3: [-4.3851542288734455, -1.1866513383668922, 2.3033550595767522, 5.497776842515338, 8.398117170011421,
    11.207419384164606, 13.753287693375393]
  widths_e3: [1.8959432372360125, 0.16096718182413883, 1.9363735697743165, 0.7080661586077357, 0.4459954769389617,
    0.34312522746345464, 0.45648534214602215]
  centres_de3: [-4.122440439269048, -0.3835029290780976, 3.274471484823085, 6.762996894207946, 8.960098312801575,
    10.203597395633912, 11.409967671675965]
  widths_de3: [5.844147528127259, 5.425685039517104, 4.0031928067319535, 0.2070501423597131, 0.26976523358967364,
    1.4685676490653083, 2.37377704128631]
  centres_u1: [-3.0, -1.3613964436771695, 0.40526276269552497, 1.8351045827408168, 2.525813466623779,
    2.861619796803783, 3.0]
  centres_u2: [-1.0, -0.8109450030068731, -0.5853246381203565, 0.21963115009236422, 0.6622711154789971,
    0.832888768288252, 1.0]
  delta_k1_per_s: 6.6771646692602715
  delta_k2_per_s: 390.6420518651684
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 176.38513618262556
  prefilter_tau_x_p_s: 0.008147625514476472
  prefilter_tau_p_s: 0.02912278177020716
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T04:14:09Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.28023760991834634
  iterations: 160
  best_iteration: 130
  seed: 1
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
    seed: 1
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
  wall_s: 184.59681567900043
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 5.412744030763861e-12
        delta_pct: 5.668203406230532e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 5.4124029702506964e-12
        delta_pct: 6.067184065159382e-05
        finite: true
      sine:
        M_e_n: 121.63022752982238
        mu_n: -1.2882246512629785
        sigma_n: 71.67416794327383
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 113.32756777975783
        mu_n: -1.3369646379475213
        sigma_n: 65.75709384760246
        finite: true
    after:
      square:
        t_s_s: 0.19
        e_s_pct: 1.2369127944111825e-13
        delta_pct: 1.0231815394945443e-13
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.21
        e_s_pct: 1.1925749276997523e-13
        delta_pct: 7.958078640513123e-14
        finite: true
      sine:
        M_e_n: 22.45415421959777
        mu_n: 0.17523296643201522
        sigma_n: 9.001980318477175
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 34.496170808027486
        mu_n: 0.20113908848349452
        sigma_n: 6.9083033984333095
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.4
        e_s_pct: 1.6032303210522514e-07
        delta_pct: 0.0025580228477792843
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 1.654223610785266e-07
        delta_pct: 0.0027383453736774758
        finite: true
      sine:
        M_e_n: 122.6397703007051
        mu_n: -1.273641084322426
        sigma_n: 73.10249719765845
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 105.28885233014103
        mu_n: -1.3740647300970055
        sigma_n: 60.725143390366725
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 1.6461854102090003e-13
        delta_pct: 3.4106051316484814e-14
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.2
        e_s_pct: 1.410853656125255e-13
        delta_pct: 5.684341886080802e-14
        finite: true
      sine:
        M_e_n: 23.10254264197279
        mu_n: 0.16019788030104598
        sigma_n: 3.167318318847194
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 28.962339213781064
        mu_n: 0.1808801894354648
        sigma_n: 6.330056250188388
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.5
        e_s_pct: 8.56409850439377e-05
        delta_pct: 0.0012048424735212394
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 8.909041076776703e-05
        delta_pct: 0.001290817781602982
        finite: true
      sine:
        M_e_n: 151.11315482794475
        mu_n: -0.7357518006256476
        sigma_n: 95.10027819499038
        finite: true
        healthy: false
        health_reasons: error RMS 125.1 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 96.12616916533955
        mu_n: -1.1187951732336154
        sigma_n: 55.64175400103411
        finite: true
    after:
      square:
        t_s_s: 0.25
        e_s_pct: 1.6029844118747862e-12
        delta_pct: -1.6029844118747862e-12
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.21
        e_s_pct: 6.707523425575346e-13
        delta_pct: -6.139089236967266e-13
        finite: true
      sine:
        M_e_n: 37.03590655535628
        mu_n: 0.2446963106029886
        sigma_n: 24.013963215384326
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 17.00124849027413
        mu_n: 0.17493696908016107
        sigma_n: 5.709410036447783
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
        worst_value: 1.4226667060966407
        worst_margin: 1.5773332939033593
        median_value: 0.9222230359851609
        worst_rig:
          depth_m: 3047.0367937555293
          temperature_c: 3.876824238118588
          beta_scale: 1.1010041634814316
          stiffness_scale: 1.0536651778043997
          kq_scale: 1.053631339209757
          p_supply_pa: 15589185.437241374
          line_length_m: 3.474
          coulomb_n: 71.872338437309
          damping_scale: 0.7954794901939529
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
        worst_value: 0.27
        worst_margin: 0.02999999999999997
        median_value: 0.19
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
        pass_rate: 0.875
        worst_value: 65.39459233637717
        worst_margin: -5.394592336377173
        median_value: 48.20033287379522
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
    pass_all: 0.875
    diverged: 0
