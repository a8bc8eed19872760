# Tiny SAC settings for the CI smoke test (a few hundred steps); not for real training.
flapgym/MonarchHover-v0:
  policy: MlpPolicy
  n_timesteps: 300
  learning_rate: 0.001
  buffer_size: 10000
  learning_starts: 100
  batch_size: 64
  gamma: 0.8
  train_freq: 1
  gradient_steps: 1
  policy_kwargs: {net_arch: [32, 32]}
