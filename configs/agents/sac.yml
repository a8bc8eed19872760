# SAC hyperparameters in rl-zoo3 format (keyed by env id), read as they are by
#   python -m rl_zoo3.train --algo sac --env flapgym/MonarchHover-v0 --gym-packages flapgym --conf-file configs/agents/sac.yml
# and by agents/train.py. One step = one wingbeat; the reward is per-wingbeat quality,
# so a short discount horizon suffices.
default: &sac_default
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
  # -2 per action dimension (SB3's default is -1): less exploration noise at the end, so the
  # deterministic gait sits closer to the energy optimum
  target_entropy: -36.0
  normalize: false
  policy_kwargs: {net_arch: [256, 256]}
  # lower the exploration noise and the learning rate over the first 60k wingbeats
  # (~17 minutes on one core): the deterministic gait moves closer to the energy optimum
  callback:
    - flapgym.rl.SACAnneal:
        target_entropy_start: -36.0
        target_entropy_end: -90.0
        learning_rate_start: 0.0005
        learning_rate_end: 0.0001
        steps: 60000

flapgym/MonarchHover-v0:
  <<: *sac_default

flapgym/MonarchClimb-v0:
  <<: *sac_default

flapgym/HawkmothHover-v0:
  <<: *sac_default

flapgym/BumblebeeHover-v0:
  <<: *sac_default

flapgym/FruitflyHover-v0:
  <<: *sac_default
