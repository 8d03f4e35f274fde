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
  w0_rad_per_s: 2116.803237164629
  k1_per_s: 84.22645358768912
  k2_per_s: 426.4179773720907
  lambda1: 0.0003065689523824528
  lambda2: 0.19166831494177236
  tau_s: 0.0006781759910330147
  kappa: 0.008851870825820214
  gamma: 8.338289906845318e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 8.305500234328396e-07
  scale_de3_s_per_pa: 3.9203439078523865e-07
  centres_e3: [-5.648849616239526, -3.2899622953032437, -0.12733445184866943, 2.9745507284778068, 5.878554123249774,
    8.432260119603898, 10.96011507525174]
  widths_e3: [0.9162541412251363, 0.39008108936808056, 4.028383854621077, 0.7034158332481051, 0.3035691574550603,
    0.4328138965566289, 0.4703208529638325]
  centres_de3: [-5.134455755857656, -2.3647013762419395, 0.3091910593209164, 2.7884464637412787, 4.541193389078943,
    5.8967569992576365, 7.184627533906817]
  widths_de3: [1.3943500422956545, 2.9646316845892535, 2.019257379537006, 0.274876874979824, 0.19187771907840995,
    0.878390782414403, 1.294857869495656]
  centres_u1: [-3.0, -1.7034444637090815, -0.38164752529525536, 1.5800913838174608, 2.4803045687610643,
    2.868631703034475, 3.0]
  centres_u2: [-1.0, -0.8945976436621718, -0.806286333219468, -0.05007049438158617, 0.8333343265636022,
    0.9186307467562009, 1.0]
  delta_k1_per_s: 12.86002911880582
  delta_k2_per_s: 776.3332815749412
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 223.05236776485617
  prefilter_tau_x_p_s: 0.0008800827707584682
  prefilter_tau_p_s: 0.01796956187326568
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-17T15:59:46Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.6675279764361101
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
        overshoot_pct: 5.0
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
  wall_s: 883.6710614739986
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
        e_s_pct: 1.2323653209023178e-13
        delta_pct: 0.5359512985593937
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.07
        e_s_pct: 1.1982592695858328e-13
        delta_pct: 5.684341886080802e-14
        finite: true
      sine:
        M_e_n: 18.694465444315327
        mu_n: 0.20757801711825494
        sigma_n: 2.257919668074213
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 24.953472374666802
        mu_n: 0.2148929375778923
        sigma_n: 4.267689973825937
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
        t_s_s: 0.08
        e_s_pct: 3.2332536648027597e-13
        delta_pct: -2.2737367544323207e-14
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 1.5688783605583013e-13
        delta_pct: -5.684341886080802e-14
        finite: true
      sine:
        M_e_n: 20.19117588066407
        mu_n: 0.19196514462937025
        sigma_n: 4.289971219318705
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 19.85883798678741
        mu_n: 0.1911860906450346
        sigma_n: 3.892860546661994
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
        t_s_s: 0.17
        e_s_pct: 1.9326762412674727e-13
        delta_pct: 0.02938054630336637
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.11
        e_s_pct: 9.094947017729283e-14
        delta_pct: 0.1641735431816642
        finite: true
      sine:
        M_e_n: 45.073241140327696
        mu_n: 0.28292167255650885
        sigma_n: 31.422084547639436
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 11.283606168743296
        mu_n: 0.17731425498177805
        sigma_n: 3.509769444303697
        finite: true
  robust_validation:
    rigs: 32
    seed: 7001
    horizon_s: 20.0
    specs:
      overshoot_pct:
        limit: 5.0
        unit: '%'
        run: square
        pass_rate: 1.0
        worst_value: 4.291289265303817
        worst_margin: 0.708710734696183
        median_value: 1.076890896119545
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
        median_value: 0.08499999999999999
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
        pass_rate: 0.84375
        worst_value: 72.11633877604254
        worst_margin: -12.11633877604254
        median_value: 54.77845506923438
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
    pass_all: 0.84375
    diverged: 0
