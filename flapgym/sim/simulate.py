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
from flapgym.model.gait import Gait, load_gait
from flapgym.model.insect import (
    BODY_RATE_FRAMES, WING_CENTROIDS, Insect, _check_choice, load_insect, monarch,
)
from flapgym.physics import layout as L
from flapgym.sim.core import (
    S_EINT, S_J, S_LEN, S_MEANE, S_MEANP, S_NACC, S_NFEV, S_NREJ, S_STATUS, S_TINT,
    run_batch, run_wingbeats,
)
from flapgym.sim.integrate import STATUS_MESSAGES
from flapgym.sim.models import MODEL_PRESCRIBED

__all__ = [
    "ModelOptions",
    "Kinematics",
    "WingbeatResult",
    "SpringDamper",
    "simulate",
    "simulate_batch",
    "Simulator",
    "BatchResult",
    "pack_insect",
    "resolve",
    "W1",
    "W2",
    "REFERENCE_SAMPLES",
]

W1, W2 = 1e4, 1e3
REFERENCE_SAMPLES = 1001
_L_MONARCH = monarch().l


@dataclass(frozen=True)
class ModelOptions:
    """Model and numerical options. The defaults reproduce the paper.

    - ``body_rate_frame``: ``"paper"`` uses eq 14 as printed (``Q_R W``); ``"consistent"``
      uses ``Q_R^T W`` (SPEC 5, known issue).
    - ``wing_centroid``: ``"paper"`` (halved spanwise centroid) or ``"physical"`` (SPEC 3).
    - ``n_stations``: blade-element stations on [0, l], both ends included, plain sum.
    - ``rtol``; absolute tolerances ``atol_x`` (m) and ``atol_v`` (m/s) for the monarch,
      scaled by wing length for other insects.
    """

    body_rate_frame: str = "paper"
    wing_centroid: str = "paper"
    n_stations: int = 50
    rtol: float = 2e-7
    atol_x: float = 2e-9
    atol_v: float = 2e-7
    max_steps: int = 200_000

    def __post_init__(self) -> None:
        _check_choice("body_rate_frame", self.body_rate_frame, BODY_RATE_FRAMES)
        _check_choice("wing_centroid", self.wing_centroid, WING_CENTROIDS)
        if not (isinstance(self.n_stations, (int, np.integer)) and 2 <= self.n_stations <= 2000):
            raise FlapgymValueError(f"n_stations must be an integer in [2, 2000], got {self.n_stations!r}")
        for k in ("rtol", "atol_x", "atol_v"):
            v = getattr(self, k)
            if not (math.isfinite(v) and 0 < v < 1):
                raise FlapgymValueError(f"{k} must be in (0, 1), got {v!r}")

    def tight(self, rtol: float = 1e-10) -> "ModelOptions":
        """The same model at a tight tolerance (reference solutions)."""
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
    a[L.I_AERO] = L.AERO_MONARCH if insect.aero.kind == "monarch" else L.AERO_SINUSOIDAL
    a[L.I_CT], a[L.I_CD0], a[L.I_CDPI2] = insect.aero.C_T, insect.aero.C_D0, insect.aero.C_Dpi2
    a[L.I_BODYRATE] = 0.0 if options.body_rate_frame == "paper" else 1.0
    a[L.I_L] = insect.l
    a[L.I_NST] = n
    a[L.I_LSCALE] = insect.l / _L_MONARCH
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
    (wing frames), ``tau_B`` body-holding torque, ``P_aero`` aerodynamic power.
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
        if self.outputs is not None and self.theta_A is not None:
            sd = self.spring_damper()
            d["spring_damper"] = {k: (None if not math.isfinite(v) else v) for k, v in sd.to_dict().items()}
        d["settings"] = self.settings
        from flapgym import __version__

        d["flapgym_version"] = __version__
        return d


def resolve(insect: Insect | str | None, gait: Any) -> tuple[Insect, Any]:
    """Insect and kinematics from names, paths or objects; the gait's own insect by default."""
    from flapgym.model.gait import gait_insect

    gait_ins = gait_insect(gait) if isinstance(gait, str) else None
    k = load_gait(gait) if isinstance(gait, str) or not hasattr(gait, "kin") else gait
    if insect is None:
        insect = gait_ins or "monarch"
    ins_obj = load_insect(insect)
    if gait_ins is not None and isinstance(insect, str) and insect in ("monarch", "hawkmoth", "bumblebee", "fruitfly") and insect != gait_ins:
        raise FlapgymValueError(
            f"gait {gait!r} belongs to the {gait_ins}; it contradicts --insect {insect!r} "
            f"(omit --insect, or give a gait file)"
        )
    return ins_obj, k


