env_id: flapgym/MonarchFreeHoverGust-v0
algo: ars
seed: 100
n_envs: 32
vec_env: batched
n_timesteps: 10000000
env_kwargs:
  residual: lqr
hyperparams:
  policy: LinearPolicy
  n_timesteps: 10000000
  n_envs: 32
  n_delta: 8
  n_top: 4
  learning_rate: lin_0.004
  delta_std: lin_0.005
  n_eval_episodes: 2
  zero_policy: true
  normalize: false
  policy_kwargs:
    with_bias: true
  env_kwargs:
    residual: lqr
torch_threads: 1
torch_version: 2.13.0+cpu
validation:
  episodes: 32
  every_steps: 30000
