# TQC (sb3-contrib) hyperparameters in rl-zoo3 format (keyed by env id): the shipped SAC
# settings with TQC's truncated distributional critics (25 quantiles per critic, 2 critics,
# the top 2 per critic dropped: sb3-contrib's defaults). Measured as a lever in docs/agents.md;
# not the shipped default.
default: &tqc_default
  policy: MlpPolicy
  n_timesteps: 200000
  learning_rate: 0.0005
  buffer_size: 300000
  learning_starts: 1000
  batch_size: 256
  gamma: 0.8
  tau: 0.01
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  target_entropy: -36.0
  top_quantiles_to_drop_per_net: 2
  normalize: false
  policy_kwargs: {net_arch: [256, 256], n_quantiles: 25, n_critics: 2}
  callback:
    - flapgym.rl.SACAnneal:
        target_entropy_start: -36.0
        target_entropy_end: -90.0
        learning_rate_start: 0.0005
        learning_rate_end: 0.0001
        steps: 60000

flapgym/MonarchHover-v0:
  <<: *tqc_default

flapgym/MonarchClimb-v0:
  <<: *tqc_default
