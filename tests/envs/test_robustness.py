"""5,000 random actions across all ids: nothing raises, every observation and reward is finite
because the simulation was (no failed simulations hidden behind a finite fallback).
The 100,000-action soak is ``python benchmarks/soak_envs.py``."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from flapgym.envs import ENV_IDS


def test_random_actions_5000():
    per_id = 5000 // len(ENV_IDS) + 1
    total = 0
    for j, env_id in enumerate(ENV_IDS):
        env = gym.make(env_id)
        rng = np.random.default_rng(100 + j)
        obs, _ = env.reset(seed=j)
        for _ in range(per_id):
            # mostly uniform actions, some at the corners of the box and beyond (clipped)
            u = rng.random()
            if u < 0.1:
                a = rng.choice([-1.0, 1.0], env.action_space.shape)
            elif u < 0.15:
                a = rng.uniform(-3, 3, env.action_space.shape)
            else:
                a = rng.uniform(-1, 1, env.action_space.shape)
            obs, r, term, trunc, info = env.step(a.astype(np.float32))
            total += 1
            assert not info["sim_failed"], (env_id, info["sim_status"], a)
            assert np.all(np.isfinite(obs)) and np.isfinite(r)
            assert env.observation_space.contains(obs)
            assert np.isfinite(info["J"]) and np.all(np.isfinite(info["dv"]))
            if term or trunc:
                obs, _ = env.reset()
    assert total >= 5000
