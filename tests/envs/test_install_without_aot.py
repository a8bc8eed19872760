"""An install without the ahead-of-time kernels (``FLAPGYM_BUILD_AOT=0``, or a numba release
without ``numba.pycc``, whose build failure setup.py turns into a warning) works: the wheel has
no compiled module, the simulator compiles just in time, and the first step says so in one line.

    python -m pytest -m slow tests/envs/test_install_without_aot.py

The whole suite on the just-in-time path is the manual run ``FLAPGYM_AOT=0 python -m pytest``
(the loader then ignores the module exactly as if it had not been built; tests that are about
the module itself skip).
"""

from __future__ import annotations

import json
import os
import zipfile

import pytest

from flapgym import paper
from _packaging import build_wheel, clean_env, make_venv, run, setuptools_floor

pytestmark = pytest.mark.slow

SCRIPT = r"""
import flapgym
assert "{venv}" in flapgym.__file__, flapgym.__file__
from flapgym.sim import _aot
print("STATUS", _aot.status())
"""


def test_a_wheel_built_without_the_kernels_compiles_on_first_use(tmp_path):
    wheel = build_wheel(tmp_path, f"setuptools~={setuptools_floor()}.0",
                        env=dict(os.environ, FLAPGYM_BUILD_AOT="0"))
    assert not any("_kernels_aot" in n for n in zipfile.ZipFile(wheel).namelist())
    py = make_venv(tmp_path / "venv")
    run([py, "-m", "pip", "install", "-q", "--no-deps", "--ignore-installed", wheel])
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    env = clean_env(NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    r = run([py, "-c", SCRIPT.format(venv=tmp_path / "venv")], cwd=outside, env=env)
    assert "STATUS not built" in r.stdout, r.stdout
    r = run([tmp_path / "venv" / "bin" / "flapgym", "simulate", "--gait", "monarch-hover", "--json"], cwd=outside,
            env=env, timeout=3000)
    notices = [ln for ln in r.stderr.splitlines() if ln.startswith("flapgym: compiling")]
    assert len(notices) == 1 and "ahead-of-time kernels: not built" in notices[0], r.stderr
    assert round(json.loads(r.stdout)["J"], 4) == paper.J["monarch-hover"]  # Table 1