class Simulator:
    """One insect and set of model options, ready to fly wingbeats with little overhead.

    The environments and the optimizer hold one of these: the morphology is packed
    once, and :meth:`wingbeat` goes straight to the compiled driver. All results are
    identical to :func:`simulate`'s.

    >>> sim = Simulator("monarch")
    >>> g = flapgym.load_gait("monarch-hover")
    >>> out = sim.wingbeat(g.kin(), [0, 0, 0, *g.v0])
    >>> round(out["J"], 4)
    0.0298
    """

    def __init__(self, insect: Insect | str = "monarch", options: ModelOptions | None = None):
        self.insect = load_insect(insect)
        self.options = options or ModelOptions()
        self.ins = pack_insect(self.insect, self.options)
        self.atol = _atol(self.ins, self.options)
        self._buffers: dict[tuple[int, int, bool], tuple[np.ndarray, ...]] = {}

    def _buf(self, periods: int, n_samples: int, outputs: bool):
        key = (periods, n_samples, outputs)
        b = self._buffers.get(key)
        if b is None:
            m = periods * (n_samples - 1) + 1
            b = (np.empty(m), np.empty((m, 6)), np.empty((m if outputs else 1, L.O_LEN)), np.empty(6), np.empty(S_LEN))
            self._buffers[key] = b
        return b

    def wingbeat(self, kin: np.ndarray, y0: Sequence[float], *, periods: int = 1,
                 n_samples: int = REFERENCE_SAMPLES, outputs: bool = True,
                 copy: bool = True) -> dict[str, Any]:
        """Fly ``periods`` wingbeats of kinematics ``kin`` from state ``y0`` = (x, xdot).

        Returns a dict: ``y_T`` (6,), the scalars ``J``, ``energy_integral``,
        ``torque_integral``, ``mean_power``, ``mean_energy`` (NaN when
        ``outputs=False``), ``status``, ``nfev``, and the arrays ``t``, ``y`` (m, 6),
        ``outs`` (m, O_LEN) (copies unless ``copy=False``, in which case they are
        overwritten by the next call).
        """
        y0 = np.ascontiguousarray(y0, dtype=float)
        t_grid, y_grid, outs, y_end, scal = self._buf(int(periods), int(n_samples), bool(outputs))
        T = 1.0 / kin[L.K_F]
        run_wingbeats(MODEL_PRESCRIBED, kin, self.ins, y0, T, int(periods), int(n_samples),
                      self.options.rtol, self.atol, T / 40.0, self.options.max_steps, W1, W2,
                      bool(outputs), t_grid, y_grid, outs, y_end, scal)
        c = np.copy if copy else (lambda a: a)
        return {
            "y_T": y_end.copy(),
            "J": float(scal[S_J]),
            "energy_integral": float(scal[S_EINT]),
            "torque_integral": float(scal[S_TINT]),
            "mean_power": float(scal[S_MEANP]),
            "mean_energy": float(scal[S_MEANE]),
            "status": int(scal[S_STATUS]),
            "nfev": int(scal[S_NFEV]),
            "n_steps": int(scal[S_NACC]),
            "n_rejected": int(scal[S_NREJ]),
            "t": c(t_grid),
            "y": c(y_grid),
            "outs": c(outs) if outputs else None,
        }


