"""Residual actions (``residual=`` option, flapgym.envs.residual): a = 0 on the residual env
flies the baseline controller exactly, and a correction adds to the baseline's action."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import flapgym.envs  # noqa: F401
from flapgym.errors import FlapgymValueError
from flapgym.evaluation.robustness import load_controller

CASES = [("flapgym/MonarchHoverGust-v0", "lqr", "lqr", {}),
         ("flapgym/MonarchFreeHoverGust-v0", "lqr", "lqr", {}),
         ("flapgym/MonarchCruise-v0", "scheduled-lqr", None, {"step_windows": ((1, 2), (3, 3))})]


def _baseline(env, name):
    if name is None:
        from flapgym.baselines.cruise import cruise_controller

        return cruise_controller("scheduled-lqr", env)
    return load_controller(name, env)[1]


@pytest.mark.parametrize("env_id,residual,controller,kw", CASES, ids=[c[0].split("/")[1] for c in CASES])
def test_zero_residual_is_the_baseline(env_id, residual, controller, kw):
    """The same seed: the baseline on the plain env and a = 0 on the residual env fly the same
    wingbeats (same observations, rewards and flown gaits), with kicks and gusts."""
    n, steps = 3, 6
    plain = gym.make_vec(env_id, num_envs=n, **kw)
    res = gym.make_vec(env_id, num_envs=n, residual=residual, **kw)
    try:
        ctrl = _baseline(plain, controller)
        o1, _ = plain.reset(seed=11)
        o2, _ = res.reset(seed=11)
        np.testing.assert_array_equal(o1, o2)
        zero = np.zeros((n, res.single_action_space.shape[0]), np.float32)
        moved = False
        for _ in range(steps):
            a, _ = ctrl.predict(o1)
            moved |= bool(np.any(np.abs(a) > 1e-3))
            o1, r1, t1, _, i1 = plain.step(a)
            o2, r2, t2, _, i2 = res.step(zero)
            np.testing.assert_array_equal(o1, o2)
            np.testing.assert_array_equal(r1, r2)
            np.testing.assert_array_equal(i1["gait_params"], i2["gait_params"])
        assert moved, "the baseline never acted: the test would not tell the residual from open loop"
    finally:
        plain.close()
        res.close()


def test_residual_adds_to_the_base():
    """a flies clip(base + a): a correction on top of the LQR is the LQR's action plus it."""
    env_id = "flapgym/MonarchHoverGust-v0"
    plain = gym.make(env_id)
    res = gym.make(env_id, residual="lqr")
    ctrl = load_controller("lqr", plain)[1]
    o, _ = plain.reset(seed=3)
    res.reset(seed=3)
    da = np.full(plain.action_space.shape, 0.05, np.float32)
    a, _ = ctrl.predict(o)
    _, r1, _, _, i1 = plain.step(np.clip(a + da, -1, 1))
    _, r2, _, _, i2 = res.step(da)
    np.testing.assert_allclose(i1["gait_params"], i2["gait_params"], rtol=0, atol=1e-6)
    assert r1 == pytest.approx(r2, abs=1e-6)


@pytest.mark.parametrize("env_id,residual,match", [
    ("flapgym/MonarchCruise-v0", "lqr", "scheduled-lqr"),
    ("flapgym/MonarchHoverGust-v0", "scheduled-lqr", "cruise task"),
    ("flapgym/MonarchHoverGust-v0", "pid", "residual must be None or one of"),
])
def test_bad_residual(env_id, residual, match):
    with pytest.raises(FlapgymValueError, match=match):
        gym.make(env_id, residual=residual)


def test_residual_policy_flies_the_residual_env(tmp_path):
    """A policy trained on the residual env, loaded from its run folder onto the plain env,
    flies what the residual env flies (load_controller wraps it as base + policy); a model
    trained without the base is refused on a residual env."""
    import torch
    import yaml
    from sb3_contrib import ARS

    env_id = "flapgym/MonarchHoverGust-v0"
    res = gym.make(env_id, residual="lqr")
    model = ARS("LinearPolicy", res, seed=0, policy_kwargs={"with_bias": True})
    g = torch.Generator().manual_seed(0)
    with torch.no_grad():
        for p in model.policy.parameters():
            p.copy_(0.02 * torch.randn(p.shape, generator=g))
    run = tmp_path / "run"
    (run / "best_by_reward").mkdir(parents=True)
    zp = run / "best_by_reward" / "best_model.zip"
    model.save(zp)
    (run / "config.yml").write_text(yaml.safe_dump({"env_kwargs": {"residual": "lqr"}}))
    plain = gym.make(env_id)
    _, ctrl = load_controller(str(zp), plain)
    o1, _ = plain.reset(seed=5)
    o2, _ = res.reset(seed=5)
    for _ in range(4):
        a1, _ = ctrl.predict(o1)
        a2, _ = model.predict(o2, deterministic=True)
        assert np.any(np.abs(a2) > 1e-3)  # the correction is not zero
        o1, r1, *_ = plain.step(a1)
        o2, r2, *_ = res.step(a2)
        np.testing.assert_allclose(o1, o2, rtol=0, atol=1e-6)
        assert r1 == pytest.approx(r2, abs=1e-6)
    (run / "config.yml").write_text(yaml.safe_dump({"env_kwargs": {}}))
    with pytest.raises(FlapgymValueError, match="trained with residual=None"):
        load_controller(str(zp), res)


def test_docs_example_runs():
    """docs/envs.md's residual example runs as written."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "envs.md").read_text()
    part = text[text.index("**Residual actions**"):]
    code = re.search(r"```python\n(.*?)```", part, flags=re.S).group(1)
    ns: dict = {}
    exec(compile(code, "docs/envs.md: Residual actions", "exec"), ns)
    assert np.isfinite(ns["reward"])
