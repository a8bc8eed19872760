"""The action map yields only admissible gaits; bad actions raise, out-of-range ones are clipped and flagged."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from flapgym.envs.action import ACTION_PARAMS, PHI_K_MARGIN, THETA_C_MARGIN, GaitMap
from flapgym.model.gait import PHI_MAX, PSI_MAX, load_gait
from flapgym.model.insect import load_insect


@pytest.mark.parametrize("insect", ["monarch", "fruitfly"])
def test_every_action_is_an_admissible_gait(insect):
    f_n = load_insect(insect).f_n
    m = GaitMap(f_n, ACTION_PARAMS, load_gait("monarch-hover"))
    rng = np.random.default_rng(0)
    corners = rng.choice([-1.0, 1.0], size=(500, m.dim))
    acts = np.vstack([rng.uniform(-1, 1, (2000, m.dim)), corners, np.zeros((1, m.dim))])
    P, V = m(acts)
    for p in P[::7]:
        g = m.gait(p, (0.0, 0.0, 0.0))  # Gait() rejects phi_K, theta_C at the open ends
        assert g.violations(f_n) == []
    i = {n: j for j, n in enumerate(("f", "beta", "phi_m", "phi_K", "phi_0", "theta_m", "theta_C", "theta_0", "theta_a", "psi_m", "psi_N", "psi_a", "psi_0"))}
    assert P[:, i["phi_K"]].min() >= PHI_K_MARGIN and P[:, i["phi_K"]].max() <= 1 - PHI_K_MARGIN
    assert P[:, i["theta_C"]].min() >= THETA_C_MARGIN
    assert np.all(np.abs(P[:, i["phi_m"]]) + np.abs(P[:, i["phi_0"]]) <= PHI_MAX + 1e-12)
    assert np.all(np.abs(P[:, i["psi_m"]]) + np.abs(P[:, i["psi_0"]]) <= PSI_MAX + 1e-12)
    assert np.all(P[:, i["psi_N"]] == 2)


def test_no_nominal_offset_and_inverse():
    m = GaitMap(10.2247, ACTION_PARAMS, load_gait("monarch-hover"))
    P, _ = m(np.zeros((1, m.dim)))
    assert P[0, 0] == pytest.approx(10.2247)  # f: middle of [0.85, 1.15] f_n, not the gait's 11.722
    g = load_gait("monarch-climb")
    P, _ = m(m.to_action(g)[None])
    np.testing.assert_allclose(P[0], g.params(), rtol=1e-12, atol=1e-14)


def test_nan_and_inf_actions_raise():
    env = gym.make("flapgym/MonarchHover-v0")
    env.reset(seed=0)
    a = np.zeros(18, np.float32)
    for bad in (np.nan, np.inf, -np.inf):
        b = a.copy()
        b[3] = bad
        with pytest.raises(ValueError, match="finite"):
            env.step(b)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(5))
    venv = gym.make_vec("flapgym/MonarchHover-v0", num_envs=2)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        venv.step(np.full((2, 18), np.nan, np.float32))


def test_out_of_range_action_clipped_and_flagged():
    env = gym.make("flapgym/MonarchHover-v0", disable_env_checker=True)
    env.reset(seed=0)
    a = np.zeros(18)
    a[0] = 3.0
    _, _, _, _, info = env.step(a)
    assert info["action_clipped"] is True
    assert info["gait_params"][0] == pytest.approx(1.15 * 10.2247)
    env.reset(seed=0)
    _, _, _, _, info2 = env.step(np.clip(a, -1, 1))
    assert info2["action_clipped"] is False
    assert info2["J"] == info["J"]
