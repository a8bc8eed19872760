"""The SB3 adapter: the batched vector env drives an SB3 algorithm."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")


def test_sb3_vec_env_semantics():
    from flapgym.envs.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env("flapgym/MonarchHover-v0", num_envs=3, seed=5)
    obs = venv.reset()
    assert obs.shape == (3, 24) and obs.dtype == np.float32
    ended = 0
    for _ in range(12):
        obs, rew, dones, infos = venv.step(np.random.default_rng(0).uniform(-1, 1, (3, 18)))
        assert rew.shape == (3,) and len(infos) == 3
        for i in np.flatnonzero(dones):
            ended += 1
            assert infos[i]["terminal_observation"].shape == (24,)
            assert "TimeLimit.truncated" in infos[i] and "reward_energy" in infos[i]
            assert np.all(obs[i, 3:6] == 0)  # a new episode started
    assert ended > 0
    # same seed, same numbers
    v2 = make_sb3_vec_env("flapgym/MonarchHover-v0", num_envs=3, seed=5)
    np.testing.assert_array_equal(v2.reset(), make_sb3_vec_env("flapgym/MonarchHover-v0", num_envs=3, seed=5).reset())


def test_sb3_learns_a_few_steps():
    from stable_baselines3 import SAC

    from flapgym.envs.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env("flapgym/MonarchHover-v0", num_envs=2, seed=0)
    model = SAC("MlpPolicy", venv, learning_starts=10, batch_size=16, buffer_size=1000, seed=0, device="cpu")
    model.learn(40)
