# ARS on the gust task started from the open loop (no residual base): the settings of the
# 60-minute runs in docs/closed_loop.md, "RL on the gust task" (seeds 100-102), before the
# shipped ars.yml entry became residual RL on the LQR:
#   python agents/train.py --env flapgym/MonarchHoverGust-v0 --algo ars --conf configs/agents/ars_gust_open_loop.yml \
#       --seed 100 --budget-min 60 --out runs/ars-gust-s100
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
