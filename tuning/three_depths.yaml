# The nominal tuning job (= the built-in default of `hydrajax tune`; a test keeps
# them equal).  EFABC from the `baseline` preset at 0, 4500 and 11,000 m on the square and
# sine references of Tables 3-4.  Loss: per (depth, reference) ISE of the true force / A^2
# plus settle_weight x the ISE counted from settle_time_s after each square edge, normalised
# by the start parameters, geometric mean over references, soft worst case over depths
# (temperature on the log-loss).  Horizon curriculum 2 -> 5 -> 10 -> 20 s; Adam on
# log / cumulative-softplus coordinates, per-stage warm restarts (peak learning_rate x
# stage_lr_decay^s).  About 10-13 min on 2 CPU cores (README: median of 3 runs).  Keys: hydrajax.tune.config.TuneConfig.
controller: efabc
start: baseline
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
- {horizon_s: 2.0, iterations: 120}
- {horizon_s: 5.0, iterations: 80}
- {horizon_s: 10.0, iterations: 45}
- {horizon_s: 20.0, iterations: 30}
learning_rate: 0.05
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
