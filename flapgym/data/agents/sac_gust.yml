# SAC on the gust task (docs/closed_loop.md), rl-zoo3 format, keyed by env id:
#   python agents/train.py --env flapgym/MonarchHoverGust-v0 --algo sac --conf configs/agents/sac_gust.yml \
#       --seed 0 --budget-min 60 --out runs/sac-gust-s0
# then   flapgym robustness --controller runs/sac-gust-s0/best_model.zip lqr open-loop --trials 64 --seed 0 1 2 3 4
# The gust env's action is already a residual: a correction of each gait parameter around
# the shipped optimizer gait of at most 10% of its Table 1 interval (a = 0 flies that gait),
# so the policy starts from a good open-loop gait and only has to learn the feedback.
# Settling a kick takes 5-30 wingbeats (the LQR's slowest closed-loop multiplier is 0.87), so
# the discount horizon is longer than for the steady tasks (gamma 0.95: ~20 wingbeats).
flapgym/MonarchHoverGust-v0:
  policy: MlpPolicy
  n_timesteps: 150000  # about 60 minutes on one core of the 2-core machine; --budget-min 60 stops it
  learning_rate: 0.0003
  buffer_size: 300000
  learning_starts: 2000
  batch_size: 256
  gamma: 0.95
  tau: 0.01
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  # -2 per action dimension: a deterministic residual close to 0 away from disturbances
  target_entropy: -36.0
  normalize: false
  # log_std_init -3: the first corrections are small (std 0.05 of the range), the flights start on the nominal gait
  policy_kwargs: {net_arch: [256, 256], log_std_init: -3.0}
