"""Python API of the simulator: options, the result object, single and batched runs.

>>> import flapgym
>>> r = flapgym.simulate("monarch", "monarch-hover")
>>> round(r.J, 4)
0.0298
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from typing import Any, Protocol, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError, SimulationError
from flapgym.sim.limits import MAX_PERIODS, MAX_SAMPLE_POINTS, MAX_SAMPLES
from flapgym.model.gait import DIFF_NAMES, Gait, load_gait
from flapgym.model.insect import (
    BODY_RATE_FRAMES, WING_CENTROIDS, Insect, _check_choice, insect_names, load_insect, monarch,
)
from flapgym.physics import layout as L
from flapgym.physics.kernel_io import read_only
from flapgym.sim.core import (
    S_EINT, S_J, S_LEN, S_MEANE, S_MEANP, S_NACC, S_NFEV, S_NREJ, S_OK, S_STATUS, S_TINT, W1, W2, run_rows, run_wingbeats,
)
from flapgym.sim.core import objective as _objective
from flapgym.sim.integrate import STATUS_MESSAGES, dp5
from flapgym.sim.models import (
    MODEL_FREE, MODEL_FREE_PASSIVE, MODEL_PASSIVE, MODEL_PRESCRIBED, MODEL_STATE_SIZE, MODEL_VARIATIONAL, MODEL_VARIATIONAL_PLAIN,
)

__all__ = [
    "ModelOptions",
    "Kinematics",
    "WingbeatResult",
    "SpringDamper",
    "simulate",
    "simulate_batch",
    "Simulator",
    "RunResult",
    "objective_J",
    "objective_terms",
    "STATUS_MESSAGES",
    "MODELS",
    "BatchResult",
    "pack_insect",
    "resolve",
    "W1",
    "W2",
    "REFERENCE_SAMPLES",
    "BODIES",
    "THORAX_ROWS",
    "with_spring",
    "fitted_spring",
    "ABDOMENS",
]

REFERENCE_SAMPLES = 1001
G = 9.81
#: the models :meth:`Simulator.run` flies: name -> compiled model id
MODELS = {
    "prescribed": MODEL_PRESCRIBED,
    "passive": MODEL_PASSIVE,
    "variational": MODEL_VARIATIONAL,
    "variational-plain": MODEL_VARIATIONAL_PLAIN,
    "free": MODEL_FREE,
    "free-passive": MODEL_FREE_PASSIVE,
}
_L_MONARCH = monarch().l
#: thorax models of :class:`ModelOptions`: ``"prescribed"`` (the paper's R(t)) or ``"free"``
#: (attitude and angular velocity as state, docs/model.md, Free thorax)
BODIES = ("prescribed", "free")
#: the free thorax's W row (docs/model.md, Free thorax): ``"paper"`` carries the aerodynamic
#: generalized force as the paper's f_a prints it (the wing forces' moments about x, without the
#: wings' root moments), ``"virtual-work"`` adds the root moments Q_i M_i (momentum-consistent)
THORAX_ROWS = ("paper", "virtual-work")
#: abdomen models of :func:`simulate`: on the gait's law (eq 8), held at theta_A0, or passive (its
#: pitch a degree of freedom under a spring-damper, paper section 3.2; docs/passive.md)
ABDOMENS = ("undulating", "fixed", "passive")


def fitted_spring(gait: Any) -> tuple[float, float, float]:
    """The paper's fitted spring-damper (k N m/rad, c N m s/rad, tau_0 N m; section 3.2) of a
    published monarch gait (``monarch-hover``, ``monarch-climb``, by name or its Gait)."""
    from flapgym import paper

    name = gait if isinstance(gait, str) else (getattr(gait, "name", "") or "")
    case = name[len("monarch-"):] if name.startswith("monarch-") else ""
    if case not in paper.SPRING_DAMPER:
        raise FlapgymValueError(f"the paper fits a spring-damper for monarch-hover and monarch-climb only; "
                                f"give spring=(k, c, tau_0) for gait {name or gait!r}")
    return paper.SPRING_DAMPER[case]


def with_spring(kin: np.ndarray, spring: Any) -> np.ndarray:
    """A copy of parametric kinematics ``kin`` carrying the passive abdomen's spring-damper
    ``tau_A2 = -k theta_A - c theta_A' + tau_0``: ``spring`` is (k, c, tau_0) in SI or anything
    with those attributes (:class:`flapgym.passive.SpringDamperLaw`), finite numbers."""
    kin = np.array(kin, dtype=float)
    if kin[L.K_KIND] != L.KIND_PARAMETRIC:
        raise FlapgymValueError("the passive abdomen needs parametric (Table 1 style) kinematics")
    vals = (spring.k, spring.c, spring.tau_0) if hasattr(spring, "tau_0") else tuple(spring)
    if len(vals) != 3 or not all(isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool)
                                 and math.isfinite(v) for v in vals):
        raise FlapgymValueError(f"spring must be 3 finite numbers (k N m/rad, c N m s/rad, tau_0 N m), got {spring!r}")
    kin[L.K_SPRING_K], kin[L.K_SPRING_C], kin[L.K_SPRING_T0] = (float(v) for v in vals)
    return kin


@dataclass(frozen=True)
class ModelOptions:
    """Model and numerical options. The defaults reproduce the paper.

    - ``body_rate_frame``: ``"paper"`` uses eq 14 as printed (``Q_R W``); ``"consistent"``
      uses ``Q_R^T W`` (a known issue of the paper; docs/model.md).
    - ``wing_centroid``: ``"paper"`` (halved spanwise centroid) or ``"physical"`` (docs/model.md).
    - ``n_stations``: blade-element stations on [0, l], both ends included, plain sum.
    - ``rtol``; absolute tolerances ``atol_x`` (m) and ``atol_v`` (m/s) for the monarch,
      scaled by wing length for other insects.
    - ``body``: ``"prescribed"`` (the paper: the thorax follows its law, eq 7) or ``"free"``
      (the thorax unactuated, its attitude and rate state; docs/model.md, Free thorax). It
      chooses :meth:`Simulator.run`'s default model.
    - ``thorax_row`` (free thorax only): ``"paper"`` (default, f_a as the paper prints it: the
      thorax row without the wings' root moments) or ``"virtual-work"`` (with them; the
      thorax's own Newton-Euler balance holds). A known issue, docs/model.md, Free thorax.
    """

    body_rate_frame: str = "paper"
    wing_centroid: str = "paper"
    n_stations: int = 50
    rtol: float = 2e-7
    atol_x: float = 2e-9
    atol_v: float = 2e-7
    max_steps: int = 200_000
    body: str = "prescribed"
    thorax_row: str = "paper"

    def __post_init__(self) -> None:
        _check_choice("body_rate_frame", self.body_rate_frame, BODY_RATE_FRAMES)
        _check_choice("body", self.body, BODIES)
        _check_choice("thorax_row", self.thorax_row, THORAX_ROWS)
        _check_choice("wing_centroid", self.wing_centroid, WING_CENTROIDS)
        if not (isinstance(self.n_stations, (int, np.integer)) and 2 <= self.n_stations <= 2000):
            raise FlapgymValueError(f"n_stations must be an integer in [2, 2000], got {self.n_stations!r}")
        for k in ("rtol", "atol_x", "atol_v"):
            v = getattr(self, k)
            if not (math.isfinite(v) and 0 < v < 1):
                raise FlapgymValueError(f"{k} must be in (0, 1), got {v!r}")

    def tight(self, rtol: float = 1e-10) -> "ModelOptions":
        """The same model at a tight tolerance (reference solutions); the absolute tolerances
        scale alike. To run at a looser one, give ``Simulator(..., rtol=)`` instead."""
        s = rtol / self.rtol
        return dataclasses.replace(self, rtol=rtol, atol_x=self.atol_x * s, atol_v=self.atol_v * s)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


class Kinematics(Protocol):
    """Anything the simulator can fly: a :class:`~flapgym.model.gait.Gait` or Fourier kinematics."""

    f: float
    v0: tuple[float, float, float]

    def kin(self) -> np.ndarray: ...

    def without_abdomen(self) -> "Kinematics": ...


@functools.lru_cache(maxsize=64)
def _pack_cached(insect: Insect, options: "ModelOptions") -> np.ndarray:
    a = _pack(insect, options)
    a.setflags(write=False)
    return a


def pack_insect(insect: Insect, options: "ModelOptions" = None) -> np.ndarray:
    """The flat ``ins`` array of the compiled code (layout in ``physics.layout``); cached, read-only."""
    return _pack_cached(insect, options or ModelOptions())


def _pack(insect: Insect, options: "ModelOptions") -> np.ndarray:
    n = options.n_stations
    a = np.zeros(L.I_ST + 2 * n)
    a[L.I_RHO], a[L.I_G] = 1.225, 9.81
    a[L.I_M], a[L.I_MB], a[L.I_MR], a[L.I_ML], a[L.I_MA] = insect.m, insect.m_B, insect.m_R, insect.m_L, insect.m_A
    a[L.I_JB : L.I_JB + 9] = insect.J_B.ravel()
    a[L.I_JR : L.I_JR + 9] = insect.J_R.ravel()
    a[L.I_JL : L.I_JL + 9] = insect.J_L.ravel()
    a[L.I_JA : L.I_JA + 9] = insect.J_A.ravel()
    a[L.I_NUR : L.I_NUR + 3] = insect.nu_R(options.wing_centroid)
    a[L.I_NUL : L.I_NUL + 3] = insect.nu_L(options.wing_centroid)
    a[L.I_NUA : L.I_NUA + 3] = insect.nu_A
    a[L.I_MUR : L.I_MUR + 3] = insect.mu_R
    a[L.I_MUL : L.I_MUL + 3] = insect.mu_L
    a[L.I_MUA : L.I_MUA + 3] = insect.mu_A
    a[L.I_AERO] = insect.aero.code  # from the aerodynamic-model registry (physics.aero.AERO_KINDS)
    a[L.I_CT], a[L.I_CD0], a[L.I_CDPI2] = insect.aero.C_T, insect.aero.C_D0, insect.aero.C_Dpi2
    a[L.I_BODYRATE] = 0.0 if options.body_rate_frame == "paper" else 1.0
    a[L.I_L] = insect.l
    a[L.I_NST] = n
    a[L.I_LSCALE] = insect.l / _L_MONARCH
    a[L.I_FREE_FLAGS] = L.FREE_ROOT_MOMENTS if options.thorax_row == "virtual-work" else 0.0
    r = np.linspace(0.0, insect.l, n)
    dr = insect.l / (n - 1)
    a[L.I_ST : L.I_ST + n] = r
    a[L.I_ST + n : L.I_ST + 2 * n] = insect.chord(r) * dr
    return a


def _atol(ins: np.ndarray, options: ModelOptions, n: int = 6) -> np.ndarray:
    s = ins[L.I_LSCALE]
    a = np.empty(n)
    a[:3] = options.atol_x * s
    a[3:6] = options.atol_v * math.sqrt(s)
    a[6:] = options.atol_v
    return a


@dataclass(frozen=True)
class SpringDamper:
    """Least-squares fit ``tau_A2 = -k theta_A - c theta_A' + tau_0`` (paper section 3.2)."""

    k: float
    c: float
    tau_0: float
    rms_residual: float

    def to_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)


