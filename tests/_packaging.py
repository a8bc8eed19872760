"""Helpers of the packaging tests: build flapgym's wheel, make a venv that installs it.

A venv "borrows" the dependencies (numpy, numba, gymnasium, torch, ...) of the running
interpreter through a ``.pth`` line, so no network is needed for them; flapgym itself comes
only from the wheel. Packages installed into the venv itself come first on its path.
:func:`borrow_only` borrows just the distributions a set of requirements needs (their
closure over the running interpreter's installed ones): what ``pip install "flapgym[rl]"``
would bring, and nothing else.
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


def wheel_requirements(wheel: Path, extras: tuple[str, ...] = ()) -> list[str]:
    """The wheel's ``Requires-Dist`` lines for the core and ``extras`` (markers evaluated here)."""
    import zipfile

    from packaging.requirements import Requirement

    with zipfile.ZipFile(wheel) as z:
        meta = z.read(next(n for n in z.namelist() if n.endswith(".dist-info/METADATA"))).decode()
    out = []
    for line in meta.splitlines():
        if line.startswith("Requires-Dist:"):
            r = Requirement(line.split(":", 1)[1].strip())
            if r.marker is None or any(r.marker.evaluate({"extra": e}) for e in ("", *extras)):
                out.append(f"{r.name}{'[' + ','.join(sorted(r.extras)) + ']' if r.extras else ''}")
    return out


def requirement_closure(requirements: list[str]) -> set[str]:
    """The installed distributions (names) that ``requirements`` need, transitively, with their
    extras' requirements; raises if one is not installed in the running interpreter."""
    from importlib import metadata

    from packaging.requirements import Requirement
    from packaging.utils import canonicalize_name

    seen: set[tuple[str, frozenset]] = set()
    names: set[str] = set()
    todo = [Requirement(r) for r in requirements]
    while todo:
        req = todo.pop()
        key = (canonicalize_name(req.name), frozenset(req.extras))
        if key in seen:
            continue
        seen.add(key)
        dist = metadata.distribution(req.name)  # PackageNotFoundError: the closure is not installed here
        names.add(dist.metadata["Name"])
        for line in dist.requires or []:
            r = Requirement(line)
            if r.marker is None or any(r.marker.evaluate({"extra": e}) for e in ("", *req.extras)):
                todo.append(r)
    return names


def borrow_only(py: Path, requirements: list[str], folder: Path) -> set[str]:
    """Let the venv of ``py`` import exactly the running interpreter's distributions that
    ``requirements`` need (:func:`requirement_closure`): their top-level files are symlinked
    into ``folder``, which a ``.pth`` of the venv adds to its path. Returns their names."""
    from importlib import metadata

    names = requirement_closure(requirements)
    folder.mkdir(parents=True)
    for name in names:
        dist = metadata.distribution(name)
        for top in {f.parts[0] for f in dist.files or [] if f.parts and f.parts[0] != ".."}:
            src, dst = Path(dist.locate_file(top)), folder / top
            if src.exists() and not dst.exists() and not top.endswith(".pth"):
                dst.symlink_to(src)
    site = run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip()
    Path(site, "_borrowed_deps.pth").write_text(f"{folder}\n")
    return names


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
