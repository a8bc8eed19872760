"""Task data has one home (flapgym/data/tasks); configs/tasks are its user-facing copies."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from flapgym import paper
from flapgym.errors import FlapgymValueError
from flapgym.model.task import TaskSpec, load_task_spec, task_names

ROOT = Path(__file__).resolve().parents[2]


def test_shipped_tasks_equal_their_config_copies():
    files = sorted((ROOT / "configs" / "tasks").glob("*.yaml"))
    assert [f.stem for f in files] == list(task_names())
    for f in files:
        assert load_task_spec(f) == load_task_spec(f.stem)
        assert yaml.safe_load(f.read_text()) == load_task_spec(f.stem).to_dict()


def test_reference_J_are_the_papers():
    for name in task_names():
        t = load_task_spec(name)
        assert t.J_ref == paper.J[t.gait]
        assert t.J_ref_fixed_abdomen == paper.J.get(t.gait_fixed_abdomen, t.J_ref)
    assert load_task_spec("monarch-climb").x_f == (0.1654, 0.0, -0.0626)  # paper Table 1


def test_optimizer_targets_come_from_the_task_specs():
    from flapgym.baselines.problem import TASKS

    assert TASKS["climb"] == load_task_spec("monarch-climb").x_f
    assert TASKS["hover"] == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("d, match", [
    (dict(name="t", insect="monarch", gait="monarch-hover", gait_fixed_abdomen="x", x_f=[0, 0]), "x_f must have 3"),
    (dict(name="t", insect="monarch", gait="monarch-hover", gait_fixed_abdomen="x", J_ref=0), "J_ref must be"),
    (dict(name="t", insect="monarch", gait="monarch-hover", gait_fixed_abdomen="x", max_episode_steps=0),
     "max_episode_steps must be"),
    (dict(name="t", insect="monarch", gait="monarch-hover", gait_fixed_abdomen="x", wind=1), "unknown task key"),
    (dict(name="t", insect="monarch"), "missing task key"),
])
def test_bad_task_data_names_the_field(d, match):
    with pytest.raises(FlapgymValueError, match=match):
        load_task_spec(d)


def test_task_file_and_unknown_name(tmp_path):
    d = load_task_spec("monarch-hover").to_dict() | {"name": "mine", "x_f": [0.01, 0.0, 0.0]}
    p = tmp_path / "mine.yaml"
    p.write_text(yaml.safe_dump(d))
    assert load_task_spec(p) == TaskSpec(**(d | {"x_f": (0.01, 0.0, 0.0)}))
    with pytest.raises(FlapgymValueError, match="unknown task 'nope'"):
        load_task_spec("nope")