@dataclass(frozen=True, eq=False)
class WingbeatResult:
    """Sampled trajectory and scalars of one or more simulated wingbeats.

    Arrays have one row per sample ``t`` (s): ``x``, ``v`` (m, m/s, inertial NED),
    ``xddot``, ``tau_R/L/A`` (N m, body frame), ``E`` (J, eq 20 with x(0) = 0),
    ``P`` (m, 3) joint powers (R, L, A) in W, ``F_R``/``F_L`` and ``M_R``/``M_L``
    (wing frames), ``tau_B`` body-holding torque (zero to rounding with the free thorax),
    ``P_aero`` aerodynamic power; ``R`` (m, 3, 3) the thorax attitude (thorax to inertial)
    and ``omega`` (m, 3) its angular velocity (rad/s, thorax frame), the gait's law or the
    free state.
    ``J``, ``energy_integral``, ``torque_integral``, ``dx``, ``dv`` refer to the first
    wingbeat; ``mean_power`` and ``mean_energy`` to all wingbeats.
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    outputs: np.ndarray | None
    x_T: np.ndarray
    v_T: np.ndarray
    J: float
    energy_integral: float
    torque_integral: float
    dx: np.ndarray
    dv: np.ndarray
    mean_power: float
    mean_energy: float
    periods: int
    status: int
    message: str
    nfev: int
    n_steps: int
    n_rejected: int
    settings: dict[str, Any] = field(default_factory=dict)
    theta_A: np.ndarray | None = None
    theta_A_dot: np.ndarray | None = None
    R: np.ndarray | None = None
    omega: np.ndarray | None = None

    @property
    def success(self) -> bool:
        return self.status == 0

    def _col(self, i: int, w: int = 3) -> np.ndarray:
        if self.outputs is None:
            raise AttributeError("this result was computed without sampled outputs (outputs=False)")
        return self.outputs[:, i : i + w] if w > 1 else self.outputs[:, i]

    xddot = property(lambda s: s._col(L.O_XDD))
    tau_R = property(lambda s: s._col(L.O_TAUR))
    tau_L = property(lambda s: s._col(L.O_TAUL))
    tau_A = property(lambda s: s._col(L.O_TAUA))
    E = property(lambda s: s._col(L.O_E, 1))
    KE = property(lambda s: s._col(L.O_KE, 1))
    P = property(lambda s: s._col(L.O_PR))
    F_R = property(lambda s: s._col(L.O_FR))
    F_L = property(lambda s: s._col(L.O_FL))
    M_R = property(lambda s: s._col(L.O_MR))
    M_L = property(lambda s: s._col(L.O_ML))
    tau_B = property(lambda s: s._col(L.O_TAUB))
    P_aero = property(lambda s: s._col(L.O_PAERO, 1))

    @property
    def tau(self) -> np.ndarray:
        """Stacked (tau_R, tau_L, tau_A), shape (m, 9)."""
        return self._col(L.O_TAUR, 9)

    def spring_damper(self) -> SpringDamper:
        """Least-squares torsional spring-damper fit of the abdomen pitch torque over all samples."""
        if self.theta_A is None:
            raise AttributeError("no abdomen angle samples")
        A = np.column_stack([-self.theta_A, -self.theta_A_dot, np.ones_like(self.theta_A)])
        y = self.tau_A[:, 1]
        if np.ptp(self.theta_A) == 0:
            nan = float("nan")
            return SpringDamper(nan, nan, float(np.mean(y)), float(np.std(y)))
        sol, *_ = np.linalg.lstsq(A, y, rcond=None)
        res = y - A @ sol
        return SpringDamper(float(sol[0]), float(sol[1]), float(sol[2]), float(np.sqrt(np.mean(res**2))))

    def state_at(self, k: int) -> dict[str, Any]:
        """The thorax state at sample ``k`` as JSON-ready lists: ``x`` (m), ``R`` (3x3, thorax
        to inertial, rows), ``v`` (m/s), ``omega`` (rad/s, thorax frame); with the passive abdomen
        also ``theta_A`` (rad) and ``theta_A_dot`` (rad/s)."""
        d: dict[str, Any] = {"x": self.x[k].tolist()}
        if self.R is not None:
            d["R"] = self.R[k].tolist()
        d["v"] = self.v[k].tolist()
        if self.omega is not None:
            d["omega"] = self.omega[k].tolist()
        if self.settings.get("abdomen") == "passive" and self.theta_A is not None:
            d["theta_A"], d["theta_A_dot"] = float(self.theta_A[k]), float(self.theta_A_dot[k])
        return d

    def to_dict(self) -> dict[str, Any]:
        """The scalars as JSON-ready Python types (the CLI's ``--json`` object)."""
        d: dict[str, Any] = {
            "x_T": self.x_T.tolist(),
            "v_T": self.v_T.tolist(),
            "J": self.J,
            "energy_integral": self.energy_integral,
            "torque_integral": self.torque_integral,
            "dx": self.dx.tolist(),
            "dv": self.dv.tolist(),
            "mean_power": self.mean_power,
            "mean_energy": self.mean_energy,
            "periods": self.periods,
            "status": self.status,
            "message": self.message,
            "nfev": self.nfev,
        }
        if self.t.shape[0]:
            d["initial_state"] = self.state_at(0)
            d["final_state"] = self.state_at(-1)
        if self.outputs is not None and self.theta_A is not None:
            sd = self.spring_damper()
            d["spring_damper"] = {k: (None if not math.isfinite(v) else v) for k, v in sd.to_dict().items()}
        d["settings"] = self.settings
        from flapgym import __version__

        d["flapgym_version"] = __version__
        return d


def resolve(insect: Insect | str | None, gait: Any, *, allow_out_of_bounds: bool = False) -> tuple[Insect, Any]:
    """Insect and kinematics from names, paths or objects; the gait's own insect by default.

    The one validation of an insect-gait pair, used by every entry point that takes them
    (simulate, floquet, lqr, passive, the API): a shipped gait must be flown by its own
    insect, and a :class:`~flapgym.model.gait.Gait` must keep the Table 1 bounds for that
    insect (:func:`flapgym.model.gait.check_gait`; a gait made for another insect breaks
    the frequency bound, and the message says whose it looks like) unless
    ``allow_out_of_bounds`` (an experiment: the results then list the violations).
    """
    from flapgym.model.gait import Gait, check_gait, gait_insect

    gait_ins = gait_insect(gait) if isinstance(gait, str) else None
    k = load_gait(gait) if isinstance(gait, str) or not hasattr(gait, "kin") else gait
    if insect is None:
        insect = gait_ins or "monarch"
    ins_obj = load_insect(insect)
    if gait_ins is not None and isinstance(insect, str) and insect in insect_names() and insect != gait_ins:
        raise FlapgymValueError(
            f"gait {gait!r} belongs to the {gait_ins}; it contradicts insect={insect!r} "
            f"(omit the insect, or give a gait file)"
        )
    if isinstance(k, Gait) and not allow_out_of_bounds:
        check_gait(k, ins_obj)
    return ins_obj, k


def _model_atol(ins: np.ndarray, options: ModelOptions, model: int) -> np.ndarray:
    """Absolute tolerances of ``model``'s state (positions scaled by wing length)."""
    if model == MODEL_PASSIVE:
        return np.r_[_atol(ins, options), options.atol_v * 1e-1, options.atol_v * 1e1]
    if model == MODEL_FREE or model == MODEL_FREE_PASSIVE:
        # R's entries never carry error (zero derivative: the step moves theta); W and theta
        # as the passive model's theta_A' and theta_A (and so the free passive abdomen's)
        a = np.r_[_atol(ins, options), np.ones(9), np.full(3, options.atol_v * 1e1), np.full(3, options.atol_v * 1e-1)]
        return a if model == MODEL_FREE else np.r_[a, options.atol_v * 1e-1, options.atol_v * 1e1]
    return _atol(ins, options, MODEL_STATE_SIZE[model])


def _at_rtol(options: ModelOptions, rtol: float | None) -> ModelOptions:
    """``options`` at relative tolerance ``rtol`` with the absolute ones scaled alike."""
    if rtol is None or rtol == options.rtol:
        return options
    rtol = float(rtol)
    if not (math.isfinite(rtol) and 0 < rtol < 1):
        raise FlapgymValueError(f"rtol must be in (0, 1), got {rtol!r}")
    s = rtol / options.rtol
    return dataclasses.replace(options, rtol=rtol, atol_x=options.atol_x * s, atol_v=options.atol_v * s)


# column slices of RunResult.outputs by name (physics.layout O_*)
_SERIES = {
    "xddot": (L.O_XDD, 3), "tau_R": (L.O_TAUR, 3), "tau_L": (L.O_TAUL, 3), "tau_A": (L.O_TAUA, 3),
    "tau": (L.O_TAUR, 9), "E": (L.O_E, 1), "KE": (L.O_KE, 1), "P": (L.O_PR, 3), "F_R": (L.O_FR, 3),
    "F_L": (L.O_FL, 3), "M_R": (L.O_MR, 3), "M_L": (L.O_ML, 3), "tau_B": (L.O_TAUB, 3),
    "P_aero": (L.O_PAERO, 1),
}


@dataclass(frozen=True, eq=False)
class RunResult:
    """The result of :meth:`Simulator.run`: named arrays with a leading axis of N rows.

    - ``x_T``, ``v_T`` (N, 3): position and velocity after the last wingbeat (m, m/s,
      inertial NED); ``y_T`` (N, n) the whole end state (n = 6, 8 passive, 42 variational, 21 free,
      23 free-passive).
    - ``J``, ``energy_integral``, ``torque_integral`` (N,): the objective of eq 19 and its
      two integrals over the first wingbeat; ``mean_power`` (sum of |joint powers|, W) and
      ``mean_energy`` (J) over all wingbeats. NaN with ``objective=False`` or a failed row.
    - ``status`` (N,) int (:meth:`message` gives the text), ``ok`` (N,) bool: status 0 and
      every scalar finite; ``nfev``, ``n_steps``, ``n_rejected`` (N,) integrator counts.
    - With ``outputs=True``: ``t`` (N, m) sample times (s), ``y`` (N, m, n) the sampled
      state, ``outputs`` (N, m, O_LEN) the sampled outputs (:meth:`series` names them);
      otherwise these are None.

    In wind, states and ``J`` are inertial; the sampled outputs are the air-frame run's
    (forces, torques and powers do not change with the frame, ``E``/``KE`` do).
    """

    x_T: np.ndarray
    v_T: np.ndarray
    y_T: np.ndarray
    J: np.ndarray
    energy_integral: np.ndarray
    torque_integral: np.ndarray
    mean_power: np.ndarray
    mean_energy: np.ndarray
    status: np.ndarray
    ok: np.ndarray
    nfev: np.ndarray
    n_steps: np.ndarray
    n_rejected: np.ndarray
    periods: int
    n_samples: int
    t: np.ndarray | None = None
    y: np.ndarray | None = None
    outputs: np.ndarray | None = None

    @classmethod
    def _fast(cls, **fields: Any) -> "RunResult":
        # the simulator's constructor: every field given, no per-field frozen setattr (hot path)
        r = object.__new__(cls)
        r.__dict__.update(fields)
        return r

    def __len__(self) -> int:
        return self.status.shape[0]

    def message(self, i: int = 0) -> str:
        """The status text of row ``i``."""
        st = int(self.status[i])
        if st == 0 and not self.ok[i]:
            return "The integration finished but the result is not finite."
        return STATUS_MESSAGES[st]

    def series(self, name: str) -> np.ndarray:
        """A sampled output by name, (N, m, width) or (N, m): ``xddot``, ``tau_R``, ``tau_L``,
        ``tau_A``, ``tau`` (the three stacked), ``E``, ``KE``, ``P``, ``F_R``, ``F_L``, ``M_R``,
        ``M_L``, ``tau_B``, ``P_aero`` (units as in :class:`WingbeatResult`)."""
        if self.outputs is None:
            raise FlapgymValueError("this result has no sampled outputs: run with outputs=True")
        if name not in _SERIES:
            raise FlapgymValueError(f"unknown series {name!r}; valid: {sorted(_SERIES)}")
        i, w = _SERIES[name]
        return self.outputs[:, :, i : i + w] if w > 1 else self.outputs[:, :, i]


class Simulator:
    """One insect and set of model options, ready to fly wingbeats with little overhead.

    The environments, the optimizer, the stability analysis and the passive-abdomen study
    hold one of these: the morphology is packed once, and :meth:`run` goes straight to the
    compiled driver (one row: the single-thread path; N rows: one multi-threaded call;
    both run the same per-row code, so a row's numbers do not depend on N).

    ``rtol`` sets the relative tolerance (the absolute ones scale with it); None keeps
    ``options.rtol``. ``n_samples`` is the default samples per wingbeat of :meth:`run`.

    >>> from flapgym import load_gait
    >>> sim = Simulator("monarch")
    >>> g = load_gait("monarch-hover")
    >>> res = sim.run(g.kin(), [0, 0, 0, *g.v0])
    >>> round(float(res.J[0]), 4), bool(res.ok[0])
    (0.0298, True)
    """

    def __init__(self, insect: Insect | str = "monarch", options: ModelOptions | None = None,
                 rtol: float | None = None, n_samples: int = REFERENCE_SAMPLES):
        self.insect = load_insect(insect)
        #: the options as given; ``options`` is them at ``rtol``
        self.base_options = options or ModelOptions()
        self.options = _at_rtol(self.base_options, rtol)
        self.n_samples = _check_samples(n_samples)
        self.ins = pack_insect(self.insect, self.options)
        self.mass = float(self.ins[L.I_M])
        # read-only, as the kernels receive them (flapgym.physics.kernel_io): no view per call
        self._atols = {m: read_only(_model_atol(self.ins, self.options, m)) for m in MODELS.values()}
        self.atol = self._atols[MODEL_PRESCRIBED]
        self._buffers: dict[tuple[int, int, int, bool], tuple[np.ndarray, ...]] = {}

    def _buf(self, periods: int, n_samples: int, n: int, outputs: bool):
        key = (periods, n_samples, n, outputs)
        b = self._buffers.get(key)
        if b is None:
            m = periods * (n_samples - 1) + 1
            b = (np.empty(m), np.empty((m, n)), np.empty((m if outputs else 1, L.O_LEN)))
            self._buffers[key] = b
        return b

    def _run_one(self, mid: int, kin: np.ndarray, y0: np.ndarray, periods: int, n_samples: int, want: bool,
                 fresh: bool, y_end: np.ndarray, scal: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One row through the compiled driver (arguments checked by the caller): fills ``y_end``
        and ``scal``; returns the sample grids (new arrays if ``fresh``, else the simulator's
        buffers)."""
        ns = y0.shape[0]
        if fresh:
            m = periods * (n_samples - 1) + 1
            tg, yg, og = np.empty(m), np.empty((m, ns)), np.empty((m if want else 1, L.O_LEN))
        else:
            tg, yg, og = self._buf(periods, n_samples, ns, want)
        T = 1.0 / kin[L.K_F]
        run_wingbeats(mid, kin, self.ins, y0, T, periods, n_samples, self.options.rtol, self._atols[mid], T / 40.0,
                      self.options.max_steps, W1, W2, want, tg, yg, og, y_end, scal)
        return tg, yg, og

    def run(self, kins: np.ndarray, states: np.ndarray, *, periods: int = 1, n_samples: int | None = None,
            objective: bool = True, outputs: bool = False, wind: np.ndarray | Sequence[float] | None = None,
            model: str | None = None) -> RunResult:
        """Fly ``periods`` wingbeats of each row of ``kins`` from the matching row of ``states``.

        ``kins``: (N, KIN_LEN) rows of any kinematics' ``.kin()``, or one row (KIN_LEN,).
        ``states``: (N, 6) or (6,) = (x, xdot) inertial; (N, 8) = (x, xdot, theta_A,
        theta_A') for ``model="passive"`` (the kinematics carry the spring-damper law);
        (N, 21) = (x, xdot, R, W, theta) for ``model="free"`` (:mod:`flapgym.sim.free` builds
        them; theta zero; no wind); (N, 23) = the same and theta_A, theta_A' for
        ``model="free-passive"`` (the kinematics carry the spring-damper law);
        (N, 42) = (x, xdot, Psi) for ``model="variational"`` (or ``"variational-plain"``,
        without saltation), which gives ``y_T`` only (no objective). ``n_samples``
        points per wingbeat for the objective's trapezoid (default: the simulator's).
        ``objective=False`` integrates the trajectory only (J etc. NaN). ``outputs=True``
        also returns the sampled grid. ``model`` None flies ``options.body``. ``wind``: None or (N, 3)/(3,) m/s NED, constant
        over the run: the flight is the wind-free flight of the air-relative state
        ``u = xdot - w`` shifted back, x(t) = x_u(t) + w t, so x_T, v_T, y and the energy
        integral (hence J) are converted to the inertial frame exactly (the body-relative
        part positions are T-periodic):
        ``int E dt = int E_u dt + m w.(x_u(T) - x_u(0)) + m |w|^2 T / 2 - m g w_z T^2 / 2``.
        """
        return self._run(kins, states, periods, n_samples, objective, outputs, wind, model, False)

    def _run(self, kins, states, periods, n_samples, objective, outputs, wind, model, reuse) -> RunResult:
        # reuse: a single row's grids are the simulator's buffers (overwritten by the next call)
        if model is None:
            model = self.options.body
        mid = MODELS.get(model)
        if mid is None:
            raise FlapgymValueError(f"model must be one of {sorted(MODELS)}, got {model!r}")
        kins = np.asarray(kins, dtype=float)
        states = np.asarray(states, dtype=float)
        if kins.ndim == 1:
            kins = kins[None]
        if states.ndim == 1:
            states = states[None]
        N = kins.shape[0]
        ns = MODEL_STATE_SIZE[mid]
        if kins.shape[1:] != (L.KIN_LEN,):
            raise FlapgymValueError(f"kins must have shape (N, {L.KIN_LEN}) or ({L.KIN_LEN},), got {kins.shape}")
        if states.shape != (N, ns):
            raise FlapgymValueError(f"states must have shape ({N}, {ns}) for model={model!r}, got {states.shape}")
        n_samples = self.n_samples if n_samples is None else _check_samples(n_samples)
        if periods != 1:
            periods = _check_periods(periods, n_samples)
        want = bool(objective) and mid != MODEL_VARIATIONAL and mid != MODEL_VARIATIONAL_PLAIN
        outputs = bool(outputs)
        if wind is not None and (mid == MODEL_FREE or mid == MODEL_FREE_PASSIVE):
            # the energy's frame change below assumes body-relative parts periodic in time
            raise FlapgymValueError("wind is not supported with model='free' (give the air-relative velocity instead)")
        if wind is not None:
            wind = np.asarray(wind, dtype=float)
            if wind.shape == (3,):
                wind = wind[None]  # broadcasts over the rows
            if wind.shape not in ((N, 3), (1, 3)) or not np.isfinite(wind).all():
                raise FlapgymValueError(f"wind must be None or finite with shape (3,) or ({N}, 3) (m/s), got {wind.shape}")
            y0s = states.copy()
            y0s[:, 3:6] -= wind
        else:
            y0s = np.ascontiguousarray(states)
        kins = np.ascontiguousarray(kins)
        rtol, ms = self.options.rtol, self.options.max_steps
        atol = self._atols[mid]
        y_end = np.empty((N, ns))
        scal = np.empty((N, S_LEN))
        t = y = outs = None
        if N == 1:
            tg, yg, og = self._run_one(mid, kins[0], y0s[0], periods, n_samples, want, outputs and not reuse,
                                       y_end[0], scal[0])
            if outputs:
                t, y, outs = tg[None], yg[None], og[None]
            y_first = yg[n_samples - 1][None] if wind is not None else None
        else:
            h0s = (1.0 / kins[:, L.K_F]) / 40.0
            atols = np.broadcast_to(atol, (N, ns))
            if outputs:
                m = periods * (n_samples - 1) + 1
                t, y, outs = np.empty((N, m)), np.empty((N, m, ns)), np.empty((N, m if want else 1, L.O_LEN))
            else:
                t, y, outs = np.empty((1, 1)), np.empty((1, 1, ns)), np.empty((1, 1, L.O_LEN))
            y_first = np.empty((N, ns))
            run_rows(mid, kins, self.ins, y0s, periods, n_samples, rtol, atols, h0s, ms, W1, W2, want,
                     outputs, t, y, outs, y_end, y_first, scal)
            if not outputs:
                t = y = outs = None
        eint = scal[:, S_EINT]
        tint = scal[:, S_TINT]
        J = scal[:, S_J]
        meane = scal[:, S_MEANE]
        x_T = y_end[:, :3]
        v_T = y_end[:, 3:6]
        if wind is not None:
            # the air-frame run shifted back (the order of operations is fixed: the goldens pin it)
            T1 = 1.0 / kins[:, L.K_F]
            Tw = periods * T1 if periods != 1 else T1
            m = self.mass
            ww = (wind * wind).sum(1)
            wz = wind[:, 2]
            eint = eint + m * (wind * (y_first[:, :3] - y0s[:, :3])).sum(1) + 0.5 * m * ww * T1 \
                - 0.5 * m * G * wz * T1 * T1
            J = objective_J(eint, tint)
            if periods == 1:
                meane = eint / T1 if want else meane
            else:
                meane = meane + (m * (wind * (y_end[:, :3] - y0s[:, :3])).sum(1) + 0.5 * m * ww * Tw
                                 - 0.5 * m * G * wz * Tw * Tw) / Tw
            y_end[:, :3] += wind * Tw[:, None]
            y_end[:, 3:6] += wind
            if y is not None:
                y[:, :, :3] += wind[:, None, :] * t[:, :, None]
                y[:, :, 3:6] += wind[:, None, :]
        counts = scal[:, S_STATUS : S_NREJ + 1].astype(np.int64)
        if wind is None:
            ok = scal[:, S_OK] == 1.0
        else:
            ok = (counts[:, 0] == 0) & np.isfinite(y_end).all(axis=1)
            if want:
                ok &= np.isfinite(eint) & np.isfinite(tint)
        return RunResult._fast(
            x_T=x_T, v_T=v_T, y_T=y_end, J=J, energy_integral=eint, torque_integral=tint,
            mean_power=scal[:, S_MEANP], mean_energy=meane, status=counts[:, 0], ok=ok,
            nfev=counts[:, 1], n_steps=counts[:, 2], n_rejected=counts[:, 3], periods=periods,
            n_samples=n_samples, t=t, y=y, outputs=outs if (outputs and want) else None,
        )

    def flow(self, kin: np.ndarray, y0: np.ndarray, t0: float, T: float, *, model: str = "prescribed",
             t_eval: np.ndarray | None = None) -> tuple[int, np.ndarray, np.ndarray, int]:
        """Integrate ``model`` over [t0, t0 + T] from ``y0`` (any phase t0; no objective).

        The stability analysis's primitive (a wingbeat that starts mid-cycle, the
        fundamental matrix at chosen times). ``t_eval`` (m,) times in [t0, t0 + T] for the
        dense output. Returns (status, y(t0 + T), y at t_eval (m, n), right-hand-side
        evaluations); :data:`STATUS_MESSAGES` gives the status text.
        """
        mid = MODELS.get(model)
        if mid is None:
            raise FlapgymValueError(f"model must be one of {sorted(MODELS)}, got {model!r}")
        y0 = np.ascontiguousarray(y0, dtype=float)
        n = y0.shape[0]
        if y0.shape != (MODEL_STATE_SIZE[mid],):
            raise FlapgymValueError(f"y0 must have shape ({MODEL_STATE_SIZE[mid]},) for model={model!r}, got {y0.shape}")
        te = np.empty(0) if t_eval is None else np.ascontiguousarray(t_eval, dtype=float)
        ye = np.empty((te.shape[0], n))
        y_end = np.empty(n)
        status, nfev, _, _ = dp5(mid, kin, self.ins, float(t0), float(t0 + T), y0, self.options.rtol,
                                 self._atols[mid], T / 40.0, self.options.max_steps, te, ye, y_end)
        return int(status), y_end, ye, int(nfev)

    def wingbeat(self, kin: np.ndarray, y0: Sequence[float], *, periods: int = 1,
                 n_samples: int = REFERENCE_SAMPLES, outputs: bool = True,
                 copy: bool = True) -> dict[str, Any]:
        """Fly ``periods`` wingbeats of kinematics ``kin`` from state ``y0`` = (x, xdot).

        A dict view of :meth:`run` for one row: ``y_T`` (6,), the scalars ``J``,
        ``energy_integral``, ``torque_integral``, ``mean_power``, ``mean_energy`` (NaN
        when ``outputs=False``), ``status``, ``nfev``, ``n_steps``, ``n_rejected``, and the
        arrays ``t``, ``y`` (m, 6), ``outs`` (m, O_LEN) (None when ``outputs=False``).
        ``copy=False`` returns the simulator's buffers for the arrays (overwritten by the
        next call).
        """
        # the same compiled call as run()'s single row, without building a RunResult: the
        # per-call Python cost matters here (`flapgym bench`, the optimizer's inner loop)
        kin = np.asarray(kin, dtype=float)
        y0 = np.asarray(y0, dtype=float)
        if kin.shape != (L.KIN_LEN,) or y0.shape != (6,):
            raise FlapgymValueError(f"kin must have shape ({L.KIN_LEN},) and y0 (6,), got {kin.shape} and {y0.shape}")
        n_samples = _check_samples(n_samples)
        if periods != 1:
            periods = _check_periods(periods, n_samples)
        outputs = bool(outputs)
        y_end = np.empty(6)
        scal = np.empty(S_LEN)
        tg, yg, og = self._run_one(MODEL_PRESCRIBED, kin, y0, periods, n_samples, outputs, bool(copy), y_end, scal)
        return {
            "y_T": y_end,
            "J": float(scal[S_J]),
            "energy_integral": float(scal[S_EINT]),
            "torque_integral": float(scal[S_TINT]),
            "mean_power": float(scal[S_MEANP]),
            "mean_energy": float(scal[S_MEANE]),
            "status": int(scal[S_STATUS]),
            "nfev": int(scal[S_NFEV]),
            "n_steps": int(scal[S_NACC]),
            "n_rejected": int(scal[S_NREJ]),
            "t": tg,
            "y": yg,
            "outs": og if outputs else None,
        }


def objective_J(energy_integral: Any, torque_integral: Any) -> Any:
    """J of eq 19 from its two integrals (floats or arrays): ``w1 |int E dt| + w2 |int ||tau|| dt|``
    with w1 = 1e4, w2 = 1e3 (paper Table 1). The compiled driver's own definition."""
    return _objective.py_func(energy_integral, torque_integral)


