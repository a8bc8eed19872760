"""Helpers of the packaging tests: build flapgym's wheel, make a venv that installs it.

A venv "borrows" the dependencies (numpy, numba, gymnasium, torch, ...) of the running
interpreter through a ``.pth`` line, so no network is needed for them; flapgym itself comes
only from the wheel. Packages installed into the venv itself come first on its path.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    kw.setdefault("capture_output", True)
    kw.setdefault("text", True)
    r = subprocess.run([str(c) for c in cmd], **kw)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))} failed:\n{r.stdout[-2000:]}\n{r.stderr[-4000:]}"
    return r


def clean_env(**extra: str) -> dict[str, str]:
    """The environment without this source tree on the path (the venv's flapgym must be used)."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env.update(extra)
    return env


def copy_source(dst: Path) -> Path:
    """The files a build needs (no caches), as a clean clone would have them."""
    dst.mkdir(parents=True)
    for name in ("pyproject.toml", "setup.py", "README.md", "LICENSE", "_flapgym_hook.py"):
        shutil.copy(ROOT / name, dst / name)
    shutil.copytree(ROOT / "flapgym", dst / "flapgym",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc", "*.pyc", "_kernels_aot.*"))
    return dst


def setuptools_floor() -> str:
    """The lowest setuptools version pyproject's build-system allows (e.g. "77")."""
    text = (ROOT / "pyproject.toml").read_text()
    m = re.search(r'requires\s*=\s*\[[^\]]*"setuptools>=([0-9.]+)"', text)
    assert m, "build-system requires has no setuptools>= floor"
    return m.group(1)


def make_venv(path: Path, *, borrow: bool = True) -> Path:
    """A new venv; its python path."""
    run([sys.executable, "-m", "venv", path])
    py = path / "bin" / "python"
    if borrow:
        site = run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip()
        Path(site, "_borrowed_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return py


def build_wheel(tmp: Path, setuptools_spec: str, env: dict[str, str] | None = None) -> Path:
    """Build the wheel with exactly ``setuptools_spec`` (e.g. "setuptools~=77.0") in a venv of its own
    (which borrows numba and the rest for the ahead-of-time kernels; its own setuptools comes first);
    ``env`` is the build's environment (default: this process's)."""
    src = copy_source(tmp / "src")
    py = make_venv(tmp / "build-venv")
    run([py, "-m", "pip", "install", "-q", setuptools_spec])
    run([py, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", tmp / "dist", src], cwd=tmp,
        env=env)
    wheels = list((tmp / "dist").glob("flapgym-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


def skip_without_rl_zoo3() -> None:
    """Skip the calling test when rl-zoo3 is not installed, without importing it: importing
    rl_zoo3 patches gymnasium's TimeLimit for the rest of the process (rl_zoo3.gym_patches adds
    info["TimeLimit.truncated"]), which broke tests/envs/test_vector_sync.py when xdist ran it
    later in the same worker. The tests run rl-zoo3 in subprocesses only."""
    import pytest

    if importlib.util.find_spec("rl_zoo3") is None:
        pytest.skip("rl_zoo3 is not installed")
