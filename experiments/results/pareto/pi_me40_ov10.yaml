# Robust-tuned pi gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: pi_me40_ov10.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 324.7501769314611
  kp_ma_per_n: 0.0004319712736393535
  ki_ma_per_n_s: 0.0031114265126887487
frontend:
  dc_anchor_rad_per_s: 83.56061432861503
  prefilter_tau_x_p_s: 0.007381077216653031
  prefilter_tau_p_s: 0.0009430666363967911
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-17T19:46:08Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 10.169055392348785
  iterations: 40
  best_iteration: 30
  seed: 0
  optax_version: 0.2.9
  config:
    controller: pi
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
    freeze: []
    stages: [{horizon_s: 2.0, iterations: 25}, {horizon_s: 4.0, iterations: 15}]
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
        overshoot_pct: 10.0
        settling_time_s: 0.3
        sine_max_error_n: 40.0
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
  wall_s: 820.7363616500006
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 1.1073097994085402e-13
        delta_pct: 6.0139171861215575
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.17
        e_s_pct: 1.0231815394945442e-14
        delta_pct: 9.675460037705761
        finite: true
      sine:
        M_e_n: 20.71942631615277
        mu_n: -0.10853955354900649
        sigma_n: 5.95195127839068
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 18.873671377478775
        mu_n: -0.1292436922654237
        sigma_n: 1.346947434842633
        finite: true
    after:
      square:
        t_s_s: 0.24
        e_s_pct: 8.844835974741727e-14
        delta_pct: 9.416013609678272
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.23
        e_s_pct: 6.821210263296962e-14
        delta_pct: 10.391845881790482
        finite: true
      sine:
        M_e_n: 29.368101054138563
        mu_n: -0.1961683885329664
        sigma_n: 6.352569173199661
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 23.296429898064233
        mu_n: -0.20755373543279462
        sigma_n: 2.030434166539863
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.06
        e_s_pct: 2.4407351588706663e-08
        delta_pct: 3.916899952327731
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 9.60167199082207e-11
        delta_pct: 7.52272549359718
        finite: true
      sine:
        M_e_n: 26.278420612908775
        mu_n: -0.0786461980670067
        sigma_n: 12.463991523905985
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.635074696298744
        mu_n: -0.12440280663553804
        sigma_n: 1.2577762231727674
        finite: true
    after:
      square:
        t_s_s: 0.25
        e_s_pct: 4.051331984555872e-09
        delta_pct: 7.531595772520859
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.24
        e_s_pct: 3.7035192690382244e-11
        delta_pct: 8.376079303585628
        finite: true
      sine:
        M_e_n: 35.60974671425038
        mu_n: -0.1728944492567775
        sigma_n: 12.7755787149986
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 20.491396551339427
        mu_n: -0.1997792509149034
        sigma_n: 1.9086913076447114
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.16
        e_s_pct: 1.6792991553870706e-05
        delta_pct: 1.1541738082289044
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.03
        e_s_pct: 5.267901428851474e-09
        delta_pct: 11.088051708006878
        finite: true
      sine:
        M_e_n: 59.40697424520593
        mu_n: 0.10320038885145755
        sigma_n: 39.8720775705236
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 12.566349943718958
        mu_n: -0.11974835060210356
        sigma_n: 1.1045746034263553
        finite: true
    after:
      square:
        t_s_s: 0.14
        e_s_pct: 4.723502989349982e-06
        delta_pct: 3.7022130938950792
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.24
        e_s_pct: 3.281826479906158e-09
        delta_pct: 29.449351019805864
        finite: true
      sine:
        M_e_n: 67.09546439491018
        mu_n: -0.027999464678204165
        sigma_n: 40.16901071666142
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 17.713888816986625
        mu_n: -0.19230552251773408
        sigma_n: 1.7190074452811401
        finite: true
  robust_validation:
    rigs: 32
    seed: 7001
    horizon_s: 20.0
    specs:
      overshoot_pct:
        limit: 10.0
        unit: '%'
        run: square
        pass_rate: 0.875
        worst_value: 11.335068810490203
        worst_margin: -1.3350688104902027
        median_value: 6.905518183504364
        worst_rig:
          depth_m: 108.77504502940873
          temperature_c: 4.078532185642554
          beta_scale: 0.87577300871756
          stiffness_scale: 0.7475580149207491
          kq_scale: 0.9648005270165224
          p_supply_pa: 15264429.371288657
          line_length_m: 3.747
          coulomb_n: 53.98180055109194
          damping_scale: 1.974754634793202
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
        pass_rate: 0.71875
        worst_value: 0.35000000000000003
        worst_margin: -0.050000000000000044
        median_value: 0.215
        worst_rig:
          depth_m: 5758.79167357623
          temperature_c: 12.325639441129015
          beta_scale: 0.8110924998708066
          stiffness_scale: 0.5969578411654269
          kq_scale: 1.0098930739599332
          p_supply_pa: 14663062.431123734
          line_length_m: 3.474
          coulomb_n: 235.57172428772364
          damping_scale: 1.7511546905845528
          noise_x_p_m: 5.0e-07
          noise_p_pa: 10000.0
          quant_x_p_m: 1.0e-06
          quant_p_pa: 0.0
          filter_tau_x_p_s: 0.0
          filter_tau_p_s: 0.0
      sine_max_error_n:
        limit: 40.0
        unit: N
        run: sine
        pass_rate: 0.0
        worst_value: 82.13292452447092
        worst_margin: -42.13292452447092
        median_value: 63.975641972615755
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
    pass_all: 0.0
    diverged: 0
