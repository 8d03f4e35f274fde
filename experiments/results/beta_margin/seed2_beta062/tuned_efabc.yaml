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
  w0_rad_per_s: 1231.2841239490238
  k1_per_s: 104.75601288665004
  k2_per_s: 497.01435888364756
  lambda1: 0.0012124300387075777
  lambda2: 0.14271781361800717
  tau_s: 0.0011855111356127532
  kappa: 0.012264903601319446
  gamma: 1.0392173520730787e-22
  theta4_init: 700000000.0
  theta4_min: 600000000.0
  theta4_max: 1800000000.0
  theta5_init: 326200.0
  theta5_min: 279600.0
  theta5_max: 838800.0
fuzzy:
  firing: product
  scale_e3_per_pa: 2.034442082794244e-06
  scale_de3_s_per_pa: 7.528763864823421e-07
  centres_e3: [-4.520694591219406, -1.0308964281948194, 2.2450059634087878, 5.4337180921204755, 8.347757588400256,
    11.085525763719803, 13.761208768233242]
  widths_e3: [0.20233258574554502, 0.18749252712366804, 4.649071078976448, 0.7421067845276174, 0.5059138201795416,
    0.3637067265975935, 0.4013279080586988]
  centres_de3: [-5.078005106811388, -2.3319101449887816, 0.19199584584469065, 2.767635974655701, 3.9510392366057596,
    4.820911458014356, 5.838851782348888]
  widths_de3: [8.463717069020126, 3.944578204488542, 2.562118111682704, 0.24104841621566683, 0.2826445431271053,
    1.874087391489282, 1.8911806070990387]
  centres_u1: [-3.0, -1.34870290442372, 0.5005130857750921, 1.8838791588082282, 2.5253643788291393, 2.8644723411401216,
    3.0]
  centres_u2: [-1.0, -0.8327313486409184, -0.7404865791823615, 0.5453225710400953, 0.8171279347019138,
    0.9090305127234801, 1.0]
  delta_k1_per_s: 6.3826448921705285
  delta_k2_per_s: 757.8003537528127
  k1_min_per_s: 1.0
  k1_max_per_s: 60.0
  k2_min_per_s: 100.0
  k2_max_per_s: 1500.0
frontend:
  dc_anchor_rad_per_s: 93.70955535729603
  prefilter_tau_x_p_s: 0.018650925161530493
  prefilter_tau_p_s: 0.0007217409412148632
provenance:
  hydrajax_version: 0.1.0
  jax_version: 0.10.2
  created_utc: '2026-12-22T04:16:13Z'
  source: hydrajax tune
  start: robust_start
  depths_m: [0.0, 4500.0, 11000.0]
  references: [square, sine]
  loss: worst over depths of normalised ISE (1 = start), 20 s validation
  loss_value: 2.7767933101321147
  iterations: 160
  best_iteration: 90
  seed: 2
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
    seed: 2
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
  wall_s: 118.14066248399831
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
        t_s_s: 0.09
        e_s_pct: 6.2527760746888825e-15
        delta_pct: 2.8124658090106323
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.04
        e_s_pct: 4.53610482509248e-14
        delta_pct: 2.6539536044302623
        finite: true
      sine:
        M_e_n: 25.217489842341944
        mu_n: 0.21247460252308284
        sigma_n: 9.588180966483199
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 21.606103481711532
        mu_n: 0.2012282700567074
        sigma_n: 3.611515847144237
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
        t_s_s: 0.1
        e_s_pct: 1.8599166651256384e-13
        delta_pct: 0.9375330717278644
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.08
        e_s_pct: 1.3949374988442288e-13
        delta_pct: 1.068484298621172
        finite: true
      sine:
        M_e_n: 28.585698210659523
        mu_n: 0.2088918251775264
        sigma_n: 15.81852837470064
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 17.22847493649872
        mu_n: 0.18137267249276207
        sigma_n: 3.305813922372008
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
        t_s_s: 0.2
        e_s_pct: 6.734808266628534e-13
        delta_pct: 0.03341003796814448
        finite: true
        healthy: true
        health_reasons: ''
      square_estimated:
        t_s_s: 0.14
        e_s_pct: 2.578417479526252e-13
        delta_pct: 0.21128253774364794
        finite: true
      sine:
        M_e_n: 61.14304373927422
        mu_n: 0.33691645182225116
        sigma_n: 42.8874061825668
        finite: true
        healthy: true
        health_reasons: ''
      sine_estimated:
        M_e_n: 10.474577225019742
        mu_n: 0.16934868843103026
        sigma_n: 2.978445675414605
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
        worst_value: 2.630162836026648
        worst_margin: 0.3698371639733522
        median_value: 1.2555047469595593
        worst_rig:
          depth_m: 2455.368816403579
          temperature_c: 13.961268381258428
          beta_scale: 1.1448470487745017
          stiffness_scale: 0.7292665718042776
          kq_scale: 0.9475443256041083
          p_supply_pa: 15315324.112372654
          line_length_m: 3.747
          coulomb_n: 114.7144907207784
          damping_scale: 1.6511009113121817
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
        worst_value: 0.21
        worst_margin: 0.09
        median_value: 0.1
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
        pass_rate: 0.21875
        worst_value: 86.47859845686162
        worst_margin: -26.47859845686162
        median_value: 65.0601867165133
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
    pass_all: 0.21875
    diverged: 0
