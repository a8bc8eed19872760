"""Actions as bounded corrections around a nominal gait, kept admissible by construction.

:class:`ResidualGaitMap` maps an action a in [-1, 1]^k onto gait parameters

    p_i = p_nominal,i + a_i * scale * (hi_i - lo_i)

for the k parameters the controller sets (``scale`` = 0.1 by default: a = +-1 moves a
parameter by a tenth of its paper Table 1 interval [lo_i, hi_i]), then projects the
result into the admissible set (:func:`project_admissible`): every parameter clipped into
its Table 1 interval (the open ends of phi_K and theta_C by the env margin of 0.01, or
down to the nominal value if the nominal lies closer to the end), then the amplitudes
phi_m and psi_m cut so that |phi_m| + |phi_0| <= 5 pi/12 and |psi_m| + |psi_0| <= pi/36.
a = 0 is the nominal gait exactly. The same projection saturates the LQR's corrections
(:mod:`flapgym.baselines.lqr`).

:func:`nominal_gait` resolves ``nominal_gait=`` (a shipped gait name, a gait file, a
:class:`~flapgym.model.gait.Gait`, or None for the task's default: the optimizer gait
shipped under ``flapgym/data/gaits/optimized/`` when there is one, else the task's
reference gait).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.model.gait import PARAM_NAMES, PHI_MAX, PSI_MAX, Gait, bounds, load_gait

__all__ = ["ResidualGaitMap", "project_admissible", "admissible_box", "nominal_gait", "optimized_gait_path",
           "DEFAULT_CORRECTION_SCALE"]

#: a = +-1 moves a parameter by this fraction of its Table 1 interval.
DEFAULT_CORRECTION_SCALE = 0.1
_MARGIN = 0.01  # the env's margin at the open ends of phi_K and theta_C
_IDX = {n: i for i, n in enumerate(PARAM_NAMES)}
_OPT = Path(__file__).resolve().parent.parent / "data" / "gaits" / "optimized"


def optimized_gait_path(task: str) -> Path | None:
    """The shipped optimizer gait of a task (``flapgym/data/gaits/optimized/<task>.yaml``), or None."""
    p = _OPT / f"{task}.yaml"
    return p if p.exists() else None


def nominal_gait(task: Any, spec: Any = None, *, abdomen: bool = True) -> Gait:
    """The nominal gait for ``task`` (a :class:`~flapgym.envs.tasks.Task`): ``spec`` (name,
    file or Gait) or, for None, the task's shipped optimizer gait (else its reference gait)."""
    if spec is None:
        name = task.name if abdomen else f"{task.name}-fixed-abdomen"
        p = optimized_gait_path(name)
        g = load_gait(p) if p is not None else load_gait(task.reference_gait(abdomen))
    else:
        g = load_gait(spec)
    return g if abdomen else g.without_abdomen()


def admissible_box(f_n: float, nominal: Gait) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) (19,) per parameter (``PARAM_NAMES`` order): Table 1 with the env margins at
    the open ends, widened to contain the nominal gait; psi_N pinned to the nominal's."""
    b = bounds(f_n)
    b["phi_K"] = (_MARGIN, 1.0 - _MARGIN)
    b["theta_C"] = (_MARGIN, b["theta_C"][1])
    p = nominal.params()
    lo = np.array([b[n][0] if n in b else p[i] for i, n in enumerate(PARAM_NAMES)])
    hi = np.array([b[n][1] if n in b else p[i] for i, n in enumerate(PARAM_NAMES)])
    return np.minimum(lo, p), np.maximum(hi, p)


def project_admissible(P: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Parameter rows (N, 19) projected into the admissible set: clipped into [lo, hi], then
    the amplitudes phi_m, psi_m cut into the room their offsets leave (paper Table 1)."""
    P = np.clip(np.asarray(P, dtype=float), lo, hi)
    for amp, off, cap in (("phi_m", "phi_0", PHI_MAX), ("psi_m", "psi_0", PSI_MAX)):
        room = np.maximum(cap - np.abs(P[:, _IDX[off]]), 0.0)
        P[:, _IDX[amp]] = np.minimum(P[:, _IDX[amp]], room)
    return P


class ResidualGaitMap:
    """Actions in [-1, 1]^k -> admissible gait parameter rows, as corrections around ``nominal``.

    Same interface as :class:`flapgym.envs.action.GaitMap` (``names``, ``dim``,
    ``__call__``, ``to_action``, ``gait``); ``names`` are gait parameters (no v0).
    """

    def __init__(self, f_n: float, names: Sequence[str], nominal: Gait, *,
                 scale: float = DEFAULT_CORRECTION_SCALE, abdomen: bool = True):
        self.f_n = float(f_n)
        self.names = tuple(names)
        allowed = tuple(n for n in PARAM_NAMES if n != "psi_N")
        for n in self.names:
            if n not in allowed:
                raise FlapgymValueError(f"unknown correction parameter {n!r}; allowed: {list(allowed)}")
        if len(set(self.names)) != len(self.names):
            raise FlapgymValueError(f"correction parameters repeat: {list(self.names)}")
        if not (isinstance(scale, (int, float)) and math.isfinite(scale) and 0 < scale <= 1):
            raise FlapgymValueError(f"correction_scale must be in (0, 1] (fraction of the Table 1 interval), got {scale!r}")
        if not abdomen and "theta_Am" in self.names:
            raise FlapgymValueError("abdomen=False fixes theta_Am = 0; remove it from the action parameters")
        self.abdomen = abdomen
        self.scale = float(scale)
        self.nominal = nominal if abdomen else nominal.without_abdomen()
        self.base_params = self.nominal.params()
        self.base_v0 = np.asarray(self.nominal.v0, dtype=float)
        self.box_lo, self.box_hi = admissible_box(self.f_n, self.nominal)
        self.cols = np.array([_IDX[n] for n in self.names], dtype=np.intp)
        b = bounds(self.f_n)
        self.half_width = np.array([self.scale * (b[n][1] - b[n][0]) for n in self.names])
        self.lo = self.base_params[self.cols] - self.half_width
        self.hi = self.base_params[self.cols] + self.half_width
        self.bounds = {n: (float(l), float(h)) for n, l, h in zip(self.names, self.lo, self.hi)}
        self.sets_v0 = False

    @property
    def dim(self) -> int:
        return len(self.names)

    def __call__(self, action: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Actions (N, k) in [-1, 1] -> (params (N, 19) admissible, v0 (N, 3) the nominal's)."""
        a = np.asarray(action, dtype=float)
        n = a.shape[0]
        P = np.tile(self.base_params, (n, 1))
        P[:, self.cols] += a * self.half_width
        return project_admissible(P, self.box_lo, self.box_hi), np.tile(self.base_v0, (n, 1))

    def params_to_action(self, P: np.ndarray) -> np.ndarray:
        """Parameter rows (N, 19) -> actions (N, k), clipped to [-1, 1]."""
        P = np.atleast_2d(np.asarray(P, dtype=float))
        return np.clip((P[:, self.cols] - self.base_params[self.cols]) / self.half_width, -1.0, 1.0)

    def to_action(self, gait: Gait) -> np.ndarray:
        """The action (k,) whose correction gives ``gait``'s parameters (clipped to [-1, 1])."""
        return self.params_to_action(gait.params()[None, :])[0]

    def gait(self, params: np.ndarray, v0: np.ndarray, **kw) -> Gait:
        return Gait.from_params(np.asarray(params, dtype=float), v0=tuple(np.asarray(v0, dtype=float)), **kw)
