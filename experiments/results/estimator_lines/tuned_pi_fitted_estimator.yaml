# Robust-tuned pi gains (hydrajax tune): start experiments/results/estimator_lines/robust_start_pi_fitted_estimator.yaml, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: tuned_pi_fitted_estimator.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  estimator_lines: fitted
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 49.826194782619964
  kp_ma_per_n: 0.0005009555517860652
  ki_ma_per_n_s: 0.0006829125388357036
frontend:
  dc_anchor_rad_per_s: 70.28704248420452
  prefilter_tau_x_p_s: 0.0007376353105805285
  prefilter_tau_p_s: 0.000620346928321645
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:14:07Z'
  source: hydrajax tune
  start: experiments/results/estimator_lines/robust_start_pi_fitted_estimator.yaml
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 5.946961851682773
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
    controller: pi
    start: experiments/results/estimator_lines/robust_start_pi_fitted_estimator.yaml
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
  wall_s: 142.14379604100031
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 8.981260180007666e-15
        delta_pct: 6.075806611871599
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 4.9681148084346205e-14
        delta_pct: 9.581510108862814
        finite: true
      sine:
        M_e_n: 21.34687103887923
        mu_n: -0.110173766864096
        sigma_n: 6.287400590942344
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.810315565199055
        mu_n: -0.12836321558945896
        sigma_n: 1.3388396088389902
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 5.45796229721418e-06
        delta_pct: 2.409973394478084
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.05
        e_s_pct: 5.095276842439489e-06
        delta_pct: 2.713650060444934
        finite: true
      sine:
        M_e_n: 31.606754764552562
        mu_n: -0.8752767326972032
        sigma_n: 9.646918636739915
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 23.617234801470545
        mu_n: -0.886825676545936
        sigma_n: 5.4287581856317235
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.06
        e_s_pct: 2.4319355134139186e-09
        delta_pct: 3.947532310741349
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 9.48875822359696e-12
        delta_pct: 7.799433600076963
        finite: true
      sine:
        M_e_n: 26.719557157397276
        mu_n: -0.0799959701484637
        sigma_n: 12.723549113787522
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.6993308668578
        mu_n: -0.12381910562701069
        sigma_n: 1.2536058706391697
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 5.086321444991882e-06
        delta_pct: 2.1621609347788877
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 5.061630985892407e-06
        delta_pct: 2.296487421042991
        finite: true
      sine:
        M_e_n: 39.178894858213425
        mu_n: -0.8265136159230422
        sigma_n: 15.490394944106955
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.9136439642035
        mu_n: -0.8550659311467043
        sigma_n: 5.223763152622472
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 9.849398127244056e-06
        delta_pct: 1.154234490894123
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.03
        e_s_pct: 3.0765685323785878e-09
        delta_pct: 13.238661641866113
        finite: true
      sine:
        M_e_n: 59.58629206678688
        mu_n: 0.10226923135606342
        sigma_n: 39.9956689448099
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349954866423
        mu_n: -0.11928543678339106
        sigma_n: 1.1015194634891885
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 5.514479291150564e-06
        delta_pct: 1.7020149709306338
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.13
        e_s_pct: 5.245468226462435e-06
        delta_pct: 36.434668520044674
        finite: true
      sine:
        M_e_n: 74.47516962714306
        mu_n: -0.6503185586129625
        sigma_n: 42.29530338404782
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.742789725384398
        mu_n: -0.8223587135727713
        sigma_n: 4.998313437825074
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
        pass_rate: 0.78125
        worst_value: 3.4005630701168688
        worst_margin: -0.40056307011686876
        median_value: 2.5506574500132957
        worst_rig:
          depth_m: 2389.689541036555
          temperature_c: 9.123343472322416
          beta_scale: 1.0064602649792118
          stiffness_scale: 0.7073612937056225
          kq_scale: 0.9314507735323172
          p_supply_pa: 14778287.219960125
          line_length_m: 3.474
          coulomb_n: 22.6714510694475
          damping_scale: 0.5742864652860122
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
        worst_value: 0.19
        worst_margin: 0.10999999999999999
        median_value: 0.095
        worst_rig:
          depth_m: 9841.977103168556
          temperature_c: 14.369688457382734
          beta_scale: 1.2159580231916212
          stiffness_scale: 0.5994584620455133
          kq_scale: 1.0531357461502395
          p_supply_pa: 15036516.5966977
          line_length_m: 3.474
          coulomb_n: 228.9862693221342
          damping_scale: 1.6069819947685702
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
        pass_rate: 0.15625
        worst_value: 99.01449234394742
        worst_margin: -39.014492343947424
        median_value: 68.2485383759267
        worst_rig:
          depth_m: 9841.977103168556
          temperature_c: 14.369688457382734
          beta_scale: 1.2159580231916212
          stiffness_scale: 0.5994584620455133
          kq_scale: 1.0531357461502395
          p_supply_pa: 15036516.5966977
          line_length_m: 3.474
          coulomb_n: 228.9862693221342
          damping_scale: 1.6069819947685702
          noise_x_p_m: 5.0e-07
          noise_p_pa: 10000.0
          quant_x_p_m: 1.0e-06
          quant_p_pa: 0.0
          filter_tau_x_p_s: 0.0
          filter_tau_p_s: 0.0
    pass_all: 0.125
    diverged: 0
