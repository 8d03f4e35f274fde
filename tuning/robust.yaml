# The robust main job: `hydrajax tune` with no --config runs exactly this
# (tests/test_tune.py keeps them equal).  --controller pi|eabc switches the controller
# (the freeze list is the controller's default: tune.config.ROBUST_FREEZE) but keeps this
# file's ranges; `hydrajax tune --controller eabc` alone is EABC's main job (the stated
# bulk-modulus range, tune.config.TRAINING_BETA_MARGIN).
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
stages:
- {horizon_s: 2.0, iterations: 100}
- {horizon_s: 4.0, iterations: 60}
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
  # Training targets (tune.config.TRAINING_SPECS): the stated overshoot spec is 5 %; the job
  # aims at 3 % for margin on rigs it never drew.  `hydrajax verify` judges 5 % by default;
  # `verify --uncertainty tuning/robust.yaml` judges these targets (on the training ranges).
  specs: {overshoot_pct: 3.0, settling_time_s: 0.3, sine_max_error_n: 60.0, command_rms_ma: null}
  # Training rigs (tune.config.training_ranges): model.md §15's ranges with the bulk-modulus
  # ratio's lower bound 0.08 below the stated 0.7, for margin at the soft-oil edge (trained
  # on 0.7-1.3, the EFABC job's gains fell into a 50 Hz limit cycle on 2 of 1,000 fresh
  # rigs, both at 0.72; README, The bulk-modulus margin).  `hydrajax verify` judges the
  # stated ranges.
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
  training_plant_precision: default  # or float32: RK4 substeps in float32
  # Two runs (seeds 0 and 1), the better by validation loss kept (tune.config.MAIN_JOB_STARTS).
  starts: 2
