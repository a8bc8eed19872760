"""The env's contract: no step after termination until reset; actions of the action space's
shape and a real dtype only, refused with a message naming what is expected."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest


def _terminate(env, rng):
    for _ in range(200):
        _, _, term, trunc, _ = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        if term:
            return
        assert not trunc
    raise AssertionError("random actions did not terminate an episode in 200 wingbeats")


@pytest.mark.parametrize("wrapped", [False, True])
def test_step_after_termination_raises_until_reset(wrapped):
    env = gym.make("flapgym/MonarchHover-v0", max_episode_steps=-1)
    e = env if wrapped else env.unwrapped
    rng = np.random.default_rng(0)
    with pytest.raises((RuntimeError, gym.error.ResetNeeded), match="reset"):
        e.step(np.zeros(18, np.float32))  # before the first reset (wrapped: OrderEnforcing says it)
    e.reset(seed=0)
    _terminate(e, rng)
    a = np.zeros(18, np.float32)
    for _ in range(2):
        with pytest.raises(RuntimeError, match="reset"):
            e.step(a)
    e.reset()
    e.step(a)  # flies again


def test_gait_env_one_step_per_reset():
    env = gym.make("flapgym/MonarchHoverGait-v0").unwrapped
    env.reset(seed=0)
    a = env.gait_to_action("monarch-hover").astype(np.float32)
    _, r, term, _, _ = env.step(a)
    assert term
    with pytest.raises(RuntimeError, match="reset"):
        env.step(a)  # it used to return the same reward again
    env.reset(seed=0)
    assert env.step(a)[1] == r


@pytest.mark.parametrize("shape", [(18, 1), (1, 18), (2, 9), (17,), (19,), ()])
def test_wrong_shapes_refused(shape):
    env = gym.make("flapgym/MonarchHover-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(18,\).*got \(" + ", ".join(map(str, shape))):
        env.step(np.zeros(shape))


@pytest.mark.parametrize("bad", [np.array(["0.1"] * 18), np.zeros(18, complex), np.zeros(18, bool),
                                 np.array([None] * 18), "0.5"])
def test_non_real_actions_refused(bad):
    env = gym.make("flapgym/MonarchHover-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"real-valued array of shape \(18,\).*dtype"):
        env.step(bad)


def test_vector_env_shapes_refused():
    venv = gym.make_vec("flapgym/MonarchHover-v0", num_envs=2)
    venv.reset(seed=0)
    for shape in [(18,), (2, 18, 1), (36,), (1, 18)]:
        with pytest.raises(ValueError, match=r"shape \(2, 18\)"):
            venv.step(np.zeros(shape, np.float32))
    with pytest.raises(ValueError, match="dtype"):
        venv.step(np.zeros((2, 18), complex))
    venv.step(np.zeros((2, 18), np.float32))  # the right shape still flies
