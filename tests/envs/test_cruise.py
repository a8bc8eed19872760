"""The speed-commanded task (flapgym/MonarchCruise-v0): its reward's normalisation, the
command schedule, a = 0 as the gain-scheduled open loop, termination and bad input."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import flapgym.envs  # noqa: F401
from flapgym.envs import CRUISE_EPISODE_STEPS, CRUISE_IDS, ENV_IDS
from flapgym.envs.rewards import CRUISE_TERMS
from flapgym.errors import FlapgymValueError
from flapgym.model.envelope import shipped_envelope

ID = "flapgym/MonarchCruise-v0"


def test_registered_outside_env_ids():
    assert ID in CRUISE_IDS and ID in gym.registry and ID not in ENV_IDS  # the goldens cover ENV_IDS
    assert gym.spec(ID).max_episode_steps == CRUISE_EPISODE_STEPS


@pytest.mark.parametrize("speed", [1.0, 2.0])
def test_optimizer_gait_at_its_speed_scores_three_quarters(speed):
    """Flying the sweep optimum at its own speed from its v0 (a = 0 at a sweep speed): J = J*,
    mean velocity = U e_x, so the reward is 1 - 0.5 s(1) - 0.5 s(0) = 0.75 per wingbeat."""
    env = gym.make(ID, speed_range=(speed, speed), command_steps=(0, 0))
    obs, _ = env.reset(seed=0)
    U_max = env.unwrapped.task.U_max
    assert U_max == 2.5 and obs[6] == pytest.approx(speed / U_max)
    g = shipped_envelope("monarch").gait_at(speed, True, "nearest")
    rewards = []
    for k in range(8):
        obs, r, term, trunc, info = env.step(np.zeros(18, np.float32))
        assert np.array_equal(info["gait_params"], g.params())  # a = 0: the sweep's optimum bit for bit
        rewards.append(r)
        if k == 0:
            assert info["J_ratio"] == 1.0  # J* is the same wingbeat on the env's simulator
        assert abs(info["speed_error"]) < 1e-4 and abs(info["climb_rate"]) < 1e-4
        assert not term
        # the speed cost is the sweep's own periodicity residual: |dx| <= 1e-5 m per wingbeat
        # (the optimizer's feasibility), i.e. a mean-velocity error of at most 1e-5 f sqrt(3) m/s
        e = np.linalg.norm(info["mean_velocity"] - [speed, 0, 0])
        assert e <= 1e-5 * 11.76 * np.sqrt(3)
        if k == 0:
            assert r == pytest.approx(0.75 - 0.5 * e / (e + 0.05 * env.unwrapped.task.v_ref), abs=1e-12)
    assert np.allclose(rewards, 0.75, atol=2e-3)


def test_zero_action_flies_the_interpolated_gait_and_rewards_sum():
    env = gym.make(ID, speed_range=(0.375, 0.375), command_steps=(0, 0))
    env.reset(seed=1)
    g = shipped_envelope("monarch").gait_at(0.375, True, "interpolate")
    rng = np.random.default_rng(0)
    for k in range(6):
        a = np.zeros(18) if k < 3 else rng.uniform(-1, 1, 18)
        _, r, term, _, info = env.step(a.astype(np.float32))
        if k < 3:
            assert np.array_equal(info["gait_params"], g.params())
        total = sum(info[t.name] for t in CRUISE_TERMS)
        assert r == pytest.approx(total, rel=1e-12) and 0.0 <= r <= 1.0
        assert info["speed_command"] == 0.375 and info["J_opt"] > 0 and np.isfinite(info["J"])
        assert info["J_ratio"] == pytest.approx(info["J"] / info["J_opt"], rel=1e-12)
        if term:
            break


def test_command_steps_in_their_windows():
    venv = gym.make_vec(ID, num_envs=16, step_windows=((3, 4), (7, 8)), max_episode_steps=10)
    obs, _ = venv.reset(seed=3)
    task = venv.unwrapped.task
    U0 = task.command.U.copy()
    assert np.all((U0 >= 0) & (U0 <= 2.5))
    np.testing.assert_allclose(obs[:, 6], U0 / 2.5, rtol=1e-6)
    changes = np.zeros(16, int)
    prev = U0.copy()
    for k in range(10):
        obs, r, term, trunc, info = venv.step(np.zeros((16, 18), np.float32))
        live = info["_speed_command"]
        np.testing.assert_array_equal(info["speed_command"][live], prev[live])
        new = info["next_speed_command"]
        moved = live & (new != prev)
        for i in np.flatnonzero(moved):
            assert k + 1 in (3, 4, 7, 8) and abs(new[i] - prev[i]) >= 0.25 - 1e-12
            assert info["last_command_change"][i] == k + 1
            changes[i] += 1
        np.testing.assert_allclose(obs[live, 6], new[live] / 2.5, rtol=1e-6)
        prev = np.where(live, new, prev)
        if (term | trunc).any():
            break
    assert set(changes.tolist()) <= {1, 2} and changes.min() >= 1


def test_leaving_the_envelope_terminates():
    """The interpolated gait at 2.1 m/s climbs at about 0.09 m/s: with a 1 cm altitude band the
    episode terminates within a few wingbeats."""
    env = gym.make(ID, speed_range=(2.1, 2.1), command_steps=(0, 0), max_position_error=0.01)
    env.reset(seed=0)
    for k in range(20):
        _, r, term, _, info = env.step(np.zeros(18, np.float32))
        if term:
            assert info["out_of_envelope"] and abs(info["position_error"][2]) > 0.01
            break
    assert term


def test_fixed_abdomen_schedule():
    env = gym.make(ID, abdomen=False, speed_range=(1.0, 1.0), command_steps=(0, 0))
    env.reset(seed=0)
    _, r, _, _, info = env.step(np.zeros(16, np.float32))
    g = shipped_envelope("monarch").gait_at(1.0, False, "nearest")
    assert np.array_equal(info["gait_params"], g.params()) and r == pytest.approx(0.75, abs=2e-3)


@pytest.mark.parametrize("kw,match", [
    ({"speed_range": (0.0, 3.0)}, "speed_range"),
    ({"speed_range": (1.0, 1.2)}, "min_change"),
    ({"command_steps": (0, 3)}, "command_steps"),
    ({"step_windows": ((40, 30),)}, "step_windows"),
    ({"step_windows": ((100, 160),)}, "step_windows"),
    ({"J_weight": -1}, "J_weight"),
    ({"speed_scale": 0}, "speed_scale"),
    ({"nominal_gait": "monarch-hover"}, "nominal_gait"),
])
def test_bad_keywords_name_the_field(kw, match):
    with pytest.raises(FlapgymValueError, match=match):
        gym.make(ID, **kw)


def test_scheduled_map_is_admissible_and_inverts():
    """Every correction at every command is an admissible gait (Table 1 and both nonlinear
    constraints), a = 0 is the interpolated gait, and the map inverts on its interior."""
    task = gym.make(ID).unwrapped.task
    m, f_n = task.map, task.f_n
    rng = np.random.default_rng(4)
    U = rng.uniform(0, 2.5, 400)
    A = rng.uniform(-1, 1, (400, m.dim))
    A[:80] = np.sign(A[:80])  # corners
    P, V = m(A, U)
    for p, v in zip(P, V):
        assert m.gait(p, v).violations(f_n) == []
    P0, _ = m(np.zeros((400, m.dim)), U)
    np.testing.assert_array_equal(P0, task.schedule.at(U)[0])
    a = 0.3 * rng.uniform(-1, 1, (50, m.dim))
    P, V = m(a, U[:50])
    back = m.params_to_action(P, V, U[:50])
    _, _, _, w_up, w_down = m._frame(U[:50])
    room = np.where(a >= 0, w_up, w_down) > 1e-9  # a parameter on a bound has no room on that side
    assert room.mean() > 0.5
    np.testing.assert_allclose(back[room], a[room], atol=1e-7)
