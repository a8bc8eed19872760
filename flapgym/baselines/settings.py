"""Settings of a multistart optimizer run, and what a worker needs to rebuild the problem."""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from flapgym._files import short
from flapgym.errors import FlapgymValueError

__all__ = ["OptimizerSettings", "load_settings", "case_name", "ProblemSpec", "FEAS_TOL", "BACKENDS", "FORMULATIONS"]

#: periodicity tolerance of a feasible gait at rel 1e-10 (m and m/s)
FEAS_TOL = 1e-5
BACKENDS = ("process", "ray")
FORMULATIONS = ("full", "reduced")


@dataclass(frozen=True)
class OptimizerSettings:
    """Settings of a multistart run. The defaults are the ones the docs' table uses.

    - ``starts``: local solves (from the best-ranked design points).
    - ``n_design``: Sobol design points screened for the starts (a power of 2 is best).
    - ``n_samples``: objective samples per wingbeat while optimising (the final J is
      always re-evaluated on the reference 1001 samples at rel 1e-10).
    - ``maxiter``: SLSQP iterations per start.
    - ``workers``: parallel local solves (default: the cores this process may run on,
      ``len(os.sched_getaffinity(0))``, not the machine's count).
    - ``budget_s``: wall-clock budget in seconds for the whole run (None: no budget;
      starts not begun when it runs out are skipped, running ones stop at their best
      feasible iterate).
    - ``backend``: ``"process"`` (worker processes) or ``"ray"`` (Ray tasks; optional extra).
    """

    starts: int = 6
    n_design: int = 64
    n_samples: int = 201
    maxiter: int = 200
    workers: int | None = None
    budget_s: float | None = None
    seed: int = 0
    backend: str = "process"
    formulation: str = "full"

    def __post_init__(self) -> None:
        for k in ("starts", "n_design", "n_samples", "maxiter"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise FlapgymValueError(f"{k} must be a positive integer, got {short(v)}")
        if self.n_samples < 3:
            raise FlapgymValueError(f"n_samples must be >= 3, got {self.n_samples}")
        if self.n_design < self.starts:
            object.__setattr__(self, "n_design", int(2 ** math.ceil(math.log2(self.starts))))
        if self.workers is not None and (not isinstance(self.workers, (int, np.integer)) or self.workers < 1):
            raise FlapgymValueError(f"workers must be a positive integer, got {short(self.workers)}")
        if self.budget_s is not None:
            b = self.budget_s
            if isinstance(b, bool) or not isinstance(b, (int, float)) or not math.isfinite(b) or b <= 0:
                raise FlapgymValueError(f"budget_s must be a positive number of seconds, got {short(b)}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise FlapgymValueError(f"seed must be a non-negative integer, got {short(self.seed)}")
        if self.formulation not in FORMULATIONS:
            raise FlapgymValueError(f"formulation must be one of {list(FORMULATIONS)}, got {short(self.formulation)}")
        if self.backend not in BACKENDS:
            raise FlapgymValueError(f"backend must be one of {list(BACKENDS)}, got {short(self.backend)}")

    def resolved_workers(self) -> int:
        return int(self.workers or available_cores())

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    # settings that change which starts are run and what they find (checked on resume)
    def identity(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in ("n_design", "n_samples", "maxiter", "seed", "formulation")}


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity; ``os.cpu_count()`` where that is unknown)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def load_settings(path: str | Path, **overrides: Any) -> OptimizerSettings:
    """Settings from a YAML file (``configs/optimizer/*.yaml``); None overrides are ignored."""
    from flapgym._files import load_mapping_file

    p = Path(path)
    d = load_mapping_file(p, "optimizer config") or {}
    if not isinstance(d, dict):
        raise FlapgymValueError(f"{p}: an optimizer config must be a mapping")
    d = d.get("settings", d)
    if not isinstance(d, dict):
        raise FlapgymValueError(f"{p}: settings must be a mapping")
    d = dict(d)
    known = {f.name for f in dataclasses.fields(OptimizerSettings)}
    unknown = sorted(set(map(str, d)) - known)
    if unknown:
        more = f" and {len(unknown) - 3} more" if len(unknown) > 3 else ""
        raise FlapgymValueError(f"{p}: unknown key(s) {', '.join(short(k) for k in unknown[:3])}{more}; "
                                f"allowed: {', '.join(sorted(known))}")
    from_file = set(d)
    d.update({k: v for k, v in overrides.items() if v is not None})
    try:
        return OptimizerSettings(**d)
    except FlapgymValueError as e:
        key = str(e).split(" ", 1)[0]
        raise FlapgymValueError(f"{p}: {e}" if key in from_file else str(e)) from None


def case_name(insect: str, task: str, abdomen: bool, speed: float | None = None, climb_angle: float = 0.0,
              body: str = "prescribed") -> str:
    """``monarch-hover``, ``monarch-climb-fixed-abdomen``; a speed task ``monarch-cruise-1.25ms``
    (``-climb10deg`` for a climb angle of 10 degrees); the free-thorax trim ``monarch-hover-free``
    (``monarch-hover-free-fixed-abdomen``)."""
    if speed is not None:
        task = f"{task}-{float(speed):g}ms" + (f"-climb{float(climb_angle):g}deg" if climb_angle else "")
    return f"{insect}-{task}" + ("-free" if body == "free" else "") + ("" if abdomen else "-fixed-abdomen")


@dataclass(frozen=True)
class ProblemSpec:
    """What a worker needs to rebuild the problem (picklable)."""

    insect: str
    task: str
    abdomen: bool
    n_samples: int
    options: Any = None  # flapgym.sim.simulate.ModelOptions (None: the paper's model)
    speed: float | None = None  # a speed task's U (m/s)
    climb_angle: float = 0.0  # a speed task's climb angle (degrees)

    @property
    def body(self) -> str:
        """The thorax model: ``"free"`` builds the free-thorax trim (:mod:`flapgym.baselines.free_problem`)."""
        return getattr(self.options, "body", "prescribed")

    def build(self):
        from flapgym.baselines.problem import Problem

        kw = {} if self.speed is None else {"speed": self.speed, "climb_angle": self.climb_angle}
        if self.body == "free":
            from flapgym.baselines.free_problem import FreeProblem

            return FreeProblem(self.insect, self.task, self.abdomen, n_samples=self.n_samples, options=self.options, **kw)
        return Problem(self.insect, self.task, self.abdomen, n_samples=self.n_samples, options=self.options, **kw)
