"""The cruise task's baselines: the lookup flies the nearest sweep optimum, the interpolation
is the a = 0 policy, and the gain-scheduled LQR holds a held-out speed and level flight where
the open loop drifts out of the envelope."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import flapgym.envs  # noqa: F401
from flapgym.baselines.cruise import CRUISE_CONTROLLERS, cruise_controller
from flapgym.errors import FlapgymValueError

from _scripts import load_script

ID = "flapgym/MonarchCruise-v0"


def _fly(name, U, steps=150):
    env = gym.make(ID, speed_range=(U, U), command_steps=(0, 0))
    c = cruise_controller(name, env)
    obs, _ = env.reset(seed=0)
    infos = []
    for _ in range(steps):
        a, _ = c.predict(obs)
        obs, r, term, trunc, info = env.step(a)
        infos.append(info)
        if term:
            break
    return c, infos, term


def test_lookup_flies_the_nearest_optimum():
    c, infos, term = _fly("lookup", 0.375, steps=60)
    s = c.schedule
    assert s.speeds[s.nearest([0.375])[0]] == 0.25  # halfway: the tie goes to the slower speed
    for info in infos:
        np.testing.assert_allclose(info["gait_params"], s.params[1], rtol=0, atol=1e-6)  # float32 actions
    assert info["speed_error"] == pytest.approx(-0.125, abs=2e-4)  # on its own orbit: its own sweep speed


def test_interpolation_is_the_zero_action():
    env = gym.make(ID)
    obs, _ = env.reset(seed=2)
    a, _ = cruise_controller("interpolated", env).predict(obs)
    assert a.shape == (18,) and np.all(a == 0)
    a, _ = cruise_controller("interpolated", env).predict(np.stack([obs, obs]))
    assert a.shape == (2, 18)


def test_scheduled_lqr_holds_speed_and_altitude_where_the_open_loop_drifts_away():
    _, infos, term = _fly("interpolated", 0.375)
    assert term  # sinks about 0.09 m/s: out of the 0.305 m altitude band within 150 wingbeats
    _, infos, term = _fly("scheduled-lqr", 0.375)
    assert not term and len(infos) == 150
    last = infos[-20:]
    assert max(abs(i["speed_error"]) for i in last) < 0.005
    assert max(abs(i["climb_rate"]) for i in last) < 0.002
    assert max(abs(i["position_error"][2]) for i in last) < 0.05


def test_bad_name_and_env():
    env = gym.make(ID)
    with pytest.raises(FlapgymValueError, match="lookup"):
        cruise_controller("pid", env)
    with pytest.raises(FlapgymValueError, match="MonarchCruise"):
        cruise_controller(CRUISE_CONTROLLERS[0], gym.make("flapgym/MonarchHover-v0"))


def test_settle_time_of_the_transition_benchmark():
    b = load_script("benchmarks/cruise.py", "cruise_bench")
    e = np.array([0.0, 0.0, 0.5, 0.3, 0.05, 0.01, 0.0, 0.0])  # step at boundary 2: wingbeats 3..8
    assert b.settle_wingbeats(e, 2, 0.02) == 4  # wingbeat 6 (the 4th after the step) and on stay in
    assert b.settle_wingbeats(e, 2, 1.0) == 1
    assert b.settle_wingbeats(np.r_[e[:-1], 0.1], 2, 0.02) is None  # the last wingbeat is outside
    assert b.settle_wingbeats(np.r_[e[:-2], np.nan, np.nan], 2, 0.02) is None  # terminated
