"""The paper's Table 1 gaits applied through the action map stay periodic in the env."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest


@pytest.mark.parametrize("env_id,gait,abdomen", [
    ("flapgym/MonarchHover-v0", "monarch-hover", True),
    ("flapgym/MonarchHover-v0", "monarch-hover-fixed-abdomen", False),
    ("flapgym/MonarchClimb-v0", "monarch-climb", True),
])
def test_table1_gait_20_wingbeats(env_id, gait, abdomen):
    env = gym.make(env_id, reset_noise_scale=0.0, abdomen=abdomen)
    obs, info = env.reset(seed=0)
    from flapgym.model.gait import load_gait

    g = load_gait(gait)
    np.testing.assert_array_equal(info["v0"], np.asarray(g.v0))
    a = env.unwrapped.gait_to_action(g)
    for k in range(20):
        obs, r, term, trunc, info = env.step(a)
        assert not term and not trunc
        assert np.abs(info["dv"]).max() < 1e-3, f"wingbeat {k}: dv = {info['dv']}"
        assert np.linalg.norm(info["position_error"]) < 1e-3, f"wingbeat {k}: {info['position_error']}"
        np.testing.assert_allclose(info["gait_params"][:10], g.params()[:10], rtol=1e-12, atol=1e-15)
    assert np.isfinite(obs).all()
