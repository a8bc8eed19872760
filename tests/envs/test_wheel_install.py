"""A built wheel, installed in a new venv, makes the env from a script outside the repo.

    pytest -m slow tests/envs/test_wheel_install.py

By default the new venv borrows the dependencies (numpy, numba, gymnasium, ...) of the
running interpreter through a ``.pth`` line, so the test needs no network; flapgym
itself comes only from the wheel (the test checks ``flapgym.__file__``). Set
``FLAPGYM_WHEEL_TEST_FULL=1`` to let pip install the dependencies into the venv too.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = r"""
import sys, numpy as np, gymnasium
env = gymnasium.make("{env_id}")
obs, info = env.reset(seed=0)
obs, r, term, trunc, info = env.step(env.action_space.sample())
import flapgym
assert "{venv}" in flapgym.__file__, flapgym.__file__
assert np.isfinite(obs).all() and np.isfinite(r)
print("OK", flapgym.__file__, float(info["J"]))
"""


def _build_wheel(tmp: Path) -> Path:
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, src / name)
    shutil.copytree(ROOT / "flapgym", src / "flapgym",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc", "*.pyc"))
    dist = tmp / "dist"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                    "-w", str(dist), str(src)], check=True, cwd=tmp)
    wheels = list(dist.glob("flapgym-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


@pytest.mark.slow
def test_wheel_in_new_venv(tmp_path):
    wheel = _build_wheel(tmp_path)
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    py = venv / "bin" / "python"
    full = os.environ.get("FLAPGYM_WHEEL_TEST_FULL") == "1"
    if full:
        subprocess.run([str(py), "-m", "pip", "install", "-q", str(wheel)], check=True)
    else:
        site = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                              check=True, capture_output=True, text=True).stdout.strip()
        Path(site, "_borrowed_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
        subprocess.run([str(py), "-m", "pip", "install", "-q", "--no-deps", str(wheel)], check=True)
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    for env_id in ("flapgym.envs:flapgym/MonarchHover-v0", "flapgym:flapgym/MonarchHover-v0"):
        r = subprocess.run([str(py), "-c", SCRIPT.format(env_id=env_id, venv=str(venv))], cwd=outside,
                           capture_output=True, text=True, env=env)
        assert r.returncode == 0, (
            f"gymnasium.make({env_id!r}) failed outside the repo:\n{r.stderr[-3000:]}\n"
            "(the 'flapgym:' form needs `import flapgym` to register the ids; Gymnasium >= 1.0 "
            "no longer loads the pyproject `gymnasium.envs` entry point)"
        )
        assert r.stdout.startswith("OK")
