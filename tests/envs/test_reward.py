"""Reward terms: they sum to the reward, are bounded, and ending never pays better than flying on."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from flapgym.envs.engine import REWARD_TERMS


@pytest.mark.parametrize("env_id", ["flapgym/MonarchHover-v0", "flapgym/MonarchClimb-v0", "flapgym/MonarchHoverGait-v0"])
def test_reward_terms_sum_to_reward(env_id):
    env = gym.make(env_id, termination_penalty=0.3)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    seen_end = False
    for _ in range(60):
        a = rng.uniform(-1, 1, env.action_space.shape)
        obs, r, term, trunc, info = env.step(a)
        total = sum(info[k] for k in REWARD_TERMS)
        assert r == pytest.approx(total, rel=1e-12, abs=1e-15)
        for k in REWARD_TERMS:
            assert k in info and np.isfinite(info[k])
        for k in ("J", "energy_integral", "torque_integral", "dx", "dv", "mean_power", "gait_params",
                  "angle_jump", "rate_jump", "continuity_jump", "position_error"):
            assert k in info
        if info["out_of_envelope"] or info["sim_failed"]:
            seen_end = True
            assert term and info["reward_termination"] == -0.3
        else:
            assert info["reward_termination"] == 0.0
        if term:
            env.reset()
    assert seen_end or env_id.endswith("Gait-v0")


def test_energy_and_torque_terms_are_eq19():
    """The energy and torque terms are the two halves of J (eq 19) over the wingbeat."""
    env = gym.make("flapgym/MonarchHover-v0", reset_noise_scale=0.0)
    env.reset(seed=0)
    _, _, _, _, info = env.step(env.unwrapped.gait_to_action("monarch-hover"))
    J = 1e4 * abs(info["energy_integral"]) + 1e3 * abs(info["torque_integral"])
    assert info["J"] == pytest.approx(J, rel=1e-14)
    assert info["J"] == pytest.approx(0.0298, rel=0.01)
    # the energy term charges eq 20's integral with the potential's linear trend taken out
    eng = env.unwrapped.engine
    T = 1.0 / info["gait_params"][0]
    e_rew = info["energy_integral"] + eng.mass * 9.81 * info["dx"][2] * T / 2
    assert info["energy_integral_reward"] == pytest.approx(e_rew, rel=1e-14)
    cE = 1e4 * abs(e_rew) / 0.0298
    assert info["reward_energy"] == pytest.approx(-0.3 * cE / (1 + cE), rel=1e-12)
    # the Table 1 gait from its published v0 is periodic to the paper's rounding: the
    # correction is a small fraction of the energy term
    assert abs(e_rew / info["energy_integral"] - 1) < 0.02
    env2 = gym.make("flapgym/MonarchHover-v0", reset_noise_scale=0.0, detrend_energy=False)
    env2.reset(seed=0)
    _, _, _, _, info2 = env2.step(env2.unwrapped.gait_to_action("monarch-hover"))
    cE = 1e4 * abs(info2["energy_integral"]) / 0.0298
    assert info2["energy_integral_reward"] == info2["energy_integral"]
    assert info2["reward_energy"] == pytest.approx(-0.3 * cE / (1 + cE), rel=1e-12)


def test_sinking_does_not_lower_the_energy_cost():
    """Starting a wingbeat with a small extra downward velocity sinks the flight; eq 20's
    energy integral drops with it (the potential -m g z falls), which made agents sink to the
    edge of the flight envelope. The detrended integral the reward charges is at least 5
    times less sensitive (about 14 times at the optimizer's hover gait, docs/envs.md)."""
    env = gym.make("flapgym/MonarchHover-v0", reset_noise_scale=0.0)
    eng = env.unwrapped.engine
    a = env.unwrapped.gait_to_action("monarch-hover")
    out = {}
    for s in (+1, -1):
        env.reset(seed=0)
        eng.v[0] = eng.v[0] + s * np.array([0.0, 0.0, 1e-3])
        _, _, _, _, info = env.step(a)
        out[s] = info
    assert out[1]["dx"][2] - out[-1]["dx"][2] > 1e-4  # the flight sinks
    d_raw = out[1]["energy_integral"] - out[-1]["energy_integral"]
    d_rew = out[1]["energy_integral_reward"] - out[-1]["energy_integral_reward"]
    assert d_raw < 0 and abs(d_rew) < abs(d_raw) / 5


def test_position_term_has_two_scales():
    """reward_position = -0.15 (s(e/0.25 l) + s(e/2.5 l))/2: still a slope far from the target."""
    env = gym.make("flapgym/MonarchHover-v0", reset_noise_scale=0.0)
    eng = env.unwrapped.engine
    assert eng.position_scale == pytest.approx(0.25 * eng.l) and eng.position_far_scale == pytest.approx(2.5 * eng.l)
    env.reset(seed=0)
    rng = np.random.default_rng(3)
    for _ in range(20):
        _, _, term, _, info = env.step(rng.uniform(-1, 1, 18))
        e = float(np.linalg.norm(info["position_error"]))
        c1, c2 = e / (0.25 * eng.l), e / (2.5 * eng.l)
        assert info["reward_position"] == pytest.approx(-0.075 * (c1 / (1 + c1) + c2 / (1 + c2)), rel=1e-12)
        if term:
            env.reset()
    # at 0.29 m (where agents trained with the near scale alone settled) the far term's
    # slope is more than 4 times the near term's
    c1, c2 = 0.29 / (0.25 * eng.l), 0.29 / (2.5 * eng.l)
    assert (1 / (2.5 * eng.l) / (1 + c2) ** 2) > 4 * (1 / (0.25 * eng.l) / (1 + c1) ** 2)


@pytest.mark.parametrize("env_id", ["flapgym/MonarchHover-v0", "flapgym/MonarchClimb-v0"])
def test_potential_position_shaping_telescopes(env_id):
    """position_shaping='potential': each wingbeat's term is the drop of the cost over it, so an
    episode's terms sum to cost(first distance) - cost(last distance); the start distance is 0."""
    env = gym.make(env_id, reset_noise_scale=0.05, position_shaping="potential", position_weight=0.8)
    eng = env.unwrapped.engine

    def cost(e):
        c1, c2 = e / eng.position_scale, e / eng.position_far_scale
        return 0.4 * (c1 / (1 + c1) + c2 / (1 + c2))

    env.reset(seed=1)
    a = env.unwrapped.gait_to_action("monarch-hover" if "Hover" in env_id else "monarch-climb")
    rng = np.random.default_rng(0)
    total, prev = 0.0, 0.0
    for _ in range(8):
        _, _, term, _, info = env.step(np.clip(a + rng.normal(0, 0.05, a.shape), -1, 1))
        assert not term
        e = float(np.linalg.norm(info["position_error"]))
        assert info["reward_position"] == pytest.approx(cost(prev) - cost(e), rel=1e-9, abs=1e-15)
        total += info["reward_position"]
        prev = e
    assert prev > 1e-5
    assert total == pytest.approx(-cost(prev), rel=1e-9)


def test_rewards_bounded_and_nonnegative_with_defaults():
    env = gym.make("flapgym/MonarchHover-v0")
    env.reset(seed=1)
    rng = np.random.default_rng(1)
    rs = []
    for _ in range(100):
        _, r, term, trunc, _ = env.step(rng.uniform(-1, 1, 18))
        rs.append(r)
        if term or trunc:
            env.reset()
    rs = np.array(rs)
    assert np.all(rs >= 0.0) and np.all(rs <= 1.0)


def test_good_gait_beats_random():
    """The paper's hover gait earns a clearly positive reward, much better than random gaits."""
    env = gym.make("flapgym/MonarchHover-v0", reset_noise_scale=0.0)
    env.reset(seed=0)
    a = env.unwrapped.gait_to_action("monarch-hover")
    good = [env.step(a)[1] for _ in range(10)]
    env.reset(seed=0)
    rng = np.random.default_rng(3)
    bad = []
    for _ in range(10):
        _, r, term, _, _ = env.step(rng.uniform(-1, 1, 18))
        bad.append(r)
        if term:
            env.reset()
    assert min(good) > 0.75 and np.mean(bad) < min(good) - 0.2


def test_continuity_jump_measured():
    env = gym.make("flapgym/MonarchHover-v0", reset_noise_scale=0.0)
    env.reset(seed=0)
    a = env.unwrapped.gait_to_action("monarch-hover")
    _, _, _, _, info = env.step(a)
    assert info["continuity_jump"] < 1e-9 and info["reward_continuity"] > -1e-9  # same gait as at reset
    b = a.copy()
    b[4] += 0.2  # phi_0 changes: the flapping angle jumps at the boundary
    _, _, _, _, info = env.step(b)
    assert info["angle_jump"][1] != 0.0 and info["continuity_jump"] > 0
    assert info["reward_continuity"] < 0
    _, _, _, _, info2 = env.step(b)  # flying on with the same gait: no jump
    assert info2["continuity_jump"] == pytest.approx(0.0, abs=1e-9)
