# Robust-tuned pi gains (hydrajax tune): start robust_start, specs overshoot_pct, settling_time_s, sine_max_error_n over the uncertain rig.
# Report: pi_me90_ov2.md.  metrics: ideal-rig Table 3/4 indices per depth before/after, and robust_validation (each spec on the validation rigs).
schema: hydrajax.gains/v1
controller: pi
partial: false
options:
  inflow_model: velocity_compression
  include_line_volume: true
  adapt: true
gains:
  w0_rad_per_s: 137.42157819606388
  kp_ma_per_n: 0.0005333799017034322
  ki_ma_per_n_s: 0.0013691017609959494
frontend:
  dc_anchor_rad_per_s: 73.58520981704388
  prefilter_tau_x_p_s: 0.0009471984606596656
  prefilter_tau_p_s: 0.0008641667522478427
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-17T20:07:54Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 14.120800083601686
  iterations: 40
  best_iteration: 25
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
        overshoot_pct: 2.0
        settling_time_s: 0.3
        sine_max_error_n: 90.0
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
  wall_s: 551.7773555989988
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
        t_s_s: 0.06
        e_s_pct: 1.4006777367967517e-06
        delta_pct: 3.772624241685776
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.1
        e_s_pct: 4.832682520827802e-09
        delta_pct: 8.457181752274915
        finite: true
      sine:
        M_e_n: 28.54544838612611
        mu_n: -0.45182549718414566
        sigma_n: 7.326399327758482
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.76690382324204
        mu_n: -0.4639300917114105
        sigma_n: 3.2352897852327747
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
        t_s_s: 0.08
        e_s_pct: 4.500375730799533e-06
        delta_pct: 3.293311545775441
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.05
        e_s_pct: 2.7886959514944466e-09
        delta_pct: 3.471980274190969
        finite: true
      sine:
        M_e_n: 35.919548077384434
        mu_n: -0.4181843063313477
        sigma_n: 13.551204500958887
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 19.55373329038322
        mu_n: -0.4464705688491809
        sigma_n: 3.093901212821306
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
        t_s_s: 0.16
        e_s_pct: 0.010375188536145628
        delta_pct: 2.4133498909235187
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 1.9000000000000001
        e_s_pct: 3.019331326186148e-07
        delta_pct: 47.66384516794428
        finite: true
      sine:
        M_e_n: 70.65481306376063
        mu_n: -1.4791170704521717
        sigma_n: 41.89521921635811
        finite: true
        healthy: false
        health_reasons: 'estimated force departs from the true one: RMS 211.2 N over [19.00, 20.00) s
          > 100 N (2.5 % of A)'
      sine_estimated:
        M_e_n: 214.92972947758346
        mu_n: -0.28958206700938083
        sigma_n: 135.98261310126344
        finite: true
  robust_validation:
    rigs: 32
    seed: 7001
    horizon_s: 20.0
    specs:
      overshoot_pct:
        limit: 2.0
        unit: '%'
        run: square
        pass_rate: 0.0
        worst_value: 4.962422317641972
        worst_margin: -2.9624223176419724
        median_value: 3.5107273003446835
        worst_rig:
          depth_m: 1310.148293151136
          temperature_c: 18.911094869001364
          beta_scale: 1.163451534622923
          stiffness_scale: 1.0666543924009115
          kq_scale: 0.9156339242095483
          p_supply_pa: 15243914.265373087
          line_length_m: 3.474
          coulomb_n: 241.37862796335776
          damping_scale: 0.5002212761541801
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
        limit: 90.0
        unit: N
        run: sine
        pass_rate: 0.9375
        worst_value: 96.4371232767179
        worst_margin: -6.437123276717898
        median_value: 70.70255356318182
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
    pass_all: 0.0
    diverged: 0
