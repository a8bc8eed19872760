"""Copies of an env reuse the compiled kernels; the first compile says so once; warmup."""

from __future__ import annotations

import copy
import os
import pickle
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest

import flapgym  # noqa: F401  (registers the envs)
from flapgym.sim import core


def _n_compiled() -> int:
    return len(core._run_wingbeats.signatures) + len(core._run_rows.signatures)


def test_deep_copied_and_unpickled_envs_step_without_compiling_again():
    env = gym.make("flapgym/MonarchHover-v0").unwrapped
    env.reset(seed=0)
    a = np.zeros(env.action_space.shape, dtype=env.action_space.dtype)
    env.step(a)
    n = _n_compiled()
    for c in (copy.deepcopy(env), pickle.loads(pickle.dumps(env))):
        c.step(a)
        assert _n_compiled() == n


def test_a_writable_insect_array_uses_the_read_only_kernel():
    from flapgym.sim._compile import read_only

    a = np.zeros(3)
    v = read_only(a)
    assert not v.flags.writeable and np.shares_memory(a, v) and a.flags.writeable
    assert read_only(v) is v


@pytest.mark.slow  # a cold compile (about a minute of CPU)
def test_first_compile_prints_one_line_and_warmup_names_the_cache(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    p = subprocess.run([sys.executable, "-m", "flapgym", "warmup", "--only", "prescribed"], env=env,
                       capture_output=True, text=True, timeout=3000)
    assert p.returncode == 0, p.stderr
    notices = [ln for ln in p.stderr.splitlines() if ln.startswith("flapgym: compiling")]
    assert len(notices) == 1 and str(tmp_path / "cache") in notices[0]
    assert f"compile cache: {tmp_path / 'cache'}" in p.stdout
    assert any((tmp_path / "cache").rglob("*.nbi"))
    # a second process loads them: no notice
    p2 = subprocess.run([sys.executable, "-m", "flapgym", "warmup", "--only", "prescribed"], env=env,
                        capture_output=True, text=True, timeout=3000)
    assert p2.returncode == 0 and "flapgym: compiling" not in p2.stderr