def simulate(
    insect: Insect | str | None,
    gait: Any,
    *,
    periods: int = 1,
    abdomen: bool = True,
    n_samples: int = REFERENCE_SAMPLES,
    options: ModelOptions = ModelOptions(),
    v0: Sequence[float] | None = None,
    x0: Sequence[float] = (0.0, 0.0, 0.0),
    outputs: bool = True,
    check_bounds: bool = True,
    raise_on_failure: bool = True,
) -> WingbeatResult:
    """Simulate ``periods`` wingbeats of ``gait`` flown by ``insect``.

    ``gait`` is a :class:`Gait`, any :class:`Kinematics`, a shipped name or a file.
    ``abdomen=False`` holds theta_A at theta_A0. ``v0`` overrides the gait's initial
    velocity. ``n_samples`` points per wingbeat (1001 is the paper's reference grid).
    ``outputs=False`` skips the sampled torques and energy (trajectory only, faster).
    """
    ins_obj, k = resolve(insect, gait)
    if periods < 1 or int(periods) != periods:
        raise FlapgymValueError(f"periods must be an integer >= 1, got {periods!r}")
    if n_samples < 3 or int(n_samples) != n_samples:
        raise FlapgymValueError(f"n_samples must be an integer >= 3, got {n_samples!r}")
    if check_bounds and isinstance(k, Gait):
        k.check(ins_obj.f_n)
    if not abdomen:
        k = k.without_abdomen()
    kin = k.kin()
    v0a = np.asarray(k.v0 if v0 is None else v0, dtype=float)
    if v0a.shape != (3,) or not np.all(np.isfinite(v0a)):
        raise FlapgymValueError(f"v0 must be 3 finite numbers (m/s), got {v0!r}")
    y0 = np.concatenate([np.asarray(x0, dtype=float), v0a])
    periods = int(periods)
    out = Simulator(ins_obj, options).wingbeat(kin, y0, periods=periods, n_samples=int(n_samples), outputs=outputs)
    status = out["status"]
    if status != 0 and raise_on_failure:
        raise SimulationError(f"simulation failed: {STATUS_MESSAGES[status]}")
    x_f = k.target if hasattr(k, "target") else np.zeros(3)
    iT = n_samples - 1
    settings = options.to_dict()
    settings.update(abdomen=abdomen, n_samples=int(n_samples), insect=ins_obj.name,
                    gait=getattr(k, "name", "") or "", kinematics=type(k).__name__)
    thA = thAd = None
    t_grid, y_grid = out["t"], out["y"]
    if outputs and status == 0:
        from flapgym.physics.kinematics import abdomen_angle

        thA, thAd = abdomen_angle(kin, t_grid)
    return WingbeatResult(
        t=t_grid,
        x=y_grid[:, :3],
        v=y_grid[:, 3:],
        outputs=out["outs"] if outputs and status == 0 else None,
        x_T=out["y_T"][:3],
        v_T=out["y_T"][3:],
        J=out["J"],
        energy_integral=out["energy_integral"],
        torque_integral=out["torque_integral"],
        dx=y_grid[iT, :3] - y_grid[0, :3] - x_f,
        dv=y_grid[iT, 3:] - y_grid[0, 3:],
        mean_power=out["mean_power"],
        mean_energy=out["mean_energy"],
        periods=periods,
        status=status,
        message=STATUS_MESSAGES[status],
        nfev=out["nfev"],
        n_steps=out["n_steps"],
        n_rejected=out["n_rejected"],
        settings=settings,
        theta_A=thA,
        theta_A_dot=thAd,
    )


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
    ``simulate(insect, gait_i)`` exactly.
    """
    ins_obj = load_insect(insect)
    ins = pack_insect(ins_obj, options)
    kins = np.ascontiguousarray(kins, dtype=float)
    v0s = np.ascontiguousarray(v0s, dtype=float)
    if kins.ndim != 2 or kins.shape[1] != L.KIN_LEN:
        raise FlapgymValueError(f"kins must have shape (N, {L.KIN_LEN}), got {kins.shape}")
    N = kins.shape[0]
    if v0s.shape != (N, 3):
        raise FlapgymValueError(f"v0s must have shape ({N}, 3), got {v0s.shape}")
    x0s = np.zeros((N, 3)) if x0s is None else np.asarray(x0s, dtype=float)
    y0s = np.ascontiguousarray(np.hstack([x0s, v0s]))
    atol = _atol(ins, options)
    atols = np.tile(atol, (N, 1))
    h0s = (1.0 / kins[:, L.K_F]) / 40.0
    y_ends = np.empty((N, 6))
    scals = np.empty((N, S_LEN))
    run_batch(MODEL_PRESCRIBED, kins, ins, y0s, int(periods), int(n_samples), options.rtol, atols,
              h0s, options.max_steps, W1, W2, bool(objective), y_ends, scals)
    return BatchResult(
        x_T=y_ends[:, :3], v_T=y_ends[:, 3:], J=scals[:, S_J], energy_integral=scals[:, S_EINT],
        torque_integral=scals[:, S_TINT], mean_power=scals[:, S_MEANP], mean_energy=scals[:, S_MEANE],
        status=scals[:, S_STATUS].astype(int), nfev=scals[:, S_NFEV].astype(int),
    )
