"""The free-flight hover ids (flapgym.envs.free_hover): the trim flown at a = 0 stays on its orbit
and earns the documented reward, the wing differences act, termination on a tumble, both
checkers, and the batched vector env equals SyncVectorEnv in every autoreset mode."""

from __future__ import annotations

import gc
import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import flapgym.envs  # noqa: F401  (registers the ids)
from flapgym.envs import FREE_IDS
from flapgym.envs.action import project_wings
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import DIFF_NAMES, Gait

HOVER, GUST = "flapgym/MonarchFreeHover-v0", "flapgym/MonarchFreeHoverGust-v0"


@pytest.mark.parametrize("abdomen", [True, False])
def test_zero_action_flies_the_trim_orbit(abdomen):
    env = gym.make(HOVER, reset_noise_scale=0.0, abdomen=abdomen)
    task = env.unwrapped.task
    obs, _ = env.reset(seed=0)
    k = env.action_space.shape[0]
    assert k == (22 if abdomen else 20) and env.unwrapped.action_names[-4:] == DIFF_NAMES
    assert obs.shape == (15 + k,)
    # the observation's attitude block is R0's first two columns, the rate omega0 / (2 pi f_n)
    np.testing.assert_allclose(obs[6:12], np.r_[task.R0[:, 0], task.R0[:, 1]], atol=1e-7)
    np.testing.assert_allclose(obs[12:15], task.W0 / (2 * math.pi * task.f_n), atol=1e-7)
    a = np.zeros(k, np.float32)
    for i in range(5):
        obs, r, term, trunc, info = env.step(a)
        assert not term
        # on the orbit to the integration's accuracy: a free wingbeat at the env's tolerance errs by up
        # to ~2e-5 m/s (docs/performance.md, Free flight), and the unstable orbit (largest multiplier
        # 1.71) grows it; an orbit lost would show errors of order 1 rad and 0.1 m/s
        assert info["attitude_error"] < 5e-5 and np.linalg.norm(info["position_error"]) < 5e-6
        assert np.linalg.norm(info["dv"]) < 5e-5
        # the documented value: alive - energy_weight s(1) = 1 - 0.3 / 2, the other terms ~0
        assert abs(info["reward_energy"] + 0.15) < 1e-5
        assert abs(r - 0.85) < 1e-4
        assert info["is_success"]
        np.testing.assert_array_equal(info["gait_params"][:19], task.ref_gait.params())
        np.testing.assert_array_equal(info["gait_params"][19:], 0.0)


def test_wing_differences_roll_and_tumble_terminates():
    env = gym.make(HOVER, reset_noise_scale=0.0)
    env.reset(seed=0)
    k = env.action_space.shape[0]
    a = np.zeros(k, np.float32)
    a[env.unwrapped.action_names.index("dphi_m")] = 1.0
    obs, r, term, trunc, info = env.step(a)
    # a larger right stroke: the flight leaves the symmetry plane (lateral velocity, roll/yaw rate)
    assert abs(info["v"][1]) > 1e-4 and abs(info["omega"][0]) + abs(info["omega"][2]) > 1e-2
    assert info["gait_params"][19] > 0
    n = 1
    while not term and n < 100:
        obs, r, term, trunc, info = env.step(a)
        n += 1
    assert term and (info["tumbled"] or info["out_of_envelope"])
    if info["tumbled"]:
        assert info["tilt"] > math.pi / 2


def test_project_wings_keeps_each_wing_in_bounds():
    g = Gait.from_params(gym.make(HOVER).unwrapped.task.ref_gait.params())
    rng = np.random.default_rng(1)
    P = np.tile(np.r_[g.params(), np.zeros(4)], (200, 1))
    P[:, 19:] = rng.uniform(-0.3, 0.3, (200, 4))
    Q = project_wings(P)
    for row in Q:
        h = Gait.from_params(row[:19], **dict(zip(DIFF_NAMES, row[19:])))
        assert h._wing_excess() <= 1e-12
    # rows without a difference untouched bit for bit
    np.testing.assert_array_equal(project_wings(P[:, :23] * np.r_[np.ones(19), np.zeros(4)]),
                                  P * np.r_[np.ones(19), np.zeros(4)])


def test_bad_keywords_name_the_field():
    with pytest.raises(FlapgymValueError, match="attitude_scale"):
        gym.make(HOVER, attitude_scale=0.0)
    with pytest.raises(FlapgymValueError, match="rate_kick_speed"):
        gym.make(GUST, rate_kick_speed=(1.0, 0.5))
    with pytest.raises(FlapgymValueError, match="no free orbit"):
        gym.make(HOVER, nominal_gait="monarch-hover")


@pytest.mark.parametrize("env_id", list(FREE_IDS))
def test_checkers_pass(env_id):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    gc.collect()
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        env = gym.make(env_id)
        check_env(env.unwrapped)
        sb3_check_env(env, warn=True)
        env.close()
    assert [str(x.message) for x in w] == []
    assert gym.spec(env_id).max_episode_steps == (120 if "Gust" in env_id else 100)


def test_gust_kicks_the_rate():
    env = gym.make(GUST, rate_kicks=(2, 2), rate_kick_window=(1, 2), kicks=(0, 0), gust_std=0.0)
    env.reset(seed=3)
    a = np.zeros(env.action_space.shape, np.float32)
    _, _, _, _, i1 = env.step(a)
    _, _, _, _, i2 = env.step(a)
    for i in (i1, i2):
        assert 0.2 <= np.linalg.norm(i["rate_kick"]) <= 1.0 and not i["kick"].any()


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP, AutoresetMode.DISABLED],
                         ids=lambda m: m.name)
@pytest.mark.parametrize("env_id,kw", [(HOVER, {}), (GUST, {"gust_std": 0.05, "kick_window": (1, 3),
                                                             "rate_kick_window": (1, 3)})])
def test_vector_env_is_sync_vector_env(env_id, kw, mode):
    from test_vector_sync import _actions, _assert_same, _pair

    n, steps, seed = 4, 12, 5
    sync, ours = _pair(env_id, n, mode, 4, **kw)
    _assert_same(sync.reset(seed=seed), ours.reset(seed=seed), "reset")
    rng = np.random.default_rng(0)
    ends = 0
    for t in range(steps):
        if mode == AutoresetMode.DISABLED and t > 0:
            done = term | trunc
            if done.any():
                opts = {"reset_mask": done.copy()}
                _assert_same(sync.reset(options=dict(opts)), ours.reset(options=dict(opts)), f"reset_mask {t}")
        a = _actions(ours, rng, n)
        s, o = sync.step(a), ours.step(a)
        for name, x, y in zip(("obs", "reward", "terminated", "truncated", "info"), s, o):
            _assert_same(x, y, f"step {t} {name}")
        obs, rew, term, trunc, info = o
        ends += int((term | trunc).sum())
    assert ends > 0


def test_render_is_refused_not_drawn_wrong():
    with pytest.raises(FlapgymValueError, match="render_mode"):
        gym.make(HOVER, render_mode="rgb_array")
    with pytest.raises(FlapgymValueError, match="render_mode"):
        gym.make_vec(HOVER, num_envs=2, render_mode="rgb_array")
