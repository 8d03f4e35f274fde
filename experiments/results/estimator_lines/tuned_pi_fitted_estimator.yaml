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
  w0_rad_per_s: 49.731437276114605
  kp_ma_per_n: 0.0005010056099085043
  ki_ma_per_n_s: 0.0006825609854139207
frontend:
  dc_anchor_rad_per_s: 70.2884616163223
  prefilter_tau_x_p_s: 0.0007376374888463954
  prefilter_tau_p_s: 0.0006203495210535391
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T11:01:58Z'
  source: hydrajax tune
  start: experiments/results/estimator_lines/robust_start_pi_fitted_estimator.yaml
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 5.946601111002084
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
  wall_s: 127.7100409679997
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 6.502887117676436e-14
        delta_pct: 6.075807228853182
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 2.2851054382044817e-14
        delta_pct: 9.581509057185963
        finite: true
      sine:
        M_e_n: 21.346871551734957
        mu_n: -0.1101737640217601
        sigma_n: 6.287400599624176
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.81031585524942
        mu_n: -0.1283632127632752
        sigma_n: 1.3388396174976906
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 5.496132503594708e-06
        delta_pct: 2.4084720186991264
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.05
        e_s_pct: 5.134903254202072e-06
        delta_pct: 2.7125266029521526
        finite: true
      sine:
        M_e_n: 31.605697158559266
        mu_n: -0.875673788920257
        sigma_n: 9.648984317708056
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 23.615941559377262
        mu_n: -0.8872232088514488
        sigma_n: 5.430699213163921
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.06
        e_s_pct: 2.4319108433701333e-09
        delta_pct: 3.9475325873446994
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 9.494783625996205e-12
        delta_pct: 7.7994334613233605
        finite: true
      sine:
        M_e_n: 26.719557391254313
        mu_n: -0.07999596740116136
        sigma_n: 12.723549121583979
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.699331253707975
        mu_n: -0.12381910290159036
        sigma_n: 1.2536058761820335
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 5.126804371684556e-06
        delta_pct: 2.160914645888386
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 5.100905520407651e-06
        delta_pct: 2.2951205256111393
        finite: true
      sine:
        M_e_n: 39.1782647017059
        mu_n: -0.8268958661003405
        sigma_n: 15.492249989303833
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.912608205851427
        mu_n: -0.855448957271519
        sigma_n: 5.225642930455261
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 9.849396866911774e-06
        delta_pct: 1.154234480072546
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.03
        e_s_pct: 3.0765692144996134e-09
        delta_pct: 13.238661482611496
        finite: true
      sine:
        M_e_n: 59.586291925607014
        mu_n: 0.10226923402581042
        sigma_n: 39.9956689523684
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349954866423
        mu_n: -0.11928543416057806
        sigma_n: 1.1015194612445183
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 5.558334716965874e-06
        delta_pct: 1.7012094933348862
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.13
        e_s_pct: 5.286119854076787e-06
        delta_pct: 36.44776752237008
        finite: true
      sine:
        M_e_n: 74.47586142507501
        mu_n: -0.6506834180871713
        sigma_n: 42.296902507119135
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.747098161472962
        mu_n: -0.8227260318978625
        sigma_n: 5.0001668217459745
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
        worst_value: 3.3991199374486767
        worst_margin: -0.3991199374486767
        median_value: 2.5484743424367027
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
        worst_value: 99.01930187784043
        worst_margin: -39.019301877840434
        median_value: 68.25027383902162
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
