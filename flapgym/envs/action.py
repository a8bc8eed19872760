"""The action map: a vector in [-1, 1]^k onto an admissible gait (paper Table 1).

Each action entry a_i is first turned into u_i = (a_i + 1) / 2 in [0, 1] and then
onto one gait parameter:

- linear onto the Table 1 interval [lo, hi] for every parameter except the four below;
- ``phi_K`` onto [PHI_K_MARGIN, 1 - PHI_K_MARGIN] and ``theta_C`` onto
  [THETA_C_MARGIN, 3]: the open ends (eq 4 divides by asin(phi_K), eq 5 by
  tanh(theta_C); phi_K = 1 is a triangle wave with infinite joint torque) are
  excluded by a margin of 0.01;
- ``phi_m`` = u * min(pi/2, phi_max - |phi_0|) and ``psi_m`` = u * min(pi/36,
  psi_max - |psi_0|): the amplitudes are scaled into the room the offsets leave, so
  ``|phi_m| + |phi_0| <= 5 pi/12`` and ``|psi_m| + |psi_0| <= pi/36`` hold by
  construction.

By default there is no nominal-gait offset: a = 0 is the middle of every interval, not a
shipped gait. Parameters the task does not let the agent set are taken from a fixed gait.
The map is vectorised over a leading batch axis and has an exact inverse
(:meth:`GaitMap.to_action`) on the admissible set.

:class:`NominalGaitMap` (the ``nominal_gait=`` option of every task) makes the action a
bounded correction around a nominal gait g: with u_g the point of g in the unit cube above
and w = ``nominal_scale``, u = u_g + a min(w, 1 - u_g) for a >= 0 and u_g + a min(w, u_g)
for a < 0. So each parameter moves at most w of its interval either way, and u stays in
[0, 1]: every correction is an admissible gait by construction. An entry a_i = 0 keeps g's
value bit for bit (an amplitude phi_m, psi_m: when its offset's entry is 0 too), so a = 0
flies g exactly. A nominal gait beyond the margins of phi_K or theta_C (the shipped
optimizer gaits have phi_K near 0.001 and, climbing, theta_C = 0.005) widens that interval
to contain it.

Wing differences (:data:`flapgym.model.gait.DIFF_NAMES`: ``dphi_m``, ``dphi_0``,
``dtheta_0``, ``dpsi_0``; right wing value + d/2, left value - d/2) may be action entries
too (the free-flight tasks' left-right control). A difference of parameter p maps onto
[-(hi - lo), hi - lo] of p's Table 1 interval (a = 0 of the plain map: d = 0); each wing's
value is then saturated into its bounds (the box of p, ``phi_m <= min(pi/2, 5pi/12 -
|phi_0|)`` and ``|psi_0| <= pi/36 - psi_m`` per wing) and p, d are recomputed from the two
wings, so every action is an admissible gait (:meth:`flapgym.model.gait.Gait.wing`). A map
with differences returns rows of 23: the 19 parameters, then the four differences.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.model.gait import DIFF_NAMES, DIFF_OF, PARAM_NAMES, PHI_MAX, PSI_MAX, V0_BOUNDS, Gait, bounds

__all__ = [
    "GaitMap",
    "NominalGaitMap",
    "ScheduledGaitMap",
    "PHI_K_MARGIN",
    "THETA_C_MARGIN",
    "ACTION_PARAMS",
    "ACTION_PARAMS_NO_ABDOMEN",
    "project_wings",
]

PHI_K_MARGIN = 0.01
THETA_C_MARGIN = 0.01
#: The 18 Table 1 parameters an agent sets by default (psi_N is fixed at 2).
ACTION_PARAMS: tuple[str, ...] = tuple(n for n in PARAM_NAMES if n != "psi_N")
#: ``abdomen=False``: theta_Am and theta_Aa dropped (theta_Am = 0), theta_A0 kept.
ACTION_PARAMS_NO_ABDOMEN: tuple[str, ...] = tuple(n for n in ACTION_PARAMS if n not in ("theta_Am", "theta_Aa"))
_IDX = {n: i for i, n in enumerate(PARAM_NAMES)}
#: columns of a 23-wide row: the 19 parameters, then the wing differences
_IDX_D = {**_IDX, **{n: len(PARAM_NAMES) + i for i, n in enumerate(DIFF_NAMES)}}


def project_wings(P: np.ndarray) -> np.ndarray:
    """Rows P (N, 23) (parameters and wing differences) with each wing's phi_m, phi_0,
    theta_0, psi_0 saturated into the Table 1 bounds and the two amplitude constraints, the
    symmetric value and the difference recomputed from the two wings (module docstring). Rows
    without a difference are returned untouched (bit for bit)."""
    P = np.array(P, dtype=float)
    rows = np.flatnonzero(np.any(P[:, len(PARAM_NAMES):] != 0.0, axis=1))
    if not rows.size:
        return P
    Q = P[rows]
    b = bounds(1.0)
    wings = {}
    for sg in (0.5, -0.5):
        w = {p: Q[:, _IDX[p]] + sg * Q[:, _IDX_D[d]] for d, p in DIFF_OF.items()}
        for p in ("phi_0", "theta_0", "psi_0", "phi_m"):
            w[p] = np.clip(w[p], *b[p])
        cap = np.maximum(PSI_MAX - np.abs(Q[:, _IDX["psi_m"]]), 0.0)
        w["psi_0"] = np.clip(w["psi_0"], -cap, cap)
        w["phi_m"] = np.minimum(w["phi_m"], np.maximum(np.minimum(math.pi / 2, PHI_MAX - np.abs(w["phi_0"])), 0.0))
        wings[sg] = w
    for d, p in DIFF_OF.items():
        r, l = wings[0.5][p], wings[-0.5][p]
        Q[:, _IDX[p]] = 0.5 * (r + l)
        Q[:, _IDX_D[d]] = r - l
    P[rows] = Q
    return P


class GaitMap:
    """Map actions in [-1, 1]^k to gait parameter vectors (``PARAM_NAMES`` order).

    ``names``: the parameters the agent sets, in action order (``"v0_x"``, ``"v0_y"``,
    ``"v0_z"`` add the initial velocity, each onto [-2, 2] m/s). ``fixed``: the gait
    the remaining parameters come from. ``abdomen=False`` forces theta_Am = 0.
    """

    def __init__(self, f_n: float, names: Sequence[str], fixed: Gait, *, abdomen: bool = True):
        self.f_n = float(f_n)
        self.names = tuple(names)
        allowed = ACTION_PARAMS + ("v0_x", "v0_y", "v0_z") + DIFF_NAMES
        for n in self.names:
            if n not in allowed:
                raise FlapgymValueError(f"unknown action parameter {n!r}; allowed: {list(allowed)}")
        if len(set(self.names)) != len(self.names):
            raise FlapgymValueError(f"action parameters repeat: {list(self.names)}")
        if not abdomen and "theta_Am" in self.names:
            raise FlapgymValueError("abdomen=False fixes theta_Am = 0; remove it from the action parameters")
        self.abdomen = abdomen
        b = bounds(self.f_n)
        b["phi_K"] = (PHI_K_MARGIN, 1.0 - PHI_K_MARGIN)
        b["theta_C"] = (THETA_C_MARGIN, b["theta_C"][1])
        for k in ("v0_x", "v0_y", "v0_z"):
            b[k] = V0_BOUNDS
        for d, p in DIFF_OF.items():
            span = b[p][1] - b[p][0]
            b[d] = (-span, span)
        #: the map also sets wing differences: its parameter rows are 23 wide
        self.diffs = any(n in DIFF_NAMES for n in self.names)
        self.bounds = {n: b[n] for n in self.names}
        self.lo = np.array([b[n][0] for n in self.names])
        self.hi = np.array([b[n][1] for n in self.names])
        base = np.r_[fixed.params(), fixed.diffs()] if self.diffs else fixed.params()
        if not abdomen:
            base[_IDX["theta_Am"]] = 0.0
        self.base_params = base
        self.base_v0 = np.asarray(fixed.v0, dtype=float)
        idx = _IDX_D if self.diffs else _IDX
        self._cols = [(idx[n] if n in idx else None) for n in self.names]
        self._pos = {n: i for i, n in enumerate(self.names)}
        self._p_src = np.array([j for j, c in enumerate(self._cols) if c is not None], dtype=np.intp)
        self._p_dst = np.array([c for c in self._cols if c is not None], dtype=np.intp)
        self._v_src = np.array([j for j, n in enumerate(self.names) if n.startswith("v0_")], dtype=np.intp)
        self._v_dst = np.array(["xyz".index(n[-1]) for n in self.names if n.startswith("v0_")], dtype=np.intp)

    @property
    def dim(self) -> int:
        return len(self.names)

    @property
    def sets_v0(self) -> bool:
        return any(n.startswith("v0_") for n in self.names)

    def __call__(self, action: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Actions (N, k) in [-1, 1] -> (params (N, 19), v0 (N, 3)); v0 is the fixed gait's
        unless the map sets it (params (N, 23) when the map sets wing differences)."""
        a = np.asarray(action, dtype=float)
        return self.from_unit(0.5 * (a + 1.0))

    def from_unit(self, u: np.ndarray, base: np.ndarray | None = None,
                  base_v0: np.ndarray | None = None, project: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Points u (N, k) of the unit cube -> (params (N, 19), v0 (N, 3)); the parameters
        the map does not set come from ``base`` (N, 19) and ``base_v0`` (N, 3) rows (None: the
        fixed gait's); ``project``: saturate each wing (:func:`project_wings`; a map with wing
        differences only)."""
        n = u.shape[0]
        vals = self.lo + u * (self.hi - self.lo)
        P = np.tile(self.base_params, (n, 1)) if base is None else np.array(base, dtype=float)
        V = np.tile(self.base_v0, (n, 1)) if base_v0 is None else np.array(base_v0, dtype=float)
        P[:, self._p_dst] = vals[:, self._p_src]
        if self._v_src.size:
            V[:, self._v_dst] = vals[:, self._v_src]
        # amplitudes into the room the offsets leave (nonlinear constraints by construction)
        for amp, off, cap, top in (("phi_m", "phi_0", PHI_MAX, math.pi / 2), ("psi_m", "psi_0", PSI_MAX, math.pi / 36)):
            if amp in self._pos:
                room = np.minimum(top, cap - np.abs(P[:, _IDX[off]]))
                P[:, _IDX[amp]] = u[:, self._pos[amp]] * np.maximum(room, 0.0)
        return (project_wings(P) if self.diffs and project else P), V

    def to_action(self, gait: Gait) -> np.ndarray:
        """The action (k,) float64 that maps onto ``gait`` (its parameters must be admissible
        and inside the margins; values outside are clipped to [-1, 1])."""
        return self.params_to_action(self._row(gait), np.asarray(gait.v0, dtype=float)[None, :])[0]

    def _row(self, gait: Gait) -> np.ndarray:
        """``gait``'s parameter row (1, 19), or (1, 23) with its differences for a map that sets them."""
        return (np.r_[gait.params(), gait.diffs()] if self.diffs else gait.params())[None, :]

    def params_to_action(self, P: np.ndarray, V: np.ndarray | None = None) -> np.ndarray:
        """:meth:`to_action` of parameter rows P (N, 19) and v0 rows V (N, 3; None: the fixed
        gait's), vectorised: actions (N, k) clipped to [-1, 1]."""
        return np.clip(2.0 * self.unit_rows(P, V) - 1.0, -1.0, 1.0)

    def to_unit(self, gait: Gait) -> np.ndarray:
        """The point u (k,) of the unit cube that maps onto ``gait`` (not clipped)."""
        return self.unit_rows(self._row(gait), np.asarray(gait.v0, dtype=float)[None, :])[0]

    def unit_rows(self, P: np.ndarray, V: np.ndarray | None = None) -> np.ndarray:
        """:meth:`to_unit` of parameter rows P (N, 19) and v0 rows V (N, 3), (N, k), not clipped."""
        P = np.atleast_2d(np.asarray(P, dtype=float))
        n = P.shape[0]
        V = np.tile(self.base_v0, (n, 1)) if V is None else np.atleast_2d(np.asarray(V, dtype=float))
        vals = np.empty((n, self.dim))
        vals[:, self._p_src] = P[:, self._p_dst]
        if self._v_src.size:
            vals[:, self._v_src] = V[:, self._v_dst]
        u = (vals - self.lo) / (self.hi - self.lo)
        for amp, off, cap, top in (("phi_m", "phi_0", PHI_MAX, math.pi / 2), ("psi_m", "psi_0", PSI_MAX, math.pi / 36)):
            if amp in self._pos:
                j = self._pos[amp]
                room = np.minimum(top, cap - np.abs(P[:, _IDX[off]]))
                with np.errstate(invalid="ignore", divide="ignore"):
                    u[:, j] = np.where(room > 0, vals[:, j] / np.where(room > 0, room, 1.0), 0.0)
        return u

    def gait(self, params: np.ndarray, v0: np.ndarray, **kw) -> Gait:
        """A :class:`Gait` object from one row of :meth:`__call__`'s output."""
        p = np.asarray(params, dtype=float)
        if p.size > len(PARAM_NAMES):
            kw = {**dict(zip(DIFF_NAMES, map(float, p[len(PARAM_NAMES):]))), **kw}
        return Gait.from_params(p[:len(PARAM_NAMES)], v0=tuple(np.asarray(v0, dtype=float)), **kw)


class NominalGaitMap(GaitMap):
    """Actions in [-1, 1]^k as a bounded correction around ``nominal`` (module docstring):
    a = 0 is the nominal gait bit for bit, each parameter moves at most ``scale`` of its
    interval, and every action is an admissible gait. The parameters the agent does not set
    are the nominal gait's. A nominal gait beyond the margins of phi_K or theta_C (an
    optimizer gait may sit there) widens that interval to contain it."""

    def __init__(self, f_n: float, names: Sequence[str], nominal: Gait, *, scale: float = 0.1,
                 abdomen: bool = True):
        super().__init__(f_n, names, nominal, abdomen=abdomen)
        if not 0 < scale <= 1:
            raise FlapgymValueError(f"nominal_scale must be in (0, 1], got {scale!r}")
        self.nominal = nominal
        self.scale = float(scale)
        p = nominal.params()
        for j, name in enumerate(self.names):
            if name in ("phi_K", "theta_C"):  # the margins are not Table 1 bounds: widen to the nominal
                self.lo[j], self.hi[j] = min(self.lo[j], p[_IDX[name]]), max(self.hi[j], p[_IDX[name]])
                self.bounds[name] = (float(self.lo[j]), float(self.hi[j]))
        u = self.to_unit(nominal)
        if np.any(u < -1e-9) or np.any(u > 1 + 1e-9):
            bad = [n for n, x in zip(self.names, u) if not -1e-9 <= x <= 1 + 1e-9]
            raise FlapgymValueError(f"nominal_gait {nominal.name!r}: {bad} outside the admissible set (paper Table 1)")
        self.u_nominal = np.clip(u, 0.0, 1.0)
        self.w_up = np.minimum(self.scale, 1.0 - self.u_nominal)
        self.w_down = np.minimum(self.scale, self.u_nominal)

    def __call__(self, action: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a = np.asarray(action, dtype=float)
        return _corrected(self, a, self.u_nominal, self.w_up, self.w_down, self.base_params, self.base_v0)

    def params_to_action(self, P: np.ndarray, V: np.ndarray | None = None) -> np.ndarray:
        return _correction_of(self.unit_rows(P, V) - self.u_nominal, self.w_up, self.w_down)


def _keep_pairs(m: GaitMap) -> list[tuple[int, int | None]]:
    """(amplitude, offset) action positions: an amplitude is the nominal's only if its offset is too
    (its room moves with the offset)."""
    return [(m._pos[amp], m._pos.get(off)) for amp, off in (("phi_m", "phi_0"), ("psi_m", "psi_0"))
            if amp in m._pos]


def _corrected(m: GaitMap, a: np.ndarray, u_nom: np.ndarray, w_up: np.ndarray, w_down: np.ndarray,
               base: np.ndarray, base_v0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The gaits of corrections ``a`` (N, k) around nominal points ``u_nom`` of the unit cube
    ((k,) or (N, k)) whose parameters are ``base`` ((19,) or (N, 19)) and v0 ``base_v0``:
    u = u_nom + a w (w = ``w_up`` for a >= 0, ``w_down`` below); an entry a_i = 0 keeps the
    nominal value exactly (not lo + u (hi - lo) to rounding)."""
    n = a.shape[0]
    B = np.broadcast_to(base, (n, base.shape[-1]))
    BV = np.broadcast_to(base_v0, (n, 3))
    P, V = m.from_unit(u_nom + a * np.where(a >= 0, w_up, w_down), B, BV, project=False)
    zero = a == 0
    for amp, off in _keep_pairs(m):
        if off is not None:
            zero[:, amp] &= zero[:, off]
    P[:, m._p_dst] = np.where(zero[:, m._p_src], B[:, m._p_dst], P[:, m._p_dst])
    if m._v_src.size:
        V[:, m._v_dst] = np.where(zero[:, m._v_src], BV[:, m._v_dst], V[:, m._v_dst])
    return (project_wings(P) if m.diffs else P), V


def _correction_of(d: np.ndarray, w_up: np.ndarray, w_down: np.ndarray) -> np.ndarray:
    """The corrections (N, k) in [-1, 1] that move the nominal points by ``d`` (N, k) in the unit cube."""
    w = np.where(d >= 0, w_up, w_down)
    with np.errstate(invalid="ignore", divide="ignore"):
        a = np.where(w > 0, d / np.where(w > 0, w, 1.0), 0.0)
    return np.clip(a, -1.0, 1.0)


class ScheduledGaitMap(GaitMap):
    """Actions in [-1, 1]^k as bounded corrections around a nominal gait that depends on
    each row's commanded speed: the gait ``schedule``
    (:class:`flapgym.model.envelope.GaitSchedule`) interpolated at that speed. The same map
    as :class:`NominalGaitMap` row by row (each parameter moves at most ``scale`` of its
    interval from the row's nominal, a = 0 flies the nominal bit for bit, every action is an
    admissible gait); the phi_K and theta_C intervals widen to contain every gait of the
    schedule. Call it as ``m(actions, speeds)``."""

    def __init__(self, f_n: float, names: Sequence[str], schedule, *, scale: float = 0.1, abdomen: bool = True):
        first = Gait.from_params(np.asarray(schedule.params[0], dtype=float), v0=tuple(schedule.v0[0]))
        super().__init__(f_n, names, first, abdomen=abdomen)
        if not 0 < scale <= 1:
            raise FlapgymValueError(f"nominal_scale must be in (0, 1], got {scale!r}")
        self.schedule = schedule
        self.scale = float(scale)
        for j, name in enumerate(self.names):
            if name in ("phi_K", "theta_C"):
                col = np.asarray(schedule.params)[:, _IDX[name]]
                self.lo[j], self.hi[j] = min(self.lo[j], col.min()), max(self.hi[j], col.max())
                self.bounds[name] = (float(self.lo[j]), float(self.hi[j]))
        P, V = self.nominal(schedule.speeds)
        u = self.unit_rows(P, V)
        bad = np.flatnonzero(np.any((u < -1e-9) | (u > 1 + 1e-9), axis=1))
        if bad.size:
            raise FlapgymValueError(f"gait schedule: the gait at {schedule.speeds[bad[0]]:g} m/s is outside the "
                                    f"admissible set (paper Table 1)")

    def nominal(self, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The nominal gaits (params (N, 19), v0 (N, 3)) at commanded speeds (N,) m/s."""
        P, V = self.schedule.at(speeds)
        if not self.abdomen:
            P[:, _IDX["theta_Am"]] = 0.0
        return P, V

    def _frame(self, speeds: np.ndarray):
        P, V = self.nominal(speeds)
        u = np.clip(self.unit_rows(P, V), 0.0, 1.0)
        return P, V, u, np.minimum(self.scale, 1.0 - u), np.minimum(self.scale, u)

    def __call__(self, action: np.ndarray, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[override]
        a = np.asarray(action, dtype=float)
        P0, V0, u, w_up, w_down = self._frame(speeds)
        return _corrected(self, a, u, w_up, w_down, P0, V0)

    def params_to_action(self, P: np.ndarray, V: np.ndarray | None = None,  # type: ignore[override]
                         speeds: np.ndarray | None = None) -> np.ndarray:
        """The corrections (N, k), clipped to [-1, 1], that fly parameter rows P (N, 19) at
        commanded ``speeds`` (N,) m/s (V: v0 rows, only read if the map sets v0)."""
        if speeds is None:
            raise FlapgymValueError("a scheduled action map needs the commanded speeds (speeds=...) of the rows")
        P = np.atleast_2d(np.asarray(P, dtype=float))
        P0, V0, u, w_up, w_down = self._frame(speeds)
        return _correction_of(self.unit_rows(P, V0 if V is None else V) - u, w_up, w_down)

    def to_action(self, gait: Gait, speed: float | None = None) -> np.ndarray:  # type: ignore[override]
        """The correction (k,) that flies ``gait`` at commanded ``speed`` (m/s; None: the
        gait's own forward speed x_f f, as the sweep's gaits carry it)."""
        if speed is None:
            speed = 0.0 if gait.x_f is None else float(gait.x_f[0]) * float(gait.f)
        return self.params_to_action(gait.params()[None, :], np.asarray(gait.v0, float)[None, :], np.array([speed]))[0]
