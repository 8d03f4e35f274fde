# The robust main job (tuning/robust.yaml) with its training batches on the float32 plant
# (robust.training_plant_precision).  Run:
#   hydrajax tune --config tuning/robust_plant_float32.yaml --out DIR/tuned_efabc.yaml
# Not the default: experiments/training_precision_study.py found the seed-0 result changed
# (overshoot > 5 % on 6 of the 299 verify rigs) for a 1.12x shorter job (experiments/results/training_precision/, on the
# then main job's training ranges, bulk-modulus ratio 0.7-1.3; now 0.62-1.3 as robust.yaml).
# Validation, the report and verify run the default (float64) plant.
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
  # `verify --uncertainty tuning/robust.yaml` judges these targets.
  specs: {overshoot_pct: 3.0, settling_time_s: 0.3, sine_max_error_n: 60.0, command_rms_ma: null}
  uncertainty:
    depth_m: [0.0, 11000.0]
    temperature_c: [0.0, 20.0]
    beta_scale: [0.62, 1.3]  # as tuning/robust.yaml (tune.config.training_ranges)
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
  training_plant_precision: float32
