"""Baseline controllers of the speed-commanded task (``flapgym/MonarchCruise-v0``,
:mod:`flapgym.envs.cruise`), each with Stable-Baselines3's ``predict``:

- :class:`LookupController`: the sweep's optimum at the feasible sweep speed nearest the
  command (a lookup table), every wingbeat;
- :class:`ScheduleController`: the optima interpolated at the command (the gain-scheduled
  open loop; in the env's coordinates the action a = 0);
- :class:`ScheduledLQRController`: the interpolated gait plus the LQR of the nearest sweep
  speed (:func:`flapgym.baselines.lqr.design_lqr` on that speed's optimum and its orbit),
  whose state is the velocity's deviation from the interpolated gait's v0 (the commanded
  speed's orbit, approximately) and the altitude error; the LQR's along-track position
  entry is 0, as the task commands a speed, not a place.

Each reads the command from the observation (entry 6, U_cmd / U_max) and returns the
correction around the scheduled gait that flies its gait, through the env's
:class:`~flapgym.envs.action.ScheduledGaitMap` (clipped to its correction range; with the
id's ``nominal_scale`` 0.5 the lookup's gait is always inside it). :func:`cruise_controller`
builds one by name.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.model.gait import PARAM_NAMES, Gait

__all__ = ["LookupController", "ScheduleController", "ScheduledLQRController", "cruise_controller",
           "CRUISE_CONTROLLERS"]

#: the baselines by name: lookup, interpolation (the a = 0 policy), the gain-scheduled LQR
CRUISE_CONTROLLERS = ("lookup", "interpolated", "scheduled-lqr")
_IDX = {n: i for i, n in enumerate(PARAM_NAMES)}


def _cruise_engine(env: Any):
    from flapgym.envs.cruise import CruiseTask

    eng = getattr(env, "engine", None) or getattr(getattr(env, "unwrapped", None), "engine", None)
    if eng is None or not isinstance(eng.task, CruiseTask):
        raise FlapgymValueError("the cruise baselines fly the speed-commanded env (flapgym/MonarchCruise-v0)")
    return eng


class _CruiseController:
    def __init__(self, env: Any):
        self.engine = eng = _cruise_engine(env)
        self.task = eng.task
        self.map = eng.task.map
        self.schedule = eng.task.schedule

    def speeds(self, o: np.ndarray) -> np.ndarray:
        """The commanded speeds (n,) m/s of observation rows (n, obs_dim), to 1e-6 m/s (the
        observation is float32: a command such as 0.375 m/s, halfway between two sweep speeds,
        reads back exactly, so the lookup's tie goes to the slower speed as documented)."""
        return np.round(o[:, 6].astype(float) * self.task.U_max, 6)

    def gaits(self, o: np.ndarray, U: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        o = np.asarray(obs, dtype=float)
        single = o.ndim == 1
        o = np.atleast_2d(o)
        U = self.speeds(o)
        a = self.map.params_to_action(self.gaits(o, U), None, U).astype(np.float32)
        return (a[0] if single else a), state


class LookupController(_CruiseController):
    """The optimum of the feasible sweep speed nearest the command (ties: the slower)."""

    def gaits(self, o, U):
        P = self.schedule.params[self.schedule.nearest(U)].copy()
        if not self.task.abdomen:
            P[:, _IDX["theta_Am"]] = 0.0
        return P


class ScheduleController(_CruiseController):
    """The optima interpolated at the command: the gain-scheduled open loop (action 0)."""

    def gaits(self, o, U):
        return self.map.nominal(U)[0]

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        o = np.asarray(obs)
        a = np.zeros(o.shape[:-1] + (self.map.dim,), np.float32)
        return a, state


#: the LQR's input candidates, in order of preference (the hover LQR's three first)
LQR_CANDIDATES = ("beta", "phi_m", "theta_0", "theta_a", "theta_B0", "phi_0", "theta_m", "theta_A0")
#: an input must sit this far inside its interval (fraction) at the design speed's optimum
LQR_MARGIN = 0.05


class ScheduledLQRController(_CruiseController):
    """The interpolated gait plus the LQR of the nearest sweep speed (module docstring).
    ``inputs``: the corrected gait parameters (None: at each sweep speed the first three of
    :data:`LQR_CANDIDATES` whose value in that speed's optimum lies at least 5 % of its
    interval inside it: a parameter on a Table 1 bound can be corrected only one way, and
    the optima from 1.75 m/s on have beta, the hover LQR's first input, on its lower bound).
    ``weights``: as :func:`flapgym.baselines.lqr.design_lqr`. The designs are made on first
    use, one per sweep speed (well under a second of CPU each once compiled)."""

    def __init__(self, env: Any, inputs: Any = None, weights: Any = None):
        super().__init__(env)
        from flapgym.baselines.lqr import LQRWeights

        self.inputs = None if inputs is None else tuple(inputs)
        self.weights = weights or LQRWeights()
        self._designs: dict[int, Any] = {}

    def inputs_at(self, i: int) -> tuple[str, ...]:
        """The LQR inputs at sweep speed ``i``."""
        if self.inputs is not None:
            return self.inputs
        u = self.map.unit_rows(self.schedule.params[i:i + 1], self.schedule.v0[i:i + 1])[0]
        pos = {n: j for j, n in enumerate(self.map.names)}
        inside = [n for n in LQR_CANDIDATES if n in pos and LQR_MARGIN <= u[pos[n]] <= 1 - LQR_MARGIN]
        return tuple(inside[:3])

    def design(self, i: int):
        """The LQR design at sweep speed ``i`` (cached)."""
        if i not in self._designs:
            from flapgym.baselines.lqr import design_lqr
            from flapgym.sim import ModelOptions

            opt = self.task.options
            g = Gait.from_params(self.schedule.params[i], v0=tuple(self.schedule.v0[i]),
                                 name=self.schedule.names[i])
            if not self.task.abdomen:
                g = g.without_abdomen()
            self._designs[i] = design_lqr(self.task.insect, g, inputs=self.inputs_at(i), weights=self.weights,
                                          options=ModelOptions(body_rate_frame=opt.body_rate_frame,
                                                               wing_centroid=opt.wing_centroid))
        return self._designs[i]

    def gaits(self, o, U):
        P, V = self.map.nominal(U)
        eng = self.engine
        e = o[:, 3:6] * eng.l
        s = np.hstack([e, o[:, 0:3] * eng.v_ref - V])
        near = self.schedule.nearest(U)
        for i in np.unique(near):
            rows = near == i
            d = self.design(int(i))
            P[np.ix_(rows, [_IDX[n] for n in d.inputs])] -= s[rows] @ d.K.T
        return P


def cruise_controller(name: str, env: Any):
    """The baseline ``name`` (one of :data:`CRUISE_CONTROLLERS`) bound to a cruise env."""
    cls = {"lookup": LookupController, "interpolated": ScheduleController,
           "scheduled-lqr": ScheduledLQRController}.get(str(name))
    if cls is None:
        raise FlapgymValueError(f"cruise controller must be one of {list(CRUISE_CONTROLLERS)}, got {name!r}")
    return cls(env)
