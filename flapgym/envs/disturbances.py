"""Per-episode disturbances a task applies through its episode and step hooks.

A :class:`Disturbance` has three hooks, all vectorised over the rows (flights) of a step,
each row with its own random generator:

- ``initialize_episode(engine, rows, rngs)``: draw this episode's disturbance (called by
  :meth:`flapgym.envs.task.Task.initialize_episode` after the start state is drawn);
- ``before_step(engine, rows, rngs, wind)``: before a wingbeat is flown; returns the wind
  (n, 3) m/s NED for this wingbeat (``wind`` is the sum of the disturbances before it) and
  may change the state it starts from (``engine.v[rows]``, a velocity kick);
- ``after_step(engine, rows, data)``: after the wingbeat, with its :class:`StepData`.

A task lists its disturbances in :meth:`~flapgym.envs.task.Task.make_disturbances`; the
engine keeps their per-row state sized to its number of flights (``bind``). The shipped one is
:class:`Wind` (constant wind plus AR(1) gusts, the ``wind``, ``gust_std`` and
``gust_correlation`` options of every flight task).
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

__all__ = ["Disturbance", "Wind"]


class Disturbance:
    """Base class: does nothing. ``sets_wind`` says whether ``before_step`` can return a
    non-zero wind (then the wingbeat is flown in the air frame and converted back)."""

    sets_wind = False

    def bind(self, num: int) -> None:
        """Allocate per-row state for ``num`` flights."""

    def initialize_episode(self, engine: Any, rows: np.ndarray, rngs: Sequence[np.random.Generator]) -> None:
        pass

    def before_step(self, engine: Any, rows: np.ndarray, rngs: Sequence[np.random.Generator] | None,
                    wind: np.ndarray) -> np.ndarray:
        return wind

    def after_step(self, engine: Any, rows: np.ndarray, data: Any) -> None:
        pass

    def current_wind(self, rows: np.ndarray) -> np.ndarray:
        """The wind this disturbance adds now (for the reset info), (n, 3)."""
        return np.zeros((np.size(rows), 3))


class Wind(Disturbance):
    """Constant wind ``mean`` (m/s, NED) plus gusts: per wingbeat an AR(1) process
    g_{k+1} = rho g_k + sqrt(1 - rho^2) std xi, xi ~ N(0, 1) per component, started from its
    stationary distribution at reset (so the gust's standard deviation is ``std`` at every
    wingbeat and its correlation between wingbeats k apart is rho^k)."""

    sets_wind = True

    def __init__(self, mean: Sequence[float], std: Sequence[float], correlation: float):
        self.mean = np.asarray(mean, dtype=float)
        self.std = np.asarray(std, dtype=float)
        self.correlation = float(correlation)
        self.gusty = bool(np.any(self.std != 0))
        self.gust = np.zeros((1, 3))

    def bind(self, num: int) -> None:
        self.gust = np.zeros((num, 3))

    def initialize_episode(self, engine, rows, rngs) -> None:
        for i, rng in zip(rows, rngs):
            self.gust[i] = self.std * rng.standard_normal(3) if self.gusty else 0.0

    def before_step(self, engine, rows, rngs, wind):
        if self.gusty and rngs is not None:
            rho = self.correlation
            for i, rng in zip(rows, rngs):
                self.gust[i] = rho * self.gust[i] + math.sqrt(1 - rho * rho) * self.std * rng.standard_normal(3)
        return wind + (self.mean + self.gust[rows])

    def current_wind(self, rows):
        return self.mean + self.gust[rows]
