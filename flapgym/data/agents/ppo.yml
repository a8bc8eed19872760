# PPO hyperparameters in rl-zoo3 format (keyed by env id).
default: &ppo_default
  policy: MlpPolicy
  n_timesteps: 300000
  n_envs: 8
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.8
  gae_lambda: 0.9
  clip_range: 0.2
  ent_coef: 0.0
  normalize: false
  policy_kwargs: {net_arch: [256, 256], log_std_init: -1.0}

flapgym/MonarchHover-v0:
  <<: *ppo_default

flapgym/MonarchClimb-v0:
  <<: *ppo_default

flapgym/HawkmothHover-v0:
  <<: *ppo_default

flapgym/BumblebeeHover-v0:
  <<: *ppo_default

flapgym/FruitflyHover-v0:
  <<: *ppo_default
