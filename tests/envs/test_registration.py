"""Registration: string entry points, cheap ``import flapgym``, configs mirror the task table."""

from __future__ import annotations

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
