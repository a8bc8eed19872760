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

A speed task (the flight envelope) asks for a flight velocity instead of a fixed
displacement: a flight speed U (m/s) along a path climbing at ``climb_angle`` (degrees
above the horizontal; 0 is level flight), so the velocity is
``U_vec = U (cos gamma, 0, -sin gamma)`` in NED and the displacement per wingbeat is
``x_f = U_vec / f``: it depends on the gait's flapping frequency f, and the periodicity
condition is ``x(T) - x(0) = U_vec T`` with ``T = 1/f``.

>>> t = speed_task(2.0)
>>> t.displacement(10.0)
(0.2, 0.0, 0.0)
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

from flapgym.errors import FlapgymValueError

__all__ = ["TaskSpec", "load_task_spec", "task_names", "flight_velocity", "speed_task"]


def flight_velocity(speed: Any, climb_angle: Any = 0.0, *, names: tuple[str, str] = ("speed", "climb_angle")) -> tuple[float, float, float]:
    """The flight velocity U_vec = U (cos gamma, 0, -sin gamma) (m/s, NED: x forward, z down)
    of a speed task: ``speed`` U >= 0 (m/s) along a path climbing at ``climb_angle`` gamma
    (degrees, in [-90, 90]; 0 level flight). ``names`` are the fields as the caller's user
    typed them (errors name them)."""
    try:
        U = float(speed)
    except (TypeError, ValueError):
        U = float("nan")
    if not (math.isfinite(U) and U >= 0.0) or isinstance(speed, bool):
        raise FlapgymValueError(f"{names[0]} must be a finite speed >= 0 m/s, got {speed!r}")
    try:
        g = float(climb_angle)
    except (TypeError, ValueError):
        g = float("nan")
    if not (math.isfinite(g) and -90.0 <= g <= 90.0) or isinstance(climb_angle, bool):
        raise FlapgymValueError(f"{names[1]} must be an angle in [-90, 90] degrees, got {climb_angle!r}")
    r = math.radians(g)
    return (U * math.cos(r), 0.0, 0.0 - U * math.sin(r))


@dataclass(frozen=True)
class TaskSpec:
    """A flight task's data.

    - ``insect``: shipped insect name or YAML path.
    - ``gait`` / ``gait_fixed_abdomen``: reference gaits (shipped names or paths) for
      ``abdomen=True`` / ``False``.
    - ``x_f``: target displacement per wingbeat (m, NED).
    - ``J_ref`` / ``J_ref_fixed_abdomen``: the reference gait's J (paper), > 0.
    - ``max_episode_steps``: wingbeats per episode (>= 1).
    - ``speed`` / ``climb_angle``: a speed task's flight speed U (m/s, >= 0) and climb
      angle (degrees, [-90, 90]); None (the default) for a fixed-displacement task. A
      speed task's displacement per wingbeat is ``x_f + U_vec / f`` (:meth:`displacement`).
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
    speed: float | None = None
    climb_angle: float = 0.0

    def __post_init__(self) -> None:
        if self.speed is not None:
            flight_velocity(self.speed, self.climb_angle, names=(f"task {self.name}: speed", f"task {self.name}: climb_angle"))
            object.__setattr__(self, "speed", float(self.speed))
            object.__setattr__(self, "climb_angle", float(self.climb_angle))
        elif self.climb_angle != 0.0:
            raise FlapgymValueError(f"task {self.name}: climb_angle needs speed (a speed task), got climb_angle "
                                    f"{self.climb_angle!r} without it")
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

    def velocity(self) -> tuple[float, float, float]:
        """The flight velocity U_vec (m/s, NED) of a speed task; (0, 0, 0) otherwise."""
        return (0.0, 0.0, 0.0) if self.speed is None else flight_velocity(self.speed, self.climb_angle)

    def displacement(self, f: float) -> tuple[float, float, float]:
        """The target displacement per wingbeat (m, NED) of a gait flapping at ``f`` (Hz):
        ``x_f + U_vec / f`` (a fixed-displacement task: ``x_f``)."""
        if self.speed is None:
            return self.x_f
        if not (isinstance(f, (int, float)) and math.isfinite(f) and f > 0):
            raise FlapgymValueError(f"f must be a frequency > 0 Hz, got {f!r}")
        return tuple(a + b / float(f) for a, b in zip(self.x_f, self.velocity()))  # type: ignore[return-value]

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["x_f"] = list(self.x_f)
        if self.speed is None:  # a fixed-displacement task's file has no speed keys
            del d["speed"], d["climb_angle"]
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


def speed_task(speed: float, climb_angle: float = 0.0, insect: str = "monarch") -> TaskSpec:
    """A speed task: fly at ``speed`` U (m/s) along a path climbing at ``climb_angle``
    (degrees). Its reference gaits and J are the envelope sweep's optimum at the nearest
    shipped speed (:mod:`flapgym.baselines.envelope`; the hover gaits for the insects without one)."""
    flight_velocity(speed, climb_angle)
    name = f"{insect}-speed-{float(speed):g}" + (f"-climb-{float(climb_angle):g}" if climb_angle else "")
    ref = _nearest_envelope(insect, float(speed))
    if ref is None:
        base = load_task_spec(f"{insect}-hover")
        gaits = (base.gait, base.gait_fixed_abdomen, base.J_ref, base.J_ref_fixed_abdomen)
    else:
        gaits = ref
    return TaskSpec(name=name, insect=insect, gait=gaits[0], gait_fixed_abdomen=gaits[1], J_ref=gaits[2],
                    J_ref_fixed_abdomen=gaits[3], speed=float(speed), climb_angle=float(climb_angle),
                    description=f"fly at U = {float(speed):g} m/s, climb angle {float(climb_angle):g} deg "
                                f"(x_f = U_vec / f per wingbeat)")


def _nearest_envelope(insect: str, speed: float):
    """(gait, gait_fixed_abdomen, J, J_fixed) of the shipped envelope speed nearest ``speed``, or None."""
    from flapgym.model.envelope import shipped_envelope

    env = shipped_envelope(insect)
    if env is None:
        return None
    return env.nearest(speed)
