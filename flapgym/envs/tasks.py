"""Tasks: what a flight is asked to do (target path, reference gait, reward scale).

A :class:`Task` is data. It names the insect, the target displacement per wingbeat
x_f (hover: 0; forward climbing: [0.1654, 0, -0.0626] m), the reference gait whose
initial velocity v0 starts every episode (plus reset noise) and whose parameters
fill the ones the agent does not set, and the objective J of that gait (paper
Table 1 / Table 3), which scales the energy and torque rewards so that they are
O(1). The reward, the reset distribution and the termination that act on a task
live in :mod:`flapgym.envs.engine`; the shipped tasks are mirrored in
``configs/tasks/*.yaml`` (a test keeps the two equal).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from flapgym.errors import FlapgymValueError

__all__ = ["Task", "TASKS", "load_task"]


@dataclass(frozen=True)
class Task:
    """A flight task.

    - ``insect``: shipped insect name or YAML path.
    - ``gait`` / ``gait_fixed_abdomen``: reference gaits (shipped names) for
      ``abdomen=True`` / ``False``.
    - ``x_f``: target displacement per wingbeat (m, NED).
    - ``J_ref`` / ``J_ref_fixed_abdomen``: the reference gait's J (paper), the unit of
      the energy and torque costs.
    - ``max_episode_steps``: wingbeats per episode (registry truncation).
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
        if len(self.x_f) != 3:
            raise FlapgymValueError(f"task {self.name}: x_f must have 3 entries (m), got {self.x_f!r}")
        object.__setattr__(self, "x_f", tuple(float(v) for v in self.x_f))
        for k in ("J_ref", "J_ref_fixed_abdomen"):
            if not float(getattr(self, k)) > 0:
                raise FlapgymValueError(f"task {self.name}: {k} must be > 0, got {getattr(self, k)!r}")
        if int(self.max_episode_steps) < 1:
            raise FlapgymValueError(f"task {self.name}: max_episode_steps must be >= 1")

    def reference_gait(self, abdomen: bool = True) -> str:
        return self.gait if abdomen else self.gait_fixed_abdomen

    def J_scale(self, abdomen: bool = True) -> float:
        return float(self.J_ref if abdomen else self.J_ref_fixed_abdomen)

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["x_f"] = list(self.x_f)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], source: str = "task") -> "Task":
        fields = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - fields)
        if unknown:
            raise FlapgymValueError(f"{source}: unknown task key(s) {unknown}; allowed: {sorted(fields)}")
        try:
            return cls(**d)
        except TypeError as e:
            raise FlapgymValueError(f"{source}: {e}") from None


TASKS: dict[str, Task] = {
    t.name: t
    for t in (
        Task("monarch-hover", "monarch", "monarch-hover", "monarch-hover-fixed-abdomen",
             J_ref=0.0298, J_ref_fixed_abdomen=0.0313,
             description="Monarch hover (paper Table 1): stay at the start position."),
        Task("monarch-climb", "monarch", "monarch-climb", "monarch-climb-fixed-abdomen",
             x_f=(0.1654, 0.0, -0.0626), J_ref=0.5870, J_ref_fixed_abdomen=0.5899,
             description="Monarch forward climbing (paper Table 1): advance x_f = [0.1654, 0, -0.0626] m per wingbeat."),
        Task("hawkmoth-hover", "hawkmoth", "hawkmoth-hover", "hawkmoth-hover",
             J_ref=0.1282, J_ref_fixed_abdomen=0.1282, description="Hawkmoth hover (paper Table 3)."),
        Task("bumblebee-hover", "bumblebee", "bumblebee-hover", "bumblebee-hover",
             J_ref=9.436e-4, J_ref_fixed_abdomen=9.436e-4, description="Bumblebee hover (paper Table 3)."),
        Task("fruitfly-hover", "fruitfly", "fruitfly-hover", "fruitfly-hover",
             J_ref=1.018e-6, J_ref_fixed_abdomen=1.018e-6, description="Fruit fly hover (paper Table 3)."),
    )
}


def load_task(task: "Task | str | Path | Mapping[str, Any]") -> Task:
    """A :class:`Task` from an object, a shipped name (``TASKS``), a mapping or a YAML file."""
    if isinstance(task, Task):
        return task
    if isinstance(task, Mapping):
        return Task.from_dict(task)
    s = str(task)
    if s in TASKS:
        return TASKS[s]
    p = Path(s)
    if p.suffix in (".yaml", ".yml") and p.exists():
        from flapgym._files import load_mapping_file

        d = load_mapping_file(p, "task")
        if not isinstance(d, Mapping):
            raise FlapgymValueError(f"{p}: a task file must hold a mapping")
        return Task.from_dict(d, source=str(p))
    raise FlapgymValueError(f"unknown task {s!r}: valid names are {sorted(TASKS)}, or give a task YAML file")
