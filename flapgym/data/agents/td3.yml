# TD3 hyperparameters in rl-zoo3 format (keyed by env id).
default: &td3_default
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
  noise_type: normal
  noise_std: 0.1
  normalize: false
  policy_kwargs: {net_arch: [256, 256]}

flapgym/MonarchHover-v0:
  <<: *td3_default

flapgym/MonarchClimb-v0:
  <<: *td3_default

flapgym/HawkmothHover-v0:
  <<: *td3_default

flapgym/BumblebeeHover-v0:
  <<: *td3_default

flapgym/FruitflyHover-v0:
  <<: *td3_default
