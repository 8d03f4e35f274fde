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
  w0_rad_per_s: 2273.304019919606
  k1_per_s: 85.35219361418822
  k2_per_s: 493.32564864411006
  lambda1: 0.00040340623455930604
  lambda2: 0.1766706907654928
  tau_s: 0.0006491013029419483
  kappa: 0.009825084821401644
  gamma: 5.331770967783892e-23
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 4.0531405515181856e-06
  scale_de3_s_per_pa: 9.206616656305799e-07
  centres_e3: [-4.180241551776586, -0.5996165030801808, 3.111796402155267, 6.30036502550256, 9.231683765210335,
    11.779856137758596, 14.307877528976896]
  widths_e3: [1.7645122293147097, 0.2355134876278331, 1.3373128505825502, 0.7101190163738207, 0.32538687986578135,
    0.4409199802474013, 0.4702686132423192]
  centres_de3: [-4.862424527288914, -1.8306538606429918, 1.0999731926733518, 3.999370868897797, 6.116083840958183,
    7.789864297544057, 9.40055926047065]
  widths_de3: [0.281695649472214, 4.2143946246338, 2.7001373650002787, 0.2179246069570125, 0.742664190512094,
    0.5771121137766844, 0.8921535724558035]
  centres_u1: [-3.0, -1.496323442823364, 0.07828715386870133, 1.7010895241330868, 2.466511996692864, 2.8566158599730045,
    3.0]
  centres_u2: [-1.0, -0.8594743991395156, -0.7620851682754822, 0.5201558539918676, 0.8251299431299528,
    0.9132388907874267, 1.0]
  delta_k1_per_s: 8.794006649161327
  delta_k2_per_s: 765.9439295409852
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 202.45174172701317
  prefilter_tau_x_p_s: 0.0018965736221972181
  prefilter_tau_p_s: 0.0261011195069432
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T04:26:16Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 0.3680402914690809
  iterations: 160
  best_iteration: 140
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
  wall_s: 119.83634692600026
metrics:
  depth_0_m:
    before:
      square:
        t_s_s: 0.38
        e_s_pct: 5.412744030763861e-12
        delta_pct: 5.668203406230532e-05
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 5.4124029702506964e-12
        delta_pct: 6.067184065159382e-05
        finite: true
      sine:
        M_e_n: 121.63022752982238
        mu_n: -1.2882246512629785
        sigma_n: 71.67416794327383
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 113.32756777975783
        mu_n: -1.3369646379475213
        sigma_n: 65.75709384760246
        finite: true
    after:
      square:
        t_s_s: 0.18
        e_s_pct: 3.9221959013957534e-14
        delta_pct: 2.0463630789890886e-13
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.19
        e_s_pct: 6.593836587853729e-15
        delta_pct: 1.8189894035458566e-13
        finite: true
      sine:
        M_e_n: 19.961923369033233
        mu_n: 0.2023456537555183
        sigma_n: 7.758260903798863
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 29.47389965352883
        mu_n: 0.22252251660171823
        sigma_n: 5.445324873318192
        finite: true
  depth_4500_m:
    before:
      square:
        t_s_s: 0.4
        e_s_pct: 1.6032303210522514e-07
        delta_pct: 0.0025580228477792843
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.37
        e_s_pct: 1.654223610785266e-07
        delta_pct: 0.0027383453736774758
        finite: true
      sine:
        M_e_n: 122.6397703007051
        mu_n: -1.273641084322426
        sigma_n: 73.10249719765845
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 105.28885233014103
        mu_n: -1.3740647300970055
        sigma_n: 60.725143390366725
        finite: true
    after:
      square:
        t_s_s: 0.17
        e_s_pct: 2.1418600226752461e-13
        delta_pct: 4.5474735088646414e-14
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.18
        e_s_pct: 2.0111201592953877e-13
        delta_pct: -1.1368683772161604e-14
        finite: true
      sine:
        M_e_n: 20.961412758266828
        mu_n: 0.184993134883568
        sigma_n: 1.8805563898435653
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 24.295104612278408
        mu_n: 0.19973360073568466
        sigma_n: 4.988860575333643
        finite: true
  depth_11000_m:
    before:
      square:
        t_s_s: 0.5
        e_s_pct: 8.56409850439377e-05
        delta_pct: 0.0012048424735212394
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.44
        e_s_pct: 8.909041076776703e-05
        delta_pct: 0.001290817781602982
        finite: true
      sine:
        M_e_n: 151.11315482794475
        mu_n: -0.7357518006256476
        sigma_n: 95.10027819499038
        finite: true
        healthy: false
        health_reasons: error RMS 125.1 N over [19.00, 20.00) s > 100 N (2.5 % of A)
      sine_estimated:
        M_e_n: 96.12616916533955
        mu_n: -1.1187951732336154
        sigma_n: 55.64175400103411
        finite: true
    after:
      square:
        t_s_s: 0.24
        e_s_pct: 2.955857780762017e-13
        delta_pct: 5.570425173573312e-06
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.2
        e_s_pct: 1.1368683772161604e-14
        delta_pct: 2.5945376182789915e-05
        finite: true
      sine:
        M_e_n: 37.64886242994291
        mu_n: 0.26605976634460465
        sigma_n: 25.459015103377528
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 13.515406626343529
        mu_n: 0.18840633924801772
        sigma_n: 4.502397970434918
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
        worst_value: 1.4911762307889376
        worst_margin: 1.5088237692110624
        median_value: 0.9980813447243805
        worst_rig:
          depth_m: 3047.0367937555293
          temperature_c: 3.876824238118588
          beta_scale: 1.1010041634814316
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
        worst_value: 0.25
        worst_margin: 0.04999999999999999
        median_value: 0.18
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
        pass_rate: 0.84375
        worst_value: 66.51781735468103
        worst_margin: -6.5178173546810285
        median_value: 49.59531987871219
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
    pass_all: 0.84375
    diverged: 0
