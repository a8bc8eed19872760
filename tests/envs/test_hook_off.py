"""With the registration hook turned off (``FLAPGYM_NO_GYMNASIUM_HOOK=1``, docs/performance.md,
Dependencies) the plain id is unknown until flapgym is imported; ``import flapgym.envs`` and the
``flapgym.envs:`` module prefix of ``gym.make`` are what a user does instead."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

MAKE = "env = gym.make({id!r}); env.reset(seed=0); env.step(env.action_space.sample()); print('OK')"


@pytest.mark.parametrize("code, ok", [
    ("import gymnasium as gym; " + MAKE.format(id="flapgym/MonarchHover-v0"), False),
    ("import gymnasium as gym, flapgym.envs; " + MAKE.format(id="flapgym/MonarchHover-v0"), True),
    ("import gymnasium as gym; " + MAKE.format(id="flapgym.envs:flapgym/MonarchHover-v0"), True),
])
def test_without_the_hook(tmp_path, code, ok):
    env = dict(os.environ, FLAPGYM_NO_GYMNASIUM_HOOK="1", PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=600)
    if ok:
        assert r.returncode == 0 and r.stdout.strip().endswith("OK"), r.stderr[-3000:]
    else:
        assert r.returncode != 0 and "NamespaceNotFound" in r.stderr, (r.stdout, r.stderr[-3000:])
