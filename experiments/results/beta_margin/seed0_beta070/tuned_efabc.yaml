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
  w0_rad_per_s: 1633.5797989169494
  k1_per_s: 60.06020941366898
  k2_per_s: 608.2417139462663
  lambda1: 0.0004166491961937091
  lambda2: 0.23771131633155634
  tau_s: 0.0009210426434389251
  kappa: 0.01107225991053214
  gamma: 1.450815733473998e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 2.615769494555697e-06
  scale_de3_s_per_pa: 3.224250480591953e-07
  centres_e3: [-4.852117172787937, -2.0344768650135534, 1.2678771263886786, 4.351803379481303, 7.225830187409093,
    9.745953123283375, 12.243277751244497]
  widths_e3: [1.4405815199028673, 0.13681990733770225, 2.5984641048388535, 0.7687832494348714, 0.3410646063967009,
    0.4549442845416042, 0.4868767654343537]
  centres_de3: [-5.323635746532246, -2.7738521473607975, -0.40387117514418724, 1.979342962043432, 3.7880405960074435,
    5.080179487094449, 6.477806060842161]
  widths_de3: [3.9844767939045087, 3.1166935854918654, 2.1293849009397476, 0.19254877102287593, 0.5366376131021391,
    1.1501928360137876, 1.2205158982156081]
  centres_u1: [-3.0, -1.546335999026315, -0.02148651882838104, 1.5773574662309429, 2.3739005813327134,
    2.81093325466233, 3.0]
  centres_u2: [-1.0, -0.8827560100395297, -0.8012656281058044, 0.4841706691587766, 0.9022788623239968,
    0.9513881244597899, 1.0]
  delta_k1_per_s: 6.296518542830894
  delta_k2_per_s: 1071.25387796288
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 245.28893408829504
  prefilter_tau_x_p_s: 0.0014603050890667425
  prefilter_tau_p_s: 0.011081597802006033
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-20T09:10:16Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 1.6702734104923935
  iterations: 160
  best_iteration: 120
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
  wall_s: 305.457417833
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 7.339053809118922e-12
        delta_pct: 5.668203619961787e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 7.33530214347411e-12
        delta_pct: 6.0671842561532685e-05
        finite: true
      sine:
        M_e_n: 121.63022752976678
        mu_n: -1.288224651156099
        sigma_n: 71.67416794328409
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 113.32756777969746
        mu_n: -1.336964637840503
        sigma_n: 65.75709384761329
        finite: true
    after:
      square:
        t_s_s: 0.07
        e_s_pct: 3.8539837987627837e-14
        delta_pct: 1.142761879722059
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 1.807620719773695e-14
        delta_pct: 1.5143274080081937
        finite: true
      sine:
        M_e_n: 21.04196086491212
        mu_n: 0.16088630070875384
        sigma_n: 2.883714151291916
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.00731682129654
        mu_n: 0.16085783006077925
        sigma_n: 2.8991837379349263
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.4
        e_s_pct: 1.6032486496442288e-07
        delta_pct: 0.0025580228503145007
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 1.6542417142773046e-07
        delta_pct: 0.0027383453763377475
        finite: true
      sine:
        M_e_n: 122.63977030061017
        mu_n: -1.2736410842635844
        sigma_n: 73.1024971976566
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 105.288852330047
        mu_n: -1.3740647300383113
        sigma_n: 60.72514339036435
        finite: true
    after:
      square:
        t_s_s: 0.09
        e_s_pct: 9.51558831729926e-14
        delta_pct: 0.5806309448726893
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 1.9781509763561188e-14
        delta_pct: 0.7868638736350136
        finite: true
      sine:
        M_e_n: 22.823966745474994
        mu_n: 0.15460125371515873
        sigma_n: 9.114627563975917
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 16.89547810031826
        mu_n: 0.14421996178852717
        sigma_n: 2.6456433625700986
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.5
        e_s_pct: 8.56409852382285e-05
        delta_pct: 0.0012048424737713503
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 8.909041095284919e-05
        delta_pct: 0.0012908177813756084
        finite: true
      sine:
        M_e_n: 151.1131548279344
        mu_n: -0.7357518006025148
        sigma_n: 95.1002781949928
        finite: true
        healthy: false
        health_reasons: error RMS 125.1 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 96.1261691653425
        mu_n: -1.1187951732102293
        sigma_n: 55.64175400103701
        finite: true
    after:
      square:
        t_s_s: 0.19
        e_s_pct: 7.503331289626659e-13
        delta_pct: 0.003211401509645384
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.16
        e_s_pct: 1.4779288903810084e-13
        delta_pct: 6.060973339802535
        finite: true
      sine:
        M_e_n: 51.64657059714011
        mu_n: 0.2624544779524755
        sigma_n: 36.26780337045527
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 10.731058048901852
        mu_n: 0.13715881293335652
        sigma_n: 2.378911844178267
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
        worst_value: 1.7875748312306312
        worst_margin: 1.2124251687693688
        median_value: 1.190342135425925
        worst_rig:
          depth_m: 369.8356602988813
          temperature_c: 4.181275904849446
          beta_scale: 0.7354214621573683
          stiffness_scale: 1.726190773562545
          kq_scale: 0.9878833293382389
          p_supply_pa: 15137153.517107585
          line_length_m: 3.474
          coulomb_n: 231.77719813554447
          damping_scale: 1.1548365974879915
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
        pass_rate: 0.4375
        worst_value: 79.40740723450745
        worst_margin: -19.407407234507446
        median_value: 61.28436496494712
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
    pass_all: 0.4375
    diverged: 0
