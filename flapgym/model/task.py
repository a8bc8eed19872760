"""Task data: what a flight is asked to do, in one place for the environments and the optimizer.

A :class:`TaskSpec` names the insect, the reference gaits (with and without abdomen
undulation), the target displacement per wingbeat x_f (hover: 0; the monarch's
forward climbing: [0.1654, 0, -0.0626] m, paper Table 1), the reference gaits'
objective J (paper Tables 1 and 3), which the environments use as the unit of their
energy and torque costs, and the episode length. The shipped specs are
``flapgym/data/tasks/*.yaml``; ``configs/tasks/*.yaml`` are user-facing copies.

>>> from flapgym.model.task import load_task_spec
>>> load_task_spec("monarch-climb").x_f
(0.1654, 0.0, -0.0626)
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

from flapgym.errors import FlapgymValueError

__all__ = ["TaskSpec", "load_task_spec", "task_names"]


@dataclass(frozen=True)
class TaskSpec:
    """A flight task's data.

    - ``insect``: shipped insect name or YAML path.
    - ``gait`` / ``gait_fixed_abdomen``: reference gaits (shipped names or paths) for
      ``abdomen=True`` / ``False``.
    - ``x_f``: target displacement per wingbeat (m, NED).
    - ``J_ref`` / ``J_ref_fixed_abdomen``: the reference gait's J (paper), > 0.
    - ``max_episode_steps``: wingbeats per episode (>= 1).
    """

    name: str
    insect: str
    gait: str
    gait_fixed_abdomen: str
    x_f: tuple[float, float, float] = (0.0, 0.0, 0.0)
    J_ref: float = 1.0
    J_ref_fixed_abdomen: float = 1.0
    max_episode_steps: int = 100
    description: str = ""

    def __post_init__(self) -> None:
        try:
            x_f = tuple(float(v) for v in self.x_f)
        except (TypeError, ValueError):
            x_f = ()
        if len(x_f) != 3:
            raise FlapgymValueError(f"task {self.name}: x_f must have 3 entries (m), got {self.x_f!r}")
        object.__setattr__(self, "x_f", x_f)
        for k in ("J_ref", "J_ref_fixed_abdomen"):
            v = getattr(self, k)
            if not (isinstance(v, (int, float)) and float(v) > 0):
                raise FlapgymValueError(f"task {self.name}: {k} must be a number > 0, got {v!r}")
        if not (isinstance(self.max_episode_steps, int) and self.max_episode_steps >= 1):
            raise FlapgymValueError(f"task {self.name}: max_episode_steps must be an integer >= 1, "
                                    f"got {self.max_episode_steps!r}")

    def reference_gait(self, abdomen: bool = True) -> str:
        """The reference gait for ``abdomen`` (undulating) or a fixed abdomen."""
        return self.gait if abdomen else self.gait_fixed_abdomen

    def J_scale(self, abdomen: bool = True) -> float:
        """The reference J for ``abdomen``."""
        return float(self.J_ref if abdomen else self.J_ref_fixed_abdomen)

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["x_f"] = list(self.x_f)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], source: str = "task") -> "TaskSpec":
        fields = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - fields)
        if unknown:
            raise FlapgymValueError(f"{source}: unknown task key(s) {unknown}; allowed: {sorted(fields)}")
        missing = sorted({"name", "insect", "gait", "gait_fixed_abdomen"} - set(d))
        if missing:
            raise FlapgymValueError(f"{source}: missing task key(s) {missing}")
        return cls(**d)


def _data_dir():
    return resources.files("flapgym") / "data" / "tasks"


@functools.lru_cache(maxsize=None)
def task_names() -> tuple[str, ...]:
    """Names of the shipped tasks."""
    return tuple(sorted(p.name[:-5] for p in _data_dir().iterdir() if p.name.endswith(".yaml")))


def _read(text: str, source: str) -> TaskSpec:
    from flapgym._files import parse_yaml

    d = parse_yaml(text, source)
    if not isinstance(d, Mapping):
        raise FlapgymValueError(f"{source}: a task file must hold a mapping")
    return TaskSpec.from_dict(d, source=source)


@functools.lru_cache(maxsize=None)
def _shipped(name: str) -> TaskSpec:
    return _read((_data_dir() / f"{name}.yaml").read_text(), f"task {name}")


def load_task_spec(task: "TaskSpec | str | Path | Mapping[str, Any]") -> TaskSpec:
    """A :class:`TaskSpec` from an object, a shipped name, a mapping or a YAML file."""
    if isinstance(task, TaskSpec):
        return task
    if isinstance(task, Mapping):
        return TaskSpec.from_dict(task)
    s = str(task)
    if s in task_names():
        return _shipped(s)
    p = Path(s)
    if p.suffix in (".yaml", ".yml") and p.exists():
        from flapgym._files import read_text

        return _read(read_text(p, "task"), str(p))
    raise FlapgymValueError(f"unknown task {s!r}: valid names are {list(task_names())}, or give a task YAML file")