def objective_terms(energy_integral: Any, torque_integral: Any) -> tuple[Any, Any]:
    """The two weighted terms of eq 19, ``(w1 int E dt, w2 int ||tau|| dt)`` (signed):
    ``J = |a| + |b|``. For solvers that treat the two absolute values separately (and
    scale gradients of the integrals the same way)."""
    return W1 * energy_integral, W2 * torque_integral


def _check_samples(n_samples: Any) -> int:
    if not (isinstance(n_samples, (int, np.integer)) and 2 <= n_samples <= MAX_SAMPLES):
        raise FlapgymValueError(f"n_samples must be an integer in [2, {MAX_SAMPLES}], got {n_samples!r}")
    return int(n_samples)


def _check_periods(periods: Any, n_samples: int) -> int:
    if not (isinstance(periods, (int, np.integer)) and 1 <= periods <= MAX_PERIODS):
        raise FlapgymValueError(f"periods must be an integer in [1, {MAX_PERIODS}], got {periods!r}")
    if periods * n_samples > MAX_SAMPLE_POINTS:
        raise FlapgymValueError(f"periods x n_samples must be at most {MAX_SAMPLE_POINTS} samples, "
                                f"got {periods} x {n_samples}")
    return int(periods)


def simulate(
    insect: Insect | str | None,
    gait: Any,
    *,
    periods: int = 1,
    abdomen: bool | str = True,
    n_samples: int = REFERENCE_SAMPLES,
    options: ModelOptions = ModelOptions(),
    v0: Sequence[float] | None = None,
    x0: Sequence[float] = (0.0, 0.0, 0.0),
    outputs: bool = True,
    check_bounds: bool = True,
    raise_on_failure: bool = True,
    body: str | None = None,
    R0: Any = None,
    omega0: Sequence[float] | None = None,
    spring: Any = None,
    abdomen0: Sequence[float] | None = None,
) -> WingbeatResult:
    """Simulate ``periods`` wingbeats of ``gait`` flown by ``insect``.

    ``gait`` is a :class:`Gait`, any :class:`Kinematics`, a shipped name or a file.
    ``abdomen=False`` (or ``"fixed"``) holds theta_A at theta_A0; ``"passive"`` makes the abdomen's
    pitch a degree of freedom under the spring-damper ``spring`` = (k, c, tau_0) (default: the
    paper's fit of a published monarch gait, :func:`fitted_spring`; docs/passive.md), from
    ``abdomen0`` = (theta_A, theta_A') or the gait's abdomen law at t = 0, with either thorax
    model (``model="passive"`` or ``"free-passive"``). ``v0`` overrides the gait's initial
    velocity. ``n_samples`` points per wingbeat (1001 is the paper's reference grid).
    ``outputs=False`` skips the sampled torques and energy (trajectory only, faster).
    ``body`` (``"prescribed"`` or ``"free"``; None: ``options.body``) chooses the thorax model;
    with ``"free"``, ``R0`` (3x3, thorax to inertial) and ``omega0`` (rad/s, thorax frame)
    override the initial attitude and rate that the gait's thorax law gives
    (docs/model.md, Free thorax); a gait that carries an ``orbit`` (a free trim of ``flapgym
    optimize --body free``) starts on that orbit's R0 and omega0 instead.
    """
    if body is not None:
        _check_choice("body", body, BODIES)
        options = dataclasses.replace(options, body=body)
    free = options.body == "free"
    if not free and (R0 is not None or omega0 is not None):
        raise FlapgymValueError("R0 and omega0 set the free thorax's initial state: they need body='free'")
    if isinstance(abdomen, str):
        _check_choice("abdomen", abdomen, ABDOMENS)
    elif not isinstance(abdomen, (bool, np.bool_)):
        raise FlapgymValueError(f"abdomen must be True, False or one of {', '.join(ABDOMENS)}, got {abdomen!r}")
    passive = abdomen == "passive"
    if not passive and (spring is not None or abdomen0 is not None):
        raise FlapgymValueError("spring and abdomen0 set the passive abdomen: they need abdomen='passive'")
    ins_obj, k = resolve(insect, gait, allow_out_of_bounds=not check_bounds)
    if not (isinstance(n_samples, (int, np.integer)) and 3 <= n_samples <= MAX_SAMPLES):
        raise FlapgymValueError(f"n_samples must be an integer in [3, {MAX_SAMPLES}], got {n_samples!r}")
    _check_periods(periods, int(n_samples))
    if (abdomen == "fixed") if isinstance(abdomen, str) else not abdomen:
        k = k.without_abdomen()
    kin = k.kin()
    if passive:
        kin = with_spring(kin, fitted_spring(gait if isinstance(gait, str) else k) if spring is None else spring)
        spring = tuple(float(kin[i]) for i in (L.K_SPRING_K, L.K_SPRING_C, L.K_SPRING_T0))
        if abdomen0 is None:
            from flapgym.physics.kinematics import angles_of

            a = angles_of(kin, 0.0)
            abdomen0 = (float(a[12]), float(a[13]))
        a0 = np.asarray(abdomen0, dtype=float)
        if a0.shape != (2,) or not np.all(np.isfinite(a0)):
            raise FlapgymValueError(f"abdomen0 must be 2 finite numbers (theta_A rad, theta_A' rad/s), got {abdomen0!r}")
    v0a = np.asarray(k.v0 if v0 is None else v0, dtype=float)
    if v0a.shape != (3,) or not np.all(np.isfinite(v0a)):
        raise FlapgymValueError(f"v0 must be 3 finite numbers (m/s), got {v0!r}")
    orbit = getattr(k, "orbit", None) if free else None
    orbit_used = orbit is not None and R0 is None and omega0 is None
    if free:
        from flapgym.sim.free import initial_free_state

        if orbit_used:  # a free trim's gait starts on its orbit (docs/free_flight.md, Trim)
            R0, omega0 = orbit.R, orbit.omega0
        y0 = initial_free_state(kin, x0, v0a, R0, omega0, passive=passive, abdomen0=abdomen0)
    else:
        y0 = np.concatenate([np.asarray(x0, dtype=float), v0a] + ([a0] if passive else []))
    periods = int(periods)
    model = ("free-passive" if passive else "free") if free else ("passive" if passive else "prescribed")
    res = Simulator(ins_obj, options).run(kin, y0, periods=periods, n_samples=int(n_samples),
                                          objective=outputs, outputs=True, model=model)
    status = int(res.status[0])
    if status != 0 and raise_on_failure:
        raise SimulationError(f"simulation failed: {STATUS_MESSAGES[status]}")
    x_f = k.target if hasattr(k, "target") else np.zeros(3)
    iT = n_samples - 1
    settings = options.to_dict()
    settings.update(abdomen=abdomen, n_samples=int(n_samples), insect=ins_obj.name,
                    gait=getattr(k, "name", "") or "", kinematics=type(k).__name__)
    if isinstance(k, Gait) and not k.symmetric:  # the left-right differences flown (docs/model.md, Kinematics)
        settings["wing_differences"] = {n: getattr(k, n) for n in DIFF_NAMES}
    if passive:
        settings["spring"] = dict(zip(("k", "c", "tau_0"), spring))
    if free:
        settings["initial_attitude"] = ("the gait's orbit" if orbit_used else
                                        "given" if R0 is not None or omega0 is not None else "the gait's thorax law at t = 0")
        if orbit is not None:
            settings["orbit_options"] = {"thorax_row": orbit.thorax_row, "body_rate_frame": orbit.body_rate_frame}
    if isinstance(k, Gait) and not check_bounds and k.violations(ins_obj.f_n):
        settings["out_of_bounds"] = k.violations(ins_obj.f_n)  # an experiment outside Table 1: said in the result
    thA = thAd = None
    t_grid, y_grid = res.t[0], res.y[0]
    if outputs and status == 0:
        from flapgym.physics.kinematics import abdomen_angle

        thA, thAd = abdomen_angle(kin, t_grid)
        if passive:
            thA, thAd = y_grid[:, -2].copy(), y_grid[:, -1].copy()  # the state's (theta_A, theta_A' last)
    if free:
        from flapgym.sim.free import state_parts

        sp = state_parts(y_grid)
        R_grid, om_grid = sp["R"], sp["omega"]
    else:
        R_grid, om_grid = _thorax_law(kin, t_grid)
    return WingbeatResult(
        t=t_grid,
        x=y_grid[:, :3],
        v=y_grid[:, 3:6],
        outputs=res.outputs[0] if outputs and status == 0 else None,
        x_T=res.x_T[0],
        v_T=res.v_T[0],
        J=float(res.J[0]),
        energy_integral=float(res.energy_integral[0]),
        torque_integral=float(res.torque_integral[0]),
        dx=y_grid[iT, :3] - y_grid[0, :3] - x_f,
        dv=y_grid[iT, 3:6] - y_grid[0, 3:6],
        mean_power=float(res.mean_power[0]),
        mean_energy=float(res.mean_energy[0]),
        periods=periods,
        status=status,
        message=STATUS_MESSAGES[status],
        nfev=int(res.nfev[0]),
        n_steps=int(res.n_steps[0]),
        n_rejected=int(res.n_rejected[0]),
        settings=settings,
        theta_A=thA,
        theta_A_dot=thAd,
        R=R_grid,
        omega=om_grid,
    )


