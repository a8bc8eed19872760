"""``reward_threshold`` in the registry and ``info["is_success"]`` (what SB3 logs as the success rate)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from flapgym.envs import ENV_IDS, REWARD_THRESHOLDS


def _paper_gait_episode(env_id):
    env = gym.make(env_id, reset_noise_scale=0.0)
    env.reset(seed=0)
    a = env.unwrapped.gait_to_action(env.unwrapped.engine.ref_gait)
    ret, infos = 0.0, []
    while True:
        _, r, term, trunc, info = env.step(a)
        ret += r
        infos.append(info)
        if term or trunc:
            return ret, infos, term


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reward_threshold_is_90_percent_of_the_paper_gait(env_id):
    spec = gym.spec(env_id)
    assert spec.reward_threshold == REWARD_THRESHOLDS[env_id]
    ret, infos, term = _paper_gait_episode(env_id)
    step = 0.01 if env_id.endswith("Gait-v0") else 0.1
    assert spec.reward_threshold == pytest.approx(math.floor(0.9 * ret / step) * step, abs=1e-9)
    # the paper's gait flies a whole episode periodically at the target: a success
    assert infos[-1]["is_success"] is True
    assert len(infos) == (spec.max_episode_steps or 1)


def test_is_success_false_off_target_and_on_termination():
    env = gym.make("flapgym/MonarchHover-v0")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    seen = 0
    for _ in range(40):
        _, _, term, trunc, info = env.step(rng.uniform(-1, 1, 18).astype(np.float32))
        assert isinstance(info["is_success"], bool)
        if info["is_success"]:
            assert np.linalg.norm(info["dv"]) <= 1.6e-3 * env.unwrapped.engine.v_ref
        if term:
            assert info["is_success"] is False
            seen += 1
            env.reset()
    assert seen > 0
    # a kick off the periodic orbit: not a success until it has settled
    env = gym.make("flapgym/MonarchHover-v0", reset_noise_scale=0.0, success_velocity_tol=1e-4)
    env.reset(seed=0)
    env.unwrapped.engine.v[0] += [0.05, 0.0, 0.0]
    _, _, _, _, info = env.step(env.unwrapped.gait_to_action("monarch-hover"))
    assert info["is_success"] is False
