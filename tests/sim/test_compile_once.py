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
from numba.core import event

import flapgym  # noqa: F401  (registers the envs)


class _Count(event.Listener):
    n = 0

    def on_start(self, ev):
        _Count.n += 1

    def on_end(self, ev):
        pass


def _n_compiled() -> int:
    """numba compiles so far in this process (either path: ahead-of-time kernels or not)."""
    return _Count.n


event.register("numba:compile", _Count())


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
    # the just-in-time path (the ahead-of-time kernels switched off)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), FLAPGYM_AOT="0")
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


def test_with_the_ahead_of_time_kernels_the_env_path_compiles_nothing_heavy(tmp_path):
    """From an empty compile cache, make + reset + step of the env and the batched vector env
    compile only helpers (well under the second after which the notice would print)."""
    from flapgym.sim import _aot

    if _aot.load() is None:
        pytest.skip(f"ahead-of-time kernels not in use: {_aot.status()}")
    code = (
        "import time, gymnasium as gym, flapgym\n"
        "t0 = time.process_time()\n"
        "e = gym.make('flapgym/MonarchHover-v0'); e.reset(seed=0); e.step(e.action_space.sample())\n"
        "v = gym.make_vec('flapgym/MonarchHover-v0', num_envs=4); v.reset(seed=0); v.step(v.action_space.sample())\n"
        "print(time.process_time() - t0)\n")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert "flapgym: compiling" not in p.stderr
    assert float(p.stdout.strip().splitlines()[-1]) < 20.0


def test_the_cli_offers_the_warmup_groups():
    from flapgym.cli import warmup as cli_warmup
    from flapgym.sim.warmup import GROUPS

    assert cli_warmup._GROUPS == GROUPS
