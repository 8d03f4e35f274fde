# Robust-tuned efabc gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: tuned_efabc.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: efabc
partial: false
options:
  inflow_model: velocity_compression
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 1557.9288794673826
  k1_per_s: 61.57267633317274
  k2_per_s: 616.426473465506
  lambda1: 0.00036824147515969853
  lambda2: 0.19656147801613993
  tau_s: 0.0008085377035927685
  kappa: 0.010091092468764771
  gamma: 1.4295271066267122e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 1.2357840339689151e-06
  scale_de3_s_per_pa: 5.308976954451883e-07
  centres_e3: [-5.358466338133538, -2.486751958329791, 0.707694348793813, 3.887964619371341, 6.813681502114026,
    9.360922927277201, 11.884936510283767]
  widths_e3: [0.7859910324715469, 0.3108599819964759, 4.072701848175273, 0.7279275051278347, 0.3246920078783361,
    0.4410690976994974, 0.4741514885820093]
  centres_de3: [-5.153679540751439, -2.4241884506907234, 0.22978904895177443, 2.8122314925240848, 4.744439777801537,
    5.863526015661515, 7.137332129628842]
  widths_de3: [3.306817934756653, 2.683268741449568, 1.623451484491479, 0.37072842212451074, 0.4078363874680055,
    1.7709132045647937, 1.493788133602531]
  centres_u1: [-3.0, -1.5123797946366926, 0.030768040520493756, 1.4987473138678729, 2.343353613166772,
    2.8263542540243503, 3.0]
  centres_u2: [-1.0, -0.8274540339811473, -0.6823016089324128, 0.579696364673342, 0.8655717552741942,
    0.9333286313716955, 1.0]
  delta_k1_per_s: 6.5612589744469965
  delta_k2_per_s: 1000.7892882283757
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 244.44917315351236
  prefilter_tau_x_p_s: 0.0010857373216368873
  prefilter_tau_p_s: 0.013242125624704459
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-17T18:52:44Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 1.4454203314769583
  iterations: 160
  best_iteration: 120
  seed: 0
  optax_version: 0.2.9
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
  wall_s: 946.4710027959991
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 7.637368071300443e-12
        delta_pct: 0.004698062017394022
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 7.641460797458422e-12
        delta_pct: 0.005029790845560455
        finite: true
      sine:
        M_e_n: 122.79537762838197
        mu_n: -1.2661557059222366
        sigma_n: 72.32923350656921
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 114.97040627348338
        mu_n: -1.3147733043441658
        sigma_n: 66.7458175478665
        finite: true
    after:
      square:
        t_s_s: 0.06
        e_s_pct: 3.6834535421803595e-14
        delta_pct: 0.2743379997453417
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.06
        e_s_pct: 4.024514055345208e-14
        delta_pct: 0.47279506083864364
        finite: true
      sine:
        M_e_n: 18.698488782915476
        mu_n: 0.17017322678290503
        sigma_n: 1.0387264280403667
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 22.11419729278363
        mu_n: 0.17146124824233244
        sigma_n: 2.9695953869848366
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.4
        e_s_pct: 3.4874624407166267e-07
        delta_pct: 0.006441300723736276
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.38
        e_s_pct: 3.5993789890653715e-07
        delta_pct: 0.006896065167086363
        finite: true
      sine:
        M_e_n: 123.34379549883818
        mu_n: -1.2698932129004572
        sigma_n: 73.49907409247837
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 106.35824940299665
        mu_n: -1.3708328541992139
        sigma_n: 61.37688005983994
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 1.348325895378366e-13
        delta_pct: 0.3040682501132437
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 5.900346877751872e-14
        delta_pct: 0.4173834041084433
        finite: true
      sine:
        M_e_n: 20.545609196530872
        mu_n: 0.1585321497239597
        sigma_n: 7.101467366014185
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 17.762772702529702
        mu_n: 0.15041803179001267
        sigma_n: 2.6973608819296535
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.5
        e_s_pct: 0.00011170617491336543
        delta_pct: 0.0015938279472834437
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 0.00011620960023083172
        delta_pct: 0.0017075563217190393
        finite: true
      sine:
        M_e_n: 151.71593705524492
        mu_n: -0.736219555824784
        sigma_n: 95.48315244599841
        finite: true
        healthy: false
        health_reasons: error RMS 125.7 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 96.90612786076622
        mu_n: -1.1213407177202661
        sigma_n: 56.14572364050465
        finite: true
    after:
      square:
        t_s_s: 0.19
        e_s_pct: 5.798028723802417e-13
        delta_pct: 0.002916559732989299
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.14
        e_s_pct: 1.2505552149377762e-13
        delta_pct: 5.689181195793912
        finite: true
      sine:
        M_e_n: 48.98803475687805
        mu_n: 0.2586252230602768
        sigma_n: 34.38000108176477
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 10.936533100640647
        mu_n: 0.13956206753192285
        sigma_n: 2.42071136644071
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
        worst_value: 1.6700034046436485
        worst_margin: 1.3299965953563515
        median_value: 1.13909693041104
        worst_rig:
          depth_m: 3047.0367937555293
          temperature_c: 3.876824238118588
          beta_scale: 1.124415438365969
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
        worst_value: 0.19
        worst_margin: 0.10999999999999999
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
        pass_rate: 0.53125
        worst_value: 76.44971608700871
        worst_margin: -16.44971608700871
        median_value: 59.64841649427878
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
    pass_all: 0.53125
    diverged: 0
