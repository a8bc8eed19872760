env_id: flapgym/MonarchCruise-v0
algo: ars
seed: 100
n_envs: 16
vec_env: batched
n_timesteps: 10000000
env_kwargs:
  residual: scheduled-lqr
hyperparams:
  policy: LinearPolicy
  n_timesteps: 10000000
  n_envs: 16
  n_delta: 8
  n_top: 4
  learning_rate: lin_0.002
  delta_std: lin_0.005
  n_eval_episodes: 1
  zero_policy: true
  normalize: false
  policy_kwargs:
    with_bias: true
  env_kwargs:
    residual: scheduled-lqr
  validation_episodes: 32
torch_threads: 1
torch_version: 2.13.0+cpu
