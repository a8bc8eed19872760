"""The batched vector env behaves as Gymnasium's SyncVectorEnv of the single env, in all
three autoreset modes: same observations, rewards, flags, infos and info masks at every
step, across episode ends (small ``max_episode_steps`` and quick terminations)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

MODES = [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP, AutoresetMode.DISABLED]


def _pair(env_id, n, mode, max_steps, **kw):
    fns = [(lambda: gym.make(env_id, max_episode_steps=max_steps, **kw))] * n
    sync = SyncVectorEnv(fns, autoreset_mode=mode)
    ours = gym.make_vec(env_id, num_envs=n, max_episode_steps=max_steps, autoreset_mode=mode, **kw)
    assert type(ours.unwrapped).__name__ in ("FlightVectorEnv", "GaitVectorEnv")
    return sync, ours


def _assert_same(a, b, path="info"):
    if isinstance(a, tuple):
        assert isinstance(b, tuple) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _assert_same(x, y, f"{path}[{i}]")
    elif isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), f"{path}: keys {sorted(set(a) ^ set(b))}"
        for k in a:
            _assert_same(a[k], b[k], f"{path}[{k!r}]")
    elif isinstance(a, np.ndarray) and a.dtype == object:
        assert isinstance(b, np.ndarray) and b.dtype == object and a.shape == b.shape, path
        for i, (x, y) in enumerate(zip(a, b)):
            if x is None or y is None:
                assert x is None and y is None, f"{path}[{i}]"
            else:
                _assert_same(x, y, f"{path}[{i}]")
    else:
        a, b = np.asarray(a), np.asarray(b)
        assert a.dtype == b.dtype and a.shape == b.shape, f"{path}: {a.dtype}{a.shape} vs {b.dtype}{b.shape}"
        np.testing.assert_array_equal(a, b, err_msg=path)


def _actions(env, rng, n):
    """Rows 0-1 near the task's gait (long episodes: truncation), the others random (quick ends)."""
    k = env.single_action_space.shape[0]
    a = rng.uniform(-1, 1, (n, k))
    a_ref = env.unwrapped.engine.ref_action
    a[:2] = np.clip(a_ref + 0.02 * rng.standard_normal((2, k)), -1, 1)
    return a.astype(np.float32)


@pytest.mark.parametrize("mode", MODES, ids=lambda m: m.name)
@pytest.mark.parametrize("env_id,kw", [
    ("flapgym/MonarchHover-v0", {}),
    ("flapgym/MonarchClimb-v0", {"gust_std": 0.1, "wind": (0.2, 0.0, -0.1)}),
    ("flapgym/MonarchHoverGait-v0", {}),
    # command steps inside the 4-wingbeat episodes (boundaries 1-2 and 3)
    ("flapgym/MonarchCruise-v0", {"step_windows": ((1, 2), (3, 3))}),
])
def test_vector_env_is_sync_vector_env(env_id, kw, mode):
    n, steps, seed = 4, 14, 5
    sync, ours = _pair(env_id, n, mode, 4, **kw)
    _assert_same(sync.reset(seed=seed), ours.reset(seed=seed), "reset")
    rng = np.random.default_rng(0)
    ends = truncs = 0
    for t in range(steps):
        if mode == AutoresetMode.DISABLED and t > 0:
            done = term | trunc
            if done.any():  # the caller resets what ended, with a mask
                opts = {"reset_mask": done.copy()}
                _assert_same(sync.reset(options=dict(opts)), ours.reset(options=dict(opts)), f"reset_mask {t}")
        a = _actions(ours, rng, n)
        s = sync.step(a)
        o = ours.step(a)
        for name, x, y in zip(("obs", "reward", "terminated", "truncated", "info"), s, o):
            _assert_same(x, y, f"step {t} {name}")
        obs, rew, term, trunc, info = o
        ends += int((term | trunc).sum())
        truncs += int(trunc.sum())
    assert ends > 0
    if "Gait" not in env_id:
        assert truncs > 0  # the time limit was crossed


def test_disabled_raises_where_sync_raises():
    sync, ours = _pair("flapgym/MonarchHover-v0", 3, AutoresetMode.DISABLED, 2)
    sync.reset(seed=0)
    ours.reset(seed=0)
    a = np.tile(ours.unwrapped.engine.ref_action, (3, 1)).astype(np.float32)
    for _ in range(2):
        sync.step(a)
        *_, trunc, _ = ours.step(a)
    assert trunc.all()
    with pytest.raises(AssertionError):
        sync.step(a)
    with pytest.raises(RuntimeError, match="reset_mask"):
        ours.step(a)
    # resetting some rows is not enough; resetting all of them is
    mask = np.array([True, False, True])
    ours.reset(options={"reset_mask": mask})
    with pytest.raises(RuntimeError, match=r"\[1\]"):
        ours.step(a)
    obs, info = ours.reset(options={"reset_mask": ~mask})
    assert info["_v0"].tolist() == [False, True, False]
    ours.step(a)


def test_reset_mask_validated_as_sync():
    sync, ours = _pair("flapgym/MonarchHover-v0", 2, AutoresetMode.NEXT_STEP, 5)
    for env in (sync, ours):
        env.reset(seed=0)
        with pytest.raises(TypeError):
            env.reset(options={"reset_mask": [True, False]})
        with pytest.raises(ValueError):
            env.reset(options={"reset_mask": np.array([True])})
        with pytest.raises(TypeError):
            env.reset(options={"reset_mask": np.array([1, 0])})
        with pytest.raises(ValueError):
            env.reset(options={"reset_mask": np.array([False, False])})


def test_reset_mask_keeps_other_rows():
    ours = gym.make_vec("flapgym/MonarchHover-v0", num_envs=3)
    ours.reset(seed=0)
    a = np.tile(ours.unwrapped.engine.ref_action, (3, 1)).astype(np.float32)
    obs1, *_ = ours.step(a)
    obs2, info = ours.reset(seed=9, options={"reset_mask": np.array([False, True, False])})
    np.testing.assert_array_equal(obs2[[0, 2]], obs1[[0, 2]])
    assert np.all(obs2[1, 3:6] == 0) and info["_v0"].tolist() == [False, True, False]
    single = gym.make("flapgym/MonarchHover-v0")
    o, i = single.reset(seed=9 + 1)  # row 1 of seed 9
    np.testing.assert_array_equal(obs2[1], o)
    np.testing.assert_array_equal(info["v0"][1], i["v0"])


def test_vector_render_is_a_tuple_of_frames():
    pytest.importorskip("matplotlib")
    venv = gym.make_vec("flapgym/MonarchHover-v0", num_envs=2, render_mode="rgb_array")
    venv.reset(seed=0)
    frames = venv.render()
    assert isinstance(frames, tuple) and len(frames) == 2
    assert all(f.ndim == 3 and f.shape[2] == 3 and f.dtype == np.uint8 for f in frames)
    venv.close()
