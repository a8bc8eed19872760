"""The built wheel, installed in a new venv, used from outside the repo as a pip user would.

    python -m pytest -m slow tests/envs/test_wheel_install.py

The wheel is built with the lowest setuptools that pyproject allows (and a build with the
version below it must fail: the floor is neither too low nor arbitrary). The venv borrows the
dependencies of the running interpreter (tests/_packaging.py), so only setuptools is fetched;
flapgym comes only from the wheel (each script checks ``flapgym.__file__``).
"""

from __future__ import annotations

import sys
import zipfile
from pathlib import Path

import pytest

from _packaging import (ROOT, borrow_only, build_wheel, clean_env, make_venv, run, setuptools_floor,
                        skip_without_rl_zoo3, wheel_requirements)

pytestmark = pytest.mark.slow

SCRIPT = r"""
import sys, numpy as np, gymnasium
env = gymnasium.make("{env_id}")
obs, info = env.reset(seed=0)
obs, r, term, trunc, info = env.step(env.action_space.sample())
import flapgym
assert "{venv}" in flapgym.__file__, flapgym.__file__
from flapgym.sim import _aot
assert _aot.status().startswith("in use"), _aot.status()
assert np.isfinite(obs).all() and np.isfinite(r)
print("OK", flapgym.__file__, float(info["J"]))
"""


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    wheel = build_wheel(tmp, f"setuptools~={setuptools_floor()}.0")
    py = make_venv(tmp / "venv")
    run([py, "-m", "pip", "install", "-q", "--no-deps", "--ignore-installed", wheel])
    outside = tmp / "elsewhere"
    outside.mkdir()
    return wheel, py, tmp / "venv", outside


def test_rl_extra_alone_trains_the_default(installed, tmp_path):
    """``pip install "flapgym[rl]"`` brings everything train.py's default (ARS, sb3-contrib) needs:
    a venv with the wheel and only the distributions of the core and the ``rl`` extra (borrowed
    from this interpreter, their closure and nothing more: no rl-zoo3, which also brings
    sb3-contrib) starts the default training from outside the repo and writes a checkpoint."""
    wheel = installed[0]
    py = make_venv(tmp_path / "venv", borrow=False)
    run([py, "-m", "pip", "install", "-q", "--no-deps", wheel])
    names = borrow_only(py, wheel_requirements(wheel, ("rl",)), tmp_path / "rl-deps")
    assert "sb3_contrib" in {n.replace("-", "_").lower() for n in names}
    code = ("import importlib.util as u, flapgym; assert {venv!r} in flapgym.__file__; "
            "assert u.find_spec('sb3_contrib') and not u.find_spec('rl_zoo3'); print('OK')")
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    assert run([py, "-c", code.format(venv=str(tmp_path / "venv"))], cwd=outside, env=clean_env()).stdout.startswith("OK")
    out = outside / "run"
    # one ARS iteration: 16 candidates x 100 wingbeats
    r = run([py, ROOT / "agents" / "train.py", "--env", "flapgym/MonarchHover-v0", "--timesteps", "1600",
             "--out", out, "--quiet"], cwd=outside, env=clean_env(), timeout=1800)
    assert sorted(p.name for p in (out / "checkpoints").glob("model_*_steps.zip")), r.stdout[-2000:]
    assert (out / "config.yml").read_text().startswith("env_id: flapgym/MonarchHover-v0\nalgo: ars\n")
    assert r.stdout.strip().splitlines()[-1].startswith("best model: J "), r.stdout[-2000:]


def test_setuptools_below_the_floor_fails(tmp_path):
    below = int(setuptools_floor()) - 1
    with pytest.raises(AssertionError, match="license"):
        build_wheel(tmp_path, f"setuptools~={below}.0")


def test_wheel_contents(installed):
    wheel = installed[0]
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {"flapgym-gymnasium.pth", "_flapgym_hook.py"} <= names
    shipped = {n.rsplit("/", 1)[1] for n in names if n.startswith("flapgym/data/agents/")}
    assert shipped == {p.name for p in (ROOT / "configs" / "agents").glob("*.yml")}
    assert not any(n.endswith((".nbi", ".nbc")) for n in names)
    # the simulator's kernels, compiled ahead of time by the build (flapgym/sim/_aot_build.py)
    assert any(n.startswith("flapgym/sim/_kernels_aot.") and n.endswith((".so", ".pyd")) for n in names)


@pytest.mark.parametrize("env_id", ["flapgym/MonarchHover-v0", "flapgym:flapgym/MonarchHover-v0",
                                    "flapgym.envs:flapgym/MonarchHover-v0"])
def test_make_outside_the_repo(installed, env_id):
    _, py, venv, outside = installed
    r = run([py, "-c", SCRIPT.format(env_id=env_id, venv=venv)], cwd=outside, env=clean_env())
    assert r.stdout.startswith("OK")


def test_plain_id_in_fresh_workers(installed):
    _, py, _, outside = installed
    modes = ["sb3-forkserver", "sb3-spawn", "async-spawn", "async-forkserver"]
    r = run([py, ROOT / "tests" / "envs" / "workers_script.py", *modes], cwd=outside, env=clean_env(), timeout=1800)
    assert r.stdout.split("\n")[:-1] == [f"OK {m}" for m in modes]


def test_rl_zoo3_trains_with_the_shipped_config(installed):
    skip_without_rl_zoo3()
    _, py, venv, outside = installed
    flapgym_cli = venv / "bin" / "flapgym"
    conf = run([flapgym_cli, "agents-config", "--algo", "sac"], cwd=outside, env=clean_env()).stdout.strip()
    assert conf.startswith(str(venv)) and conf.endswith("flapgym/data/agents/sac.yml"), conf
    logs = outside / "zoo"
    run([py, "-m", "rl_zoo3.train", "--algo", "sac", "--env", "flapgym/MonarchHover-v0", "--gym-packages", "flapgym",
         "--conf-file", conf, "-n", "300", "--log-folder", logs, "--eval-freq", "-1", "--seed", "0",
         "-params", "learning_starts:100"], cwd=outside, env=clean_env(), timeout=1800)
    # rl-zoo3 saves the final model as <log folder>/sac/<env name>_<run>/<env name>.zip
    models = [p for p in logs.glob("sac/*/*.zip") if "MonarchHover-v0" in p.name]
    assert len(models) == 1, sorted(str(p.relative_to(logs)) for p in logs.rglob("*"))
