"""Settings of a multistart optimizer run, and what a worker needs to rebuild the problem."""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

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
    - ``workers``: parallel local solves (default: the machine's cores).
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
                raise FlapgymValueError(f"{k} must be a positive integer, got {v!r}")
        if self.n_samples < 3:
            raise FlapgymValueError(f"n_samples must be >= 3, got {self.n_samples}")
        if self.n_design < self.starts:
            object.__setattr__(self, "n_design", int(2 ** math.ceil(math.log2(self.starts))))
        if self.workers is not None and (not isinstance(self.workers, (int, np.integer)) or self.workers < 1):
            raise FlapgymValueError(f"workers must be a positive integer, got {self.workers!r}")
        if self.budget_s is not None:
            b = self.budget_s
            if isinstance(b, bool) or not isinstance(b, (int, float)) or not math.isfinite(b) or b <= 0:
                raise FlapgymValueError(f"budget_s must be a positive number of seconds, got {b!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise FlapgymValueError(f"seed must be a non-negative integer, got {self.seed!r}")
        if self.formulation not in FORMULATIONS:
            raise FlapgymValueError(f"formulation must be one of {list(FORMULATIONS)}, got {self.formulation!r}")
        if self.backend not in BACKENDS:
            raise FlapgymValueError(f"backend must be one of {list(BACKENDS)}, got {self.backend!r}")

    def resolved_workers(self) -> int:
        return int(self.workers or os.cpu_count() or 1)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    # settings that change which starts are run and what they find (checked on resume)
    def identity(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in ("n_design", "n_samples", "maxiter", "seed", "formulation")}


def load_settings(path: str | Path, **overrides: Any) -> OptimizerSettings:
    """Settings from a YAML file (``configs/optimizer/*.yaml``); None overrides are ignored."""
    import yaml

    p = Path(path)
    if not p.exists():
        raise FlapgymValueError(f"optimizer config {str(p)!r} does not exist")
    d = yaml.safe_load(p.read_text()) or {}
    if not isinstance(d, dict):
        raise FlapgymValueError(f"{p}: an optimizer config must be a mapping")
    d = dict(d.get("settings", d))
    known = {f.name for f in dataclasses.fields(OptimizerSettings)}
    unknown = sorted(set(d) - known)
    if unknown:
        raise FlapgymValueError(f"{p}: unknown key(s) {unknown}; allowed: {sorted(known)}")
    d.update({k: v for k, v in overrides.items() if v is not None})
    return OptimizerSettings(**d)


def case_name(insect: str, task: str, abdomen: bool) -> str:
    return f"{insect}-{task}" + ("" if abdomen else "-fixed-abdomen")


@dataclass(frozen=True)
class ProblemSpec:
    """What a worker needs to rebuild the problem (picklable)."""

    insect: str
    task: str
    abdomen: bool
    n_samples: int
    options: Any = None  # flapgym.sim.simulate.ModelOptions (None: the paper's model)

    def build(self):
        from flapgym.baselines.problem import Problem

        return Problem(self.insect, self.task, self.abdomen, n_samples=self.n_samples, options=self.options)
