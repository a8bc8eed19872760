"""Registration: string entry points, cheap ``import flapgym``, the Gymnasium hook that makes
the plain id work in fresh worker processes, configs mirror the task table and package data."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

from flapgym.envs import ENV_IDS, register_envs
from flapgym.envs.tasks import TASKS, Task, load_task

ROOT = Path(__file__).resolve().parents[2]


def test_string_entry_points_and_idempotent():
    register_envs()
    register_envs()
    for env_id in ENV_IDS:
        spec = gym.spec(env_id)
        assert isinstance(spec.entry_point, str) and isinstance(spec.vector_entry_point, str)


def test_import_is_cheap():
    code = "import sys, flapgym; assert 'gymnasium' not in sys.modules and 'numba' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)
    code = ("import sys, flapgym.envs, gymnasium as gym; assert 'numba' not in sys.modules; "
            "assert 'flapgym/MonarchHover-v0' in gym.registry")
    subprocess.run([sys.executable, "-c", code], check=True)


def _hook_pth() -> tuple[str, str]:
    """(file name, line) of the .pth that setup.py ships, read from setup.py without running it."""
    tree = ast.parse((ROOT / "setup.py").read_text())
    vals = {t.id: n.value.value for n in tree.body if isinstance(n, ast.Assign)
            for t in n.targets if isinstance(t, ast.Name) and isinstance(n.value, ast.Constant)}
    return vals["PTH_NAME"], vals["PTH_LINE"]


def _env_with_hook(tmp_path: Path, *, hook: bool = True) -> dict[str, str]:
    """Environment whose interpreters (and their spawn/forkserver children) process the shipped
    .pth line at start, as a pip-installed flapgym does, with this source tree first on the path."""
    name, line = _hook_pth()
    site_dir = tmp_path / "site"
    site_dir.mkdir(exist_ok=True)
    (site_dir / name).write_text(line)
    (tmp_path / "sitecustomize.py").write_text(f"import site\nsite.addsitedir({str(site_dir)!r})\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), str(ROOT)]))
    if not hook:
        env["FLAPGYM_NO_GYMNASIUM_HOOK"] = "1"
    return env


def test_hook_is_cheap_and_registers_on_gymnasium_import(tmp_path):
    env = _env_with_hook(tmp_path)
    code = ("import sys; assert '_flapgym_hook' in sys.modules, 'the .pth did not run'; "
            "heavy = {'gymnasium', 'numpy', 'flapgym', 'yaml'} & set(sys.modules); assert not heavy, heavy; "
            "import gymnasium as gym; assert 'flapgym/MonarchHover-v0' in gym.registry; "
            "assert 'numba' not in sys.modules; "
            "assert 'exec_module' not in vars(gym.__spec__.loader), 'loader patch left behind'; "
            "assert not any(type(f).__name__ == '_GymnasiumFinder' for f in sys.meta_path)")
    subprocess.run([sys.executable, "-c", code], check=True, env=env, cwd=tmp_path)
    # without the .pth (a source tree on PYTHONPATH): `import flapgym` before gymnasium also works
    code = ("import flapgym, sys; assert 'gymnasium' not in sys.modules; import gymnasium as gym; "
            "assert 'flapgym/MonarchHover-v0' in gym.registry")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=tmp_path,
                   env=dict(os.environ, PYTHONPATH=str(ROOT)))


def test_plain_id_in_fresh_worker_processes(tmp_path):
    """SB3's SubprocVecEnv (forkserver, spawn) and Gymnasium's AsyncVectorEnv / make_vec(async)
    with the plain id, from a script that imports flapgym only inside a function."""
    script = str(ROOT / "tests" / "envs" / "workers_script.py")
    modes = ["sb3-forkserver", "sb3-spawn", "async-spawn", "async-forkserver"]
    r = subprocess.run([sys.executable, script, *modes], env=_env_with_hook(tmp_path), cwd=tmp_path,
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.split("\n")[:-1] == [f"OK {m}" for m in modes], r.stdout
    # the control: without the hook the spawned workers do not know the id
    r = subprocess.run([sys.executable, script, "async-spawn"], env=_env_with_hook(tmp_path, hook=False),
                       cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert r.returncode != 0 and "NamespaceNotFound" in r.stderr, r.stderr[-3000:]


def test_make_with_module_prefix():
    env = gym.make("flapgym.envs:flapgym/MonarchHover-v0")
    env.reset(seed=0)
    code = ("import gymnasium as gym; env = gym.make('flapgym:flapgym/MonarchHover-v0'); "
            "env.reset(seed=0); env.step(env.action_space.sample())")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_task_configs_mirror_task_table():
    files = sorted((ROOT / "configs" / "tasks").glob("*.yaml"))
    assert {f.stem for f in files} == set(TASKS)
    for f in files:
        assert load_task(f) == TASKS[f.stem]
        assert yaml.safe_load(f.read_text()) == TASKS[f.stem].to_dict()


def test_custom_task_from_yaml(tmp_path):
    d = TASKS["monarch-hover"].to_dict()
    d.update(name="monarch-drift", x_f=[0.01, 0.0, 0.0])
    p = tmp_path / "drift.yaml"
    p.write_text(yaml.safe_dump(d))
    env = gym.make("flapgym/MonarchHover-v0", task=str(p))
    assert env.unwrapped.task.x_f == (0.01, 0.0, 0.0)
    env.reset(seed=0)
    obs, *_ = env.step(np.zeros(18, np.float32))
    assert np.isfinite(obs).all()
    with pytest.raises(ValueError, match="unknown task key"):
        Task.from_dict({**d, "bogus": 1})


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="unknown argument"):
        gym.make("flapgym/MonarchHover-v0", rewrd_energy=1.0)
    with pytest.raises(ValueError, match="energy_weight"):
        gym.make("flapgym/MonarchHover-v0", energy_weight=-1.0)
    with pytest.raises(ValueError, match="body_rate_frame"):
        gym.make("flapgym/MonarchHover-v0", body_rate_frame="wrong")


def test_agent_configs_mirror_package_data():
    """configs/agents/ (the user-facing copy) and flapgym/data/agents/ (what the wheel ships)
    hold the same files, byte for byte."""
    user = {f.name: f.read_bytes() for f in (ROOT / "configs" / "agents").glob("*.yml")}
    shipped = {f.name: f.read_bytes() for f in (ROOT / "flapgym" / "data" / "agents").glob("*.yml")}
    assert user and set(user) == set(shipped), (sorted(user), sorted(shipped))
    differ = [n for n in user if user[n] != shipped[n]]
    assert not differ, f"{differ} differ: cp configs/agents/*.yml flapgym/data/agents/"
