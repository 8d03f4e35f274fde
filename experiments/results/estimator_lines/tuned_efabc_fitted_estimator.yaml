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
  w0_rad_per_s: 2143.970119419004
  k1_per_s: 85.76341859397633
  k2_per_s: 547.2789317918334
  lambda1: 0.0004069079833015266
  lambda2: 0.22809791988270095
  tau_s: 0.0007700064363534128
  kappa: 0.00962230985274801
  gamma: 9.329646803731446e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 9.382660722316623e-07
  scale_de3_s_per_pa: 3.5886555739319017e-07
  centres_e3: [-5.422034727486463, -2.7732888593581726, 0.41928520832407123, 3.606090610857805, 6.538189511825047,
    9.090597689942411, 11.619081617061799]
  widths_e3: [0.7513419184481396, 0.23197527786318944, 5.959079244532781, 0.7103359357207, 0.321119464026564,
    0.43814576419592266, 0.4704424888143292]
  centres_de3: [-5.075941861757296, -2.2610482025991896, 0.43156999725246026, 3.0516440341984223, 4.854329185552845,
    5.967415310595399, 7.160728157781255]
  widths_de3: [3.4526366256270298, 2.8681141373680967, 1.7727694505098983, 0.23131914515181534, 0.3909903153269858,
    1.2551427173345213, 1.509595493632583]
  centres_u1: [-3.0, -1.4605685536019792, 0.15697707591635712, 1.7409777401737179, 2.4706847706494415,
    2.856004187361954, 3.0]
  centres_u2: [-1.0, -0.8782913335596007, -0.7876366539469832, 0.6155813615970678, 0.8843855555378655,
    0.9425804485339937, 1.0]
  delta_k1_per_s: 8.363382858751057
  delta_k2_per_s: 811.2051645540237
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 183.43458101864223
  prefilter_tau_x_p_s: 0.0019317955478466771
  prefilter_tau_p_s: 0.014770932118875799
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T10:55:38Z'
  source: hydrajax tune
  start: experiments/results/estimator_lines/robust_start_efabc_fitted_estimator.yaml
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.9454640843467605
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
  wall_s: 171.88643710900033
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 9.258315003535244e-12
        delta_pct: -6.207301339600235e-12
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 9.303562364948449e-12
        delta_pct: -6.2527760746888824e-12
        finite: true
      sine:
        M_e_n: 121.17468716087467
        mu_n: -1.2688703654918858
        sigma_n: 71.63254930055594
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 112.85007025990456
        mu_n: -1.3161438012552409
        sigma_n: 65.71272394445691
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 8.799361239653081e-14
        delta_pct: 0.7522846293600196
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 8.560618880437687e-14
        delta_pct: 0.38510831147076485
        finite: true
      sine:
        M_e_n: 20.89144729773428
        mu_n: 0.19244060458018164
        sigma_n: 1.1462287098930661
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 23.797956626301165
        mu_n: 0.19663533350315932
        sigma_n: 3.922453334661546
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.39
        e_s_pct: 2.3718881129752845e-07
        delta_pct: -1.1862894098157994e-07
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 2.447285751259187e-07
        delta_pct: -1.2240005844432745e-07
        finite: true
      sine:
        M_e_n: 122.42291162948254
        mu_n: -1.2602137127298605
        sigma_n: 73.06864162502502
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 105.05924532400013
        mu_n: -1.3596786665129699
        sigma_n: 60.68905658476398
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 1.3642420526593923e-13
        delta_pct: 0.31743320322420915
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 6.821210263296962e-14
        delta_pct: 0.35991775928251857
        finite: true
      sine:
        M_e_n: 22.188344833644077
        mu_n: 0.1792342696281616
        sigma_n: 6.96515498316338
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 19.068843135847935
        mu_n: 0.1736928442950777
        sigma_n: 3.5926217879080524
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.5
        e_s_pct: 1.8377712250867264e-05
        delta_pct: -1.5096721188001537e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 1.9117130835411444e-05
        delta_pct: -1.5704130476024147e-05
        finite: true
      sine:
        M_e_n: 151.0322029426644
        mu_n: -0.7274934710983473
        sigma_n: 95.0642775382584
        finite: true
        healthy: false
        health_reasons: error RMS 125.1 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 96.03982746207157
        mu_n: -1.109879689239179
        sigma_n: 55.60396147908542
        finite: true
    after:
      square:
        t_s_s: 0.17
        e_s_pct: 7.730704965069891e-13
        delta_pct: 0.05705112767988112
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 2.5011104298755524e-13
        delta_pct: 0.44144420367016435
        finite: true
      sine:
        M_e_n: 48.50912229595474
        mu_n: 0.27563047336004365
        sigma_n: 34.018070464099246
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 11.159079223552347
        mu_n: 0.15833150735171972
        sigma_n: 3.2418443083823774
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
        worst_value: 3.023051825295238
        worst_margin: -0.023051825295238082
        median_value: 1.105879343027067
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
        worst_value: 75.27544495049733
        worst_margin: -15.27544495049733
        median_value: 56.59145991749892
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
