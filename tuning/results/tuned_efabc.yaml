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
  w0_rad_per_s: 2092.828452688294
  k1_per_s: 88.6553593974173
  k2_per_s: 522.1669801962491
  lambda1: 0.0015559670257229259
  lambda2: 0.1132055396026785
  tau_s: 0.0008214290873389896
  kappa: 0.010329018629488602
  gamma: 3.6728717881370564e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 1.9079062373206905e-06
  scale_de3_s_per_pa: 3.334238169391149e-07
  centres_e3: [-4.666988757921707, -1.5155856515785473, 1.684464423290506, 4.809538780689621, 7.719100608849726,
    10.557160885666693, 13.490609194117145]
  widths_e3: [7.2365408564999445, 0.14367970921425266, 4.482309268233324, 0.7406080324604463, 0.449431598807323,
    0.4077810287555433, 0.3080974012504445]
  centres_de3: [-4.3602659049341375, -0.8271953099345559, 2.6828872891244475, 6.060773732532594, 9.742094759498071,
    11.823404148761261, 13.828880681312304]
  widths_de3: [4.924071316454029, 2.71709387313658, 3.6496822106038307, 0.23601505611619386, 0.26673471743596366,
    0.39977588821086735, 0.6489221404966552]
  centres_u1: [-3.0, -1.1988936061898494, 0.7268523538148726, 2.078454924863106, 2.5506254748731205, 2.842405776575897,
    3.0]
  centres_u2: [-1.0, -0.5228518499880986, -0.13709675582655068, 0.45163680634824543, 0.7037497979983094,
    0.8523276232122912, 1.0]
  delta_k1_per_s: 5.5500508029775055
  delta_k2_per_s: 121.9534444219176
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 250.92063384572194
  prefilter_tau_x_p_s: 0.002379441714467348
  prefilter_tau_p_s: 0.012828947049218855
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T12:23:06Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 2.0377427753263513
  iterations: 160
  best_iteration: 120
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
      starts: 1
  wall_s: 19.331156866999663
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 5.311676432029345e-12
        delta_pct: 5.6682039041788815e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 5.290416993375402e-12
        delta_pct: 6.067184522180469e-05
        finite: true
      sine:
        M_e_n: 121.63022656447174
        mu_n: -1.2882248168987116
        sigma_n: 71.67416710763248
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 113.32756681051819
        mu_n: -1.3369648032850143
        sigma_n: 65.75709301216374
        finite: true
    after:
      square:
        t_s_s: 0.08
        e_s_pct: 2.0543211576296018e-13
        delta_pct: 1.3277013863444154e-06
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 2.366959961364046e-13
        delta_pct: 0.001546352222362657
        finite: true
      sine:
        M_e_n: 17.810926416595898
        mu_n: 0.12420779736942344
        sigma_n: 8.188723415212987
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 19.513852913640818
        mu_n: 0.127054011002425
        sigma_n: 9.66006374397643
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.4
        e_s_pct: 1.6032308212743373e-07
        delta_pct: 0.0025580228674812137
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 1.6542238768124661e-07
        delta_pct: 0.0027383453976199236
        finite: true
      sine:
        M_e_n: 122.63976937447615
        mu_n: -1.273641215051594
        sigma_n: 73.10249643840376
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 105.28885140067757
        mu_n: -1.3740648602414345
        sigma_n: 60.72514263147011
        finite: true
    after:
      square:
        t_s_s: 0.1
        e_s_pct: 3.650484359241091e-13
        delta_pct: -1.2505552149377764e-13
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.09
        e_s_pct: 3.020659278263338e-13
        delta_pct: -1.3642420526593926e-13
        finite: true
      sine:
        M_e_n: 22.606972042534835
        mu_n: 0.12863989431281797
        sigma_n: 13.922497587417556
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 15.580251130899924
        mu_n: 0.11850219189790957
        sigma_n: 8.865376639780012
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.5
        e_s_pct: 8.564098370413832e-05
        delta_pct: 0.001204842464437661
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 8.90904094474081e-05
        delta_pct: 0.0012908177731333127
        finite: true
      sine:
        M_e_n: 151.11315396090788
        mu_n: -0.7357519030286829
        sigma_n: 95.10027751193762
        finite: true
        healthy: false
        health_reasons: error RMS 125.1 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 96.12616828688977
        mu_n: -1.1187952739065055
        sigma_n: 55.64175331729818
        finite: true
    after:
      square:
        t_s_s: 0.2
        e_s_pct: 1.091393642127514e-12
        delta_pct: -9.436007530894131e-13
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.13
        e_s_pct: 5.115907697472721e-13
        delta_pct: -2.955857780762017e-13
        finite: true
      sine:
        M_e_n: 58.63919853888467
        mu_n: 0.2680636167446031
        sigma_n: 40.49230284197811
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 13.07664252165057
        mu_n: 0.133787009029407
        sigma_n: 8.057280623327095
        finite: true
  robust_validation:
    rigs: 32
    seed: 7001
    horizon_s: 20.0
    specs:
      overshoot_pct:
        limit: 3.0
        unit: '%'
        run: square+staircase
        pass_rate: 1.0
        worst_value: 2.3721684127226013
        worst_margin: 0.6278315872773987
        median_value: 1.6289993189935217
        worst_rig:
          depth_m: 369.8356602988813
          temperature_c: 4.181275904849446
          beta_scale: 0.6601443237783508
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
        run: square+staircase
        pass_rate: 1.0
        worst_value: 0.23
        worst_margin: 0.06999999999999998
        median_value: 0.11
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
        pass_rate: 0.6875
        worst_value: 85.8923400302831
        worst_margin: -25.892340030283094
        median_value: 54.692906525431994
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
    pass_all: 0.6875
    diverged: 0
    never_settled: 0
    scheduled_gains_at_limits:
      k1f_per_s:
        min: 1.0
        max: 60.0
        at_min: 0.0
        at_max: 1.0
        median: 60.0
      k2f_per_s:
        min: 100.0
        max: 1500.0
        at_min: 0.0
        at_max: 0.0
        median: 447.95255404535465
    zero_gradient:
      horizon_s: 4.0
      batches: 2
      parameters:
        k1_per_s: 0.0
        centres_u1[0]: 0.0
        centres_u1[1]: 0.0
        centres_u1[2]: 0.0
        centres_u1[3]: 0.0
        centres_u1[4]: 0.0
        centres_u1[5]: 0.0
        delta_k1_per_s: 0.0
