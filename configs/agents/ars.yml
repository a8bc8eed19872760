# ARS (sb3-contrib's augmented random search) with a linear policy, rl-zoo3 format, keyed by env id:
#   python agents/train.py --env flapgym/MonarchHoverGust-v0 --algo ars --seed 100 --budget-min 60 --out runs/ars-gust-s100
# On the gust task the action is already a correction around the shipped optimizer gait (a = 0
# flies it), so a linear policy a = W obs + b is that gait plus linear state feedback: the shape
# of the LQR baseline (docs/closed_loop.md). zero_policy starts from W = 0, b = 0 (open loop).
# Each candidate flies n_eval_episodes whole disturbed episodes (120 wingbeats) on n_envs envs.
flapgym/MonarchHoverGust-v0:
  policy: LinearPolicy
  n_timesteps: 4000000  # --budget-min 60 stops it first on the 2-core machine
  n_envs: 2
  n_delta: 8
  n_top: 4
  learning_rate: 0.02
  delta_std: 0.03
  n_eval_episodes: 2
  zero_policy: true
  normalize: false
  policy_kwargs: {with_bias: true}