def _thorax_law(kin: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The prescribed thorax's R (m, 3, 3) and W (m, 3) at times t (eq 7: pitch theta_B(t) about e2)."""
    from flapgym.physics.kinematics import angle_series_of

    a = angle_series_of(kin, t)
    c, s = np.cos(a[:, 9]), np.sin(a[:, 9])
    z, o = np.zeros_like(c), np.ones_like(c)
    R = np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)
    W = np.stack([z, a[:, 10], z], -1)
    return R, W


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Scalars of N gaits simulated together (one row each)."""

    x_T: np.ndarray
    v_T: np.ndarray
    J: np.ndarray
    energy_integral: np.ndarray
    torque_integral: np.ndarray
    mean_power: np.ndarray
    mean_energy: np.ndarray
    status: np.ndarray
    nfev: np.ndarray


def simulate_batch(
    insect: Insect | str,
    kins: np.ndarray,
    v0s: np.ndarray,
    *,
    periods: int = 1,
    n_samples: int = REFERENCE_SAMPLES,
    options: ModelOptions = ModelOptions(),
    objective: bool = True,
    x0s: np.ndarray | None = None,
) -> BatchResult:
    """N gaits in one compiled, multi-threaded call.

    ``kins`` (N, KIN_LEN) kinematics arrays (``Gait.kin()`` rows), ``v0s`` (N, 3).
    ``objective=False`` integrates the trajectories only. Row i equals
    ``simulate(insect, gait_i)`` exactly (with ``options.body == "free"``, the free thorax from
    each gait's thorax law at t = 0, as ``simulate(..., body="free")``).
    """
    kins = np.asarray(kins, dtype=float)
    v0s = np.asarray(v0s, dtype=float)
    if kins.ndim != 2 or kins.shape[1] != L.KIN_LEN:
        raise FlapgymValueError(f"kins must have shape (N, {L.KIN_LEN}), got {kins.shape}")
    N = kins.shape[0]
    if v0s.shape != (N, 3):
        raise FlapgymValueError(f"v0s must have shape ({N}, 3), got {v0s.shape}")
    x0s = np.zeros((N, 3)) if x0s is None else np.asarray(x0s, dtype=float)
    if options.body == "free":
        from flapgym.sim.free import initial_free_state

        states = np.stack([initial_free_state(kins[i], x0s[i], v0s[i]) for i in range(N)]) if N else np.zeros((0, 21))
    else:
        states = np.hstack([x0s, v0s])
    r = Simulator(insect, options).run(kins, states, periods=periods, n_samples=n_samples, objective=objective)
    return BatchResult(
        x_T=r.x_T, v_T=r.v_T, J=r.J, energy_integral=r.energy_integral, torque_integral=r.torque_integral,
        mean_power=r.mean_power, mean_energy=r.mean_energy, status=r.status, nfev=r.nfev,
    )
