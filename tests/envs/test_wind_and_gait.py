"""Wind (a constant or gusty air velocity) and the one-shot gait bandit."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from flapgym.envs.engine import FlightEngine
from flapgym.model.gait import load_gait


def test_constant_wind_is_the_air_frame_flight_shifted():
    g = load_gait("monarch-hover")
    w = np.array([0.3, 0.0, -0.1])
    calm = FlightEngine("monarch-hover", 1, reset_noise_scale=0.0)
    windy = FlightEngine("monarch-hover", 1, reset_noise_scale=0.0, wind=w)
    a = calm.map.to_action(g)[None]
    v0 = np.asarray(g.v0)
    windy.v[:] = v0          # ground velocity v0 in the wind ...
    calm.v[:] = v0 - w       # ... is air-relative velocity v0 - w
    ow, oc = windy.step(a)["info"], calm.step(a)["info"]
    T = 1.0 / g.f
    np.testing.assert_allclose(ow["x"][0], oc["x"][0] + w * T, rtol=0, atol=1e-15)
    np.testing.assert_allclose(ow["dv"][0], oc["dv"][0], rtol=0, atol=1e-15)
    assert ow["torque_integral"][0] == oc["torque_integral"][0]  # torques: Galilean invariant
    m = windy.mass
    dxu = oc["x"][0]  # calm flight started at x = 0
    expected = oc["energy_integral"][0] + m * w @ dxu + 0.5 * m * (w @ w) * T - 0.5 * m * 9.81 * w[2] * T * T
    assert ow["energy_integral"][0] == pytest.approx(expected, rel=1e-12)
    np.testing.assert_array_equal(ow["wind"][0], w)


def test_zero_wind_is_exactly_the_default():
    e1 = gym.make("flapgym/MonarchHover-v0")
    e2 = gym.make("flapgym/MonarchHover-v0", wind=(0.0, 0.0, 0.0), gust_std=0.0)
    e1.reset(seed=2)
    e2.reset(seed=2)
    a = np.full(18, 0.1, np.float32)
    assert e1.step(a)[1] == e2.step(a)[1]


def test_gusts_vary_per_wingbeat():
    env = gym.make("flapgym/MonarchHover-v0", gust_std=0.2, reset_noise_scale=0.0)
    env.reset(seed=0)
    a = env.unwrapped.gait_to_action("monarch-hover")
    winds = [env.step(a)[4]["wind"] for _ in range(4)]
    assert all(w[1] == 0 for w in winds)  # x and z only by default
    assert len({tuple(w) for w in winds}) == 4


def test_gait_bandit_table1_gait():
    env = gym.make("flapgym/MonarchHoverGait-v0")
    env.reset(seed=0)
    a = env.unwrapped.gait_to_action("monarch-hover")
    assert a.shape == (21,)
    obs, r, term, trunc, info = env.step(a)
    assert term and not trunc and obs.shape == (1,)
    np.testing.assert_allclose(info["v0"], load_gait("monarch-hover").v0, atol=1e-12)
    assert info["J"] == pytest.approx(0.0298, rel=0.01)
    assert np.abs(info["dv"]).max() < 1e-3 and np.linalg.norm(info["dx"]) < 1e-3
    assert r > 0.75
    env.reset(seed=0)
    _, r_bad, *_ = env.step(np.zeros(21, np.float32))
    assert r_bad < r


def test_gait_vector_env_evaluates_every_step():
    venv = gym.make_vec("flapgym/MonarchHoverGait-v0", num_envs=4)
    venv.reset(seed=0)
    for _ in range(3):
        obs, r, term, trunc, info = venv.step(venv.action_space.sample())
        # SAME_STEP (as SyncVectorEnv): every row ended, so its step info is in final_info
        fin = info["final_info"]
        assert np.all(term) and np.all(fin["_J"]) and np.all(np.isfinite(fin["J"])) and "J" not in info
