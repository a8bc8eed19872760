"""Run by tests/envs/test_registration.py (and the wheel test) in a fresh interpreter.

It imports flapgym only inside a function, so the worker processes (spawn / forkserver start
fresh interpreters) know the plain id only through flapgym's Gymnasium hook.

    python workers_script.py sb3-forkserver sb3-spawn async-spawn async-forkserver
"""

import sys


def run(mode: str) -> None:
    import numpy as np

    env_id = "flapgym/MonarchHover-v0"
    kind, method = mode.split("-")
    if kind == "sb3":
        from stable_baselines3.common.env_util import make_vec_env
        from stable_baselines3.common.vec_env import SubprocVecEnv

        venv = make_vec_env(env_id, n_envs=2, vec_env_cls=SubprocVecEnv, vec_env_kwargs={"start_method": method})
        venv.seed(0)
        venv.reset()
        obs, r, done, info = venv.step(np.stack([venv.action_space.sample()] * 2))
    else:
        import gymnasium as gym

        venv = gym.vector.AsyncVectorEnv([lambda: gym.make(env_id)] * 2, context=method)
        venv.reset(seed=0)
        obs, r, term, trunc, info = venv.step(venv.action_space.sample())
        venv.close()
        venv = gym.make_vec(env_id, num_envs=2, vectorization_mode="async", vector_kwargs={"context": method})
        venv.reset(seed=0)
        obs, r, term, trunc, info = venv.step(venv.action_space.sample())
    venv.close()
    assert np.shape(r) == (2,) and np.isfinite(obs).all(), (np.shape(r), obs)
    print("OK", mode, flush=True)


if __name__ == "__main__":
    for m in sys.argv[1:]:
        run(m)
