# ARS (sb3-contrib's augmented random search) with a linear policy, rl-zoo3 format, keyed by env id.
# The flight tasks (hover, climb; agents/train.py's default algorithm for them): the action
# is the whole gait over the full admissible range (a = 0 is the middle of the range, not a
# known gait), so a linear policy is a gait (the bias) plus linear feedback on the
# observation, and zero_policy starts from the middle of the range. Each candidate flies one
# 100-wingbeat episode, all 16 from the same reset draw (common random numbers), and with
# n_envs = 2 n_delta n_eval_episodes = 16 train.py flies the 16 as rows of the batched
# vector env: one simulator call per wingbeat for the whole population, on all cores
# (rl-zoo3 steps its envs one by one and evaluates one candidate at a time: give it
# -params n_envs:1 there). Measured on tuning seeds (docs/agents.md, "ARS on the flight tasks"):
#   python agents/train.py --env flapgym/MonarchHover-v0 --seed 3 --budget-min 30 --out runs/ars-hover-s3
default: &ars_flight
  policy: LinearPolicy
  n_timesteps: 10000000  # --budget-min stops it first on the 2-core machine (~900 wingbeats/s on one core)
  n_envs: 16
  n_delta: 8
  n_top: 4
  # step and exploration decay linearly to 0 over the --budget-min wall clock (flapgym's ARS):
  # constant 0.02 / 0.03 stalled at 1.03-1.04 x the optimizer's J (seed 2), lin_0.03 reached
  # 1.008 x (seed 3), docs/agents.md
  learning_rate: lin_0.03
  delta_std: lin_0.03
  n_eval_episodes: 1
  zero_policy: true
  normalize: false
  policy_kwargs: {with_bias: true}

# Hover: the position term as potential-based shaping (an episode's position terms sum to the
# cost of its last distance, so holding the start every wingbeat no longer outweighs J; with the
# per-wingbeat cost ARS traded J for position hold, 1.06-1.08 x the optimizer's J on the report
# seeds). Tuning seeds 0, 1, 2 (docs/agents.md, "Potential-based position shaping").
flapgym/MonarchHover-v0:
  <<: *ars_flight
  env_kwargs: {position_shaping: potential, position_weight: 1.0}

# Climb: the same shaping (the distance from the climb path). Tuning seed 0: 1.012 x the
# optimizer's J with it, 1.027 x with the per-wingbeat cost; seed 1: 1.045 x (docs/agents.md).
flapgym/MonarchClimb-v0:
  <<: *ars_flight
  env_kwargs: {position_shaping: potential, position_weight: 1.0}

# The speed-commanded task: the action is a correction around the envelope's gait interpolated
# at the command (a = 0 flies the gain-scheduled open loop), so zero_policy starts from that open
# loop, and a linear policy a = W obs + b adds velocity and altitude feedback and a correction
# linear in the commanded speed (observation entry 6). Each candidate flies one 150-wingbeat
# episode (a random command stepped once or twice), all 16 from the same reset draw. The
# corrections reach half of each parameter's interval (nominal_scale 0.5), five times the gust
# task's, hence a third of the flight tasks' exploration (docs/envs.md, MonarchCruise-v0).
flapgym/MonarchCruise-v0:
  <<: *ars_flight
  # steps 5x smaller than the first residual runs' (lin_0.01 both): on the validation
  # episodes of tuning seed 5 the first lin_0.01 update lost 10 of the scheduled LQR's 107 per
  # episode; at lin_0.002 / lin_0.005 tuning seed 0 stayed within 2 of its start
  # (benchmarks/results/rl_tuning/)
  learning_rate: lin_0.002
  delta_std: lin_0.005
  # residual RL: the action corrects the gain-scheduled LQR (residual=scheduled-lqr,
  # flapgym.envs.residual), so zero_policy starts from that baseline (settles in 3 wingbeats at
  # 1.02 x the optimizer's J) instead of the open loop, which a 15-minute run from zero left
  # settling in 19 wingbeats (tuning seed 0, docs/envelope.md)
  env_kwargs: {residual: scheduled-lqr}

# The gust tasks, as residual RL: the action corrects the LQR (residual=lqr,
# flapgym.envs.residual), so zero_policy starts as the LQR and a linear policy a = W obs + b is
# the LQR plus a learned linear correction.
#   python agents/train.py --env flapgym/MonarchHoverGust-v0 --algo ars --seed 100 --budget-min 15 --out runs/ars-gust-s100
# From the open loop (W = 0 without the base) the 60-minute runs held position 2x less tightly
# than the LQR (docs/closed_loop.md). Each candidate flies n_eval_episodes = 2 disturbed
# 120-wingbeat episodes, the 32 of a population from the same two reset draws (common random
# numbers), as rows of the batched vector env.
flapgym/MonarchHoverGust-v0: &ars_gust
  <<: *ars_flight
  n_envs: 32
  n_eval_episodes: 2
  learning_rate: lin_0.02
  delta_std: lin_0.02
  env_kwargs: {residual: lqr}

# The free hover with kicks and gusts (22 actions incl. the left-right wing differences): the
# LQR is the 12-state free-thorax design (docs/closed_loop.md, Free hover).
flapgym/MonarchFreeHoverGust-v0: &ars_free
  <<: *ars_gust
  # 5x smaller steps than the gust task's: the free LQR is a 22-input x 33-observation gain, a
  # residual step of the gust task's size moves it far from the LQR (docs/closed_loop.md)
  learning_rate: lin_0.004
  delta_std: lin_0.005

# The hard regime (doubled kicks, sensor noise, the insect +-10 % per episode): the same
# residual RL on the free-thorax LQR, which is designed on the nominal insect. The observation
# carries the previous (flown) action, so a linear policy can also feed it back: a linear filter
# over wingbeats, which an integral correction of a steady lift error needs.
flapgym/MonarchFreeHoverHard-v0: *ars_free
