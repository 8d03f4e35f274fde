# Robust-tuned efabc gains (hydrajax tune): start experiments/results/estimator_lines/robust_start_efabc_fitted_estimator.yaml, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: tuned_efabc_fitted_estimator.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: efabc
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: fitted
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 2143.861629404105
  k1_per_s: 85.7634228222994
  k2_per_s: 547.201160707025
  lambda1: 0.0004069084597287001
  lambda2: 0.22810408742190952
  tau_s: 0.0007699737734392769
  kappa: 0.009622327817509968
  gamma: 9.327207066545467e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 9.382638295382902e-07
  scale_de3_s_per_pa: 3.5874014001903905e-07
  centres_e3: [-5.422035225586866, -2.7732880019482558, 0.4192868481509997, 3.6060922530515693, 6.538191154269269,
    9.090599327995164, 11.619083256445341]
  widths_e3: [0.7513325300913858, 0.23197853113944583, 5.959071923269972, 0.7103359571176675, 0.3211194545413412,
    0.4381457530230287, 0.4704424795526748]
  centres_de3: [-5.075702933726717, -2.260591532048136, 0.4322459452399081, 3.052534062001189, 4.855350883695188,
    5.968595964332096, 7.162041629108208]
  widths_de3: [3.454129943319447, 2.8685510506494003, 1.7730821990120997, 0.23136474182375388, 0.3909785172171034,
    1.254757847492148, 1.509300639176056]
  centres_u1: [-3.0, -1.4605685391540124, 0.15697711018762517, 1.7409777485148403, 2.4706847716399603,
    2.856004188541542, 3.0]
  centres_u2: [-1.0, -0.8783105128884865, -0.7876667772656218, 0.6155449793226371, 0.8843739832668565,
    0.9425747217949989, 1.0]
  delta_k1_per_s: 8.363382986280879
  delta_k2_per_s: 811.286702527386
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 183.43001600471308
  prefilter_tau_x_p_s: 0.0019318243074280294
  prefilter_tau_p_s: 0.01477155740720901
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:09:20Z'
  source: hydrajax tune
  start: experiments/results/estimator_lines/robust_start_efabc_fitted_estimator.yaml
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.945420047037707
  iterations: 160
  best_iteration: 100
  seed: 0
  optax_version: 0.2.9
  rig:
    name: paper rig (Table 2)
    hash: sha256:325bd4e98baef030319be5865d3b6edf002004c407634badd72c2adb1a6d53a1
    truth_lines: fitted, n = 6
    estimator_lines: fitted, n = 4
  config:
    controller: efabc
    start: experiments/results/estimator_lines/robust_start_efabc_fitted_estimator.yaml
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
        beta_scale: [0.7, 1.3]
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
  wall_s: 168.32663486
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 9.267637324228418e-12
        delta_pct: -6.161826604511589e-12
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 9.324367056251502e-12
        delta_pct: -6.048139766789973e-12
        finite: true
      sine:
        M_e_n: 121.17468697792049
        mu_n: -1.2688703721736396
        sigma_n: 71.63254918748059
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 112.85007009677861
        mu_n: -1.3161438078064194
        sigma_n: 65.71272384567544
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 2.1600499167107046e-14
        delta_pct: 0.7518477996776142
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 3.0809133022557946e-14
        delta_pct: 0.38453365014220253
        finite: true
      sine:
        M_e_n: 20.891855492630217
        mu_n: 0.19245578503520705
        sigma_n: 1.1463457568423756
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 23.7985891765963
        mu_n: 0.19665141080473136
        sigma_n: 3.923108873109731
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.39
        e_s_pct: 2.371887403569417e-07
        delta_pct: -1.1862888413816109e-07
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 2.4472853181123354e-07
        delta_pct: -1.2239992202012219e-07
        finite: true
      sine:
        M_e_n: 122.42291145679235
        mu_n: -1.260213717582875
        sigma_n: 73.06864151581748
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 105.05924517126584
        mu_n: -1.3596786711878737
        sigma_n: 60.68905648990382
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 1.7053025658242404e-13
        delta_pct: 0.31728750199986283
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 1.2096279533579946e-13
        delta_pct: 0.3597404251477997
        finite: true
      sine:
        M_e_n: 22.188649647665237
        mu_n: 0.17924858807472768
        sigma_n: 6.965235601080658
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 19.06967340628871
        mu_n: 0.1737079646317332
        sigma_n: 3.593228331152981
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.5
        e_s_pct: 1.837771247312503e-05
        delta_pct: -1.5096721517693369e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 1.9117131039365634e-05
        delta_pct: -1.57041309989836e-05
        finite: true
      sine:
        M_e_n: 151.0322027811851
        mu_n: -0.7274934742910307
        sigma_n: 95.06427743337822
        finite: true
        healthy: false
        health_reasons: error RMS 125.1 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 96.03982732051179
        mu_n: -1.1098796920373861
        sigma_n: 55.60396138867011
        finite: true
    after:
      square:
        t_s_s: 0.17
        e_s_pct: 7.617018127348274e-13
        delta_pct: 0.057057121638968054
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 2.2737367544323206e-13
        delta_pct: 0.44121459985817635
        finite: true
      sine:
        M_e_n: 48.509570342770246
        mu_n: 0.2756462688435025
        sigma_n: 34.01809036240031
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 11.159129717385408
        mu_n: 0.15834793133068825
        sigma_n: 3.24239924662136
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
        pass_rate: 0.96875
        worst_value: 3.0214936834587207
        worst_margin: -0.021493683458720714
        median_value: 1.1058533178565653
        worst_rig:
          depth_m: 2005.3591287900385
          temperature_c: 4.2894788228411995
          beta_scale: 1.193061553504088
          stiffness_scale: 1.5228533671874462
          kq_scale: 0.9761763242569333
          p_supply_pa: 15892137.699798351
          line_length_m: 3.747
          coulomb_n: 34.85762255258435
          damping_scale: 1.3443836765969914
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
        worst_value: 0.18
        worst_margin: 0.12
        median_value: 0.09
        worst_rig:
          depth_m: 10626.479577585633
          temperature_c: 2.0309824830908774
          beta_scale: 0.8725423520100366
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
        pass_rate: 0.75
        worst_value: 75.27533087283928
        worst_margin: -15.275330872839277
        median_value: 56.58951886114119
        worst_rig:
          depth_m: 10626.479577585633
          temperature_c: 2.0309824830908774
          beta_scale: 0.8725423520100366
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
    pass_all: 0.71875
    diverged: 0
