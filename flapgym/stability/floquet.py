"""Floquet evaluator and periodic-orbit finder (paper section 4, eqs 22-31).

:func:`floquet` evaluates the Floquet multipliers of one wingbeat of any gait (the
paper's Table 1/3 gaits, optimizer results, RL gaits, the live-monarch kinematics);
:func:`find_orbit` finds the initial velocity of the gait's periodic orbit by Newton
shooting with the variational Jacobian. Both return result objects with ``status`` and
``message`` instead of raising on unstable or diverging orbits.

Conventions (paper section 4.1): the state is (shifted position, velocity); the
monodromy is ``M = [[I, B], [0, A]]`` because no force depends on position, so three
multipliers are exactly 1 (translations) and the stability lives in the 3x3 velocity
block A. Velocity modes are ordered as in eqs 27-31: the two longitudinal (x-z) modes
by decreasing modulus, then the lateral (y) mode. ``mu = ln(rho) / T`` (principal
branch; for a complex pair the real part is ``ln|rho| / T``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.physics import layout as L
from flapgym.sim.shooting import shoot
from flapgym.sim.simulate import ModelOptions, Simulator, resolve
from flapgym.stability.monodromy import (
    FD_RTOL, FD_STEP, METHODS, MonodromyRun, fd_monodromy, flow, variational_monodromy,
)

__all__ = [
    "FloquetResult", "OrbitResult", "floquet", "find_orbit", "analyse_monodromy",
    "EVAL_RTOL", "ORBIT_RTOL", "PERIODIC_TOL", "STATUS",
]

#: Relative tolerance of one Floquet evaluation (the evaluator's default accuracy):
#: the variational multipliers then agree with the rel-1e-12 finite differences to
#: ~1e-5 on the monarch (the simulator's default 2e-7 gives ~1e-3).
EVAL_RTOL = 1e-11
#: The evaluator's tight accuracy, used by the orbit finder.
ORBIT_RTOL = 1e-12
#: |v(T) - v(0)| (m/s) above which a gait is reported as not periodic.
PERIODIC_TOL = 1e-3

STATUS = {
    0: "ok",
    1: "evaluated on a wingbeat that is not a periodic orbit",
    -1: "the simulation failed",
    -2: "the periodic-orbit search did not converge",
}


# ---- orbit finder -----------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class OrbitResult:
    """Periodic orbit of a gait: v0 with v(T) = v(0) (m/s).

    ``residual`` = |v(T) - v(0)| (Euclidean, m/s) at the final v0 and the tight
    accuracy; ``history`` the residual before each Newton update; ``x_drift``
    = x(T) - x(0) (m) over the wingbeat, ``x_f`` the gait's target if any and
    ``x_f_error`` = x_drift - x_f.
    """

    v0: np.ndarray
    converged: bool
    iterations: int
    residual: float
    history: list[float]
    status: int
    message: str
    x_drift: np.ndarray
    x_f: np.ndarray | None = None
    x_f_error: np.ndarray | None = None
    v_start: np.ndarray | None = None
    rtol: float = ORBIT_RTOL

    def to_dict(self) -> dict[str, Any]:
        return {
            "v0": self.v0.tolist(),
            "v_start": None if self.v_start is None else self.v_start.tolist(),
            "converged": self.converged,
            "iterations": self.iterations,
            "residual": self.residual,
            "history": list(self.history),
            "status": self.status,
            "message": self.message,
            "x_drift": self.x_drift.tolist(),
            "x_f": None if self.x_f is None else self.x_f.tolist(),
            "x_f_error": None if self.x_f_error is None else self.x_f_error.tolist(),
            "rtol": self.rtol,
        }


def _vec3(name: str, v: Any) -> np.ndarray:
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise FlapgymValueError(f"{name} must be 3 numbers, got {v!r}") from None
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise FlapgymValueError(f"{name} must be 3 finite numbers, got {v!r}")
    return a


def _prepare(insect: Any, gait: Any, abdomen: bool, allow_out_of_bounds: bool = False):
    ins_obj, k = resolve(insect, gait, allow_out_of_bounds=allow_out_of_bounds)
    if not hasattr(k, "kin"):
        raise FlapgymValueError(f"gait must be a Gait, kinematics with .kin(), a shipped name or a file, got {gait!r}")
    if not abdomen:
        if not hasattr(k, "without_abdomen"):
            raise FlapgymValueError("these kinematics cannot hold the abdomen fixed (no without_abdomen())")
        k = k.without_abdomen()
    kin = np.ascontiguousarray(k.kin(), dtype=float)
    if kin.shape != (L.KIN_LEN,) or not np.all(np.isfinite(kin)) or not kin[L.K_F] > 0:
        raise FlapgymValueError("the kinematics array must be finite with a positive frequency")
    return ins_obj, k, kin


#: The orbit finder's wording of the shooting outcomes (see :data:`flapgym.sim.shooting.MESSAGES`).
_SHOOT_MESSAGES = {
    "map_failed": "the simulation failed at v0 = {z}: {why}",
    "converged": "periodic orbit found: |v(T) - v(0)| = {r:.3g} m/s after {it} Newton iterations",
    "max_iter": "no periodic orbit within {max_iter} Newton iterations: |v(T) - v(0)| = {r:.3g} m/s (tolerance {tol:g})",
    "singular": "the Newton matrix A - I is singular (a velocity multiplier equals 1)",
    "nonfinite_step": "the Newton step is not finite (A - I is singular)",
    "diverged": ("the orbit search diverges: no damped Newton step reduces "
                 "|v(T) - v(0)| = {r:.3g} m/s and the flight leaves |v| <= {limit:g} m/s"),
}


def _newton(sim: Simulator, kin: np.ndarray, v_start: np.ndarray, t0: float,
            tol: float, max_iter: int, v_limit: float = 20.0):
    """Newton shooting (:func:`flapgym.sim.shooting.shoot`) on r(v) = v(T; v) - v with the
    exact Jacobian A - I (A from the variational equation), 8 step halvings (a step
    beyond |v| = ``v_limit`` or whose wingbeat fails is halved) and, when none helps, one
    wingbeat of flight (v <- v(T)), which contracts towards a stable orbit."""

    def resid(v):
        run = variational_monodromy(sim, kin, np.r_[0.0, 0.0, 0.0, v], t0)
        if run.status != 0:
            return None, None, run, run.message
        return run.y_T[3:] - v, run.M[3:, 3:] - np.eye(3), run

    res = shoot(resid, v_start.copy(), tol=tol, max_iter=max_iter, max_halvings=8, limit=v_limit,
                fallback=lambda p: p.data.y_T[3:].copy(), messages=_SHOOT_MESSAGES)
    return res.z, res.point.data, res.iterations, res.history, res.status, res.message


def find_orbit(insect: Any = None, gait: Any = "monarch-hover", *, v0: Sequence[float] | None = None,
               abdomen: bool = True, x_f: Sequence[float] | None = None, tol: float = 1e-10,
               max_iter: int = 20, rtol: float = ORBIT_RTOL, options: ModelOptions | None = None,
               allow_out_of_bounds: bool = False) -> OrbitResult:
    """Initial velocity v0 of the gait's periodic orbit, v(T) = v(0), by Newton shooting.

    Starts from ``v0`` (default: the gait's), uses the variational monodromy (with
    saltation) as the exact Jacobian, and halves steps that do not reduce the residual;
    if no halved step helps, one wingbeat of flight (v <- v(T)) is taken instead.
    ``x_f`` (default: the gait's target, if it has one) is not imposed (only v0 is
    free) but reported against the orbit's x(T) - x(0). Never raises for a diverging
    search: the result's ``status``/``message`` say what happened. A gait outside the
    Table 1 bounds is refused unless ``allow_out_of_bounds`` (flapgym.sim.simulate.resolve).
    """
    ins_obj, k, kin = _prepare(insect, gait, abdomen, allow_out_of_bounds)
    sim = Simulator(ins_obj, options, rtol=rtol)
    vs = _vec3("v0", k.v0 if v0 is None else v0)
    v, run, it, hist, status, msg = _newton(sim, kin, vs, 0.0, tol, max_iter)
    return _orbit_result(k, x_f, v, vs, run, it, hist, status, msg, rtol)


def _orbit_result(k, x_f, v, vs, run, it, hist, status, msg, rtol) -> OrbitResult:
    xf = None
    if x_f is not None:
        xf = _vec3("x_f", x_f)
    elif getattr(k, "x_f", None) is not None:
        xf = np.asarray(k.x_f, dtype=float)
    elif getattr(k, "target", None) is not None and not callable(k.target):
        xf = np.asarray(k.target, dtype=float)
    drift = run.y_T[:3] - run.y0[:3] if run.status == 0 else np.full(3, np.nan)
    return OrbitResult(v0=v, converged=status == 0, iterations=it, residual=hist[-1] if hist else float("nan"),
                       history=hist, status=status, message=msg, x_drift=drift, x_f=xf,
                       x_f_error=None if xf is None else drift - xf, v_start=vs, rtol=rtol)


# ---- analysis of a monodromy --------------------------------------------------------
@dataclass(frozen=True, eq=False)
class FloquetResult:
    """Floquet analysis of one wingbeat (paper eqs 26-31).

    - ``multipliers`` (6,) complex: the three translation multipliers (exactly 1), then
      the velocity modes (longitudinal pair by decreasing modulus, then lateral);
      ``exponents`` (6,) complex ``ln(rho)/T`` (1/s); ``eigenvectors`` (6, 6) unit
      columns v_i of M; ``labels`` per mode ("translation", "longitudinal", "lateral").
    - ``monodromy`` (6, 6), ``T`` (s), ``v0`` (m/s) the start of the analysed wingbeat,
      ``t0`` its start time (s).
    - ``t`` (m,), ``modes`` (6, m, 6) the characteristic solutions delta x_i(t) = Psi(t) v_i
      and ``periodic_parts`` (6, m, 6) p_i(t) = delta x_i(t) exp(-mu_i (t - t0)) (Figs 10, 11, 13).
    - ``slowest_exponent`` max Re(mu) over the velocity modes (the paper's
      max{mu_i | mu_i < 0} when stable), ``slowest_mode`` its index, ``stable``
      (all velocity |rho| < 1).
    - ``orbit_residual`` |v(T) - v(0)| (m/s): the orbit search's (tight accuracy) when
      the orbit was found, else the analysed wingbeat's; ``wingbeat_residual`` always the
      analysed wingbeat's at the evaluation accuracy; ``orbit`` the
      :class:`OrbitResult` when the orbit was searched.
    """

    status: int
    message: str
    method: str
    T: float
    t0: float
    v0: np.ndarray
    monodromy: np.ndarray | None = None
    multipliers: np.ndarray | None = None
    exponents: np.ndarray | None = None
    eigenvectors: np.ndarray | None = None
    labels: tuple[str, ...] = ()
    slowest_exponent: float = float("nan")
    slowest_mode: int = -1
    stable: bool | None = None
    orbit_residual: float = float("nan")
    wingbeat_residual: float = float("nan")
    x_drift: np.ndarray | None = None
    structure_error: float = float("nan")
    t: np.ndarray | None = None
    modes: np.ndarray | None = None
    periodic_parts: np.ndarray | None = None
    trajectory: np.ndarray | None = None
    orbit: OrbitResult | None = None
    warnings: list[str] = field(default_factory=list)
    settings: dict[str, Any] = field(default_factory=dict)
    nfev: int = 0

    @property
    def success(self) -> bool:
        return self.status >= 0

    @property
    def velocity_multipliers(self) -> np.ndarray | None:
        return None if self.multipliers is None else self.multipliers[3:]

    @property
    def translation_multipliers(self) -> np.ndarray | None:
        return None if self.multipliers is None else self.multipliers[:3]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (sampled modes left out)."""
        def pairs(z):
            return None if z is None else [[float(c.real), float(c.imag)] for c in z]

        d: dict[str, Any] = {
            "status": self.status,
            "message": self.message,
            "method": self.method,
            "stable": self.stable,
            "multipliers": pairs(self.multipliers),
            "velocity_multipliers": pairs(self.velocity_multipliers),
            "translation_multipliers": pairs(self.translation_multipliers),
            "multiplier_moduli": None if self.multipliers is None else np.abs(self.multipliers).tolist(),
            "exponents": None if self.exponents is None else self.exponents.real.tolist(),
            "exponents_imag": None if self.exponents is None else self.exponents.imag.tolist(),
            "slowest_exponent": self.slowest_exponent,
            "slowest_mode": self.slowest_mode,
            "labels": list(self.labels),
            "eigenvectors": None if self.eigenvectors is None else
            [[[float(c.real), float(c.imag)] for c in row] for row in self.eigenvectors],
            "monodromy": None if self.monodromy is None else self.monodromy.tolist(),
            "v0": self.v0.tolist(),
            "t0": self.t0,
            "T": self.T,
            "orbit_residual": self.orbit_residual,
            "wingbeat_residual": self.wingbeat_residual,
            "x_drift": None if self.x_drift is None else self.x_drift.tolist(),
            "structure_error": self.structure_error,
            "orbit": None if self.orbit is None else self.orbit.to_dict(),
            "warnings": list(self.warnings),
            "settings": self.settings,
            "nfev": self.nfev,
        }
        from flapgym import __version__

        d["flapgym_version"] = __version__
        return d


def _order_velocity_modes(w: np.ndarray, V: np.ndarray) -> list[int]:
    lat = int(np.argmax(np.abs(V[1, :]) ** 2 / np.maximum(np.sum(np.abs(V) ** 2, axis=0), 1e-300)))
    lon = [i for i in range(3) if i != lat]
    lon.sort(key=lambda i: (-abs(w[i]), -w[i].imag))
    return lon + [lat]


def analyse_monodromy(M: np.ndarray, T: float):
    """(multipliers, exponents, eigenvectors, labels, structure_error) of a 6x6 monodromy.

    The velocity block's eigenpairs (A q = rho q) give M's through p = B q / (rho - 1);
    the translation multipliers are the eigenvalues of the position block (1 to
    rounding). ``structure_error`` = max |M[:3,:3] - I|, |M[3:,:3]| (0 in exact arithmetic).
    """
    M = np.asarray(M, dtype=float)
    A = M[3:, 3:]
    B = M[:3, 3:]
    struct = float(max(np.max(np.abs(M[:3, :3] - np.eye(3))), np.max(np.abs(M[3:, :3]))))
    w, Q = np.linalg.eig(A)
    order = _order_velocity_modes(w, Q)
    rho_t = np.linalg.eigvals(M[:3, :3]).astype(complex)
    mult = np.empty(6, dtype=complex)
    mult[:3] = rho_t
    vec = np.zeros((6, 6), dtype=complex)
    vec[:3, :3] = np.eye(3)
    labels = ["translation"] * 3
    for j, i in enumerate(order):
        rho = complex(w[i])
        q = Q[:, i].astype(complex)
        p = B @ q / (rho - 1.0) if abs(rho - 1.0) > 1e-12 else np.zeros(3, dtype=complex)
        v = np.concatenate([p, q])
        v = v / np.linalg.norm(v)
        # phase: the largest velocity component real and positive
        kmax = 3 + int(np.argmax(np.abs(v[3:])))
        v = v * (abs(v[kmax]) / v[kmax])
        if np.max(np.abs(v.imag)) < 1e-14:
            v = v.real.astype(complex)
        mult[3 + j] = rho
        vec[:, 3 + j] = v
        qq = np.abs(q) ** 2
        labels.append("lateral" if qq[1] > 0.5 * qq.sum() else "longitudinal")
    with np.errstate(divide="ignore"):
        expo = np.log(mult.astype(complex)) / T
    expo = np.where(np.abs(mult) == 0, complex(-np.inf, 0), expo)
    return mult, expo, vec, tuple(labels), struct


# ---- the evaluator ---------------------------------------------------------------------
def floquet(insect: Any = None, gait: Any = "monarch-hover", find_orbit: bool = False, *,
            method: str = "variational", abdomen: bool = True, v0: Sequence[float] | None = None,
            start_periods: int = 0, n_samples: int = 201, rtol: float | None = None,
            orbit_tol: float = 1e-10, max_iter: int = 20, periodic_tol: float = PERIODIC_TOL,
            x_f: Sequence[float] | None = None, options: ModelOptions | None = None,
            fd_step: float = FD_STEP, allow_out_of_bounds: bool = False) -> FloquetResult:
    """Floquet multipliers of one wingbeat of ``gait`` flown by ``insect``.

    ``gait``: a :class:`~flapgym.model.gait.Gait`, any kinematics with ``.kin()``, ``.f``,
    ``.v0`` (e.g. the live-monarch Fourier kinematics), a shipped name or a file.
    ``find_orbit=True`` first finds the periodic orbit's v0 (Newton shooting, tight
    accuracy); otherwise the wingbeat from ``v0`` (default the gait's) is analysed and a
    :class:`RuntimeWarning` is issued if it is not periodic (|v(T) - v(0)| >
    ``periodic_tol``). ``start_periods = k`` analyses the wingbeat [kT, (k+1)T] of the
    flight started from v0 (the live-monarch reference wingbeat is k = 4).
    ``method``: ``"variational"`` (default; rel ``rtol`` = :data:`EVAL_RTOL`) or ``"fd"``
    (central differences, rel 1e-12, step ``fd_step`` m/s). ``n_samples`` points of the
    characteristic solutions over the wingbeat (0: none).

    Never raises for unstable or diverging orbits or failed simulations: see
    ``status``/``message``. Bad arguments raise :class:`FlapgymValueError`.
    """
    if method not in METHODS:
        raise FlapgymValueError(f"method must be one of {list(METHODS)}, got {method!r}")
    if isinstance(start_periods, bool) or not isinstance(start_periods, (int, np.integer)) or start_periods < 0:
        raise FlapgymValueError(f"start_periods must be an integer >= 0, got {start_periods!r}")
    if not isinstance(n_samples, (int, np.integer)) or n_samples < 0 or n_samples == 1:
        raise FlapgymValueError(f"n_samples must be 0 or an integer >= 2, got {n_samples!r}")
    rt = EVAL_RTOL if rtol is None else float(rtol)
    if not (0 < rt <= 1e-3):
        raise FlapgymValueError(f"rtol must be in (0, 1e-3], got {rtol!r}")
    ins_obj, k, kin = _prepare(insect, gait, abdomen, allow_out_of_bounds)
    base = options or ModelOptions()
    sim = Simulator(ins_obj, base, rtol=rt)
    tight = Simulator(ins_obj, base, rtol=ORBIT_RTOL)
    T = 1.0 / kin[L.K_F]
    vs = _vec3("v0", k.v0 if v0 is None else v0)
    settings: dict[str, Any] = {
        "insect": ins_obj.name if hasattr(ins_obj, "name") else str(insect),
        "gait": getattr(k, "name", "") or (gait if isinstance(gait, str) else ""),
        "abdomen": bool(abdomen), "method": method, "find_orbit": bool(find_orbit),
        "start_periods": int(start_periods), "rtol": rt if method == "variational" else FD_RTOL,
        "orbit_rtol": ORBIT_RTOL, "orbit_tol": orbit_tol, "periodic_tol": periodic_tol,
        "fd_step": fd_step if method == "fd" else None, "n_samples": int(n_samples),
        "model": base.to_dict(), "v0_given": vs.tolist(),
        "saltation": method == "variational",
    }
    if hasattr(k, "theta_Am"):
        settings["theta_Am"] = float(k.theta_Am)  # 0: the abdomen does not undulate
    t0 = start_periods * T
    notes: list[str] = []
    if start_periods:
        st, y_k, _, _ = flow(tight, kin, 0.0, t0, np.r_[0.0, 0.0, 0.0, vs])
        if st != 0:
            from flapgym.sim.simulate import STATUS_MESSAGES

            why = STATUS_MESSAGES.get(int(st), f"status {st}").rstrip(".")
            return FloquetResult(status=-1, message=f"the flight to t = {start_periods}T failed ({why}): an open-loop "
                                 f"gait that is not stable drifts off its orbit, and a long flight leaves the model's "
                                 f"range; use a smaller start_periods, or find_orbit", method=method,
                                 T=T, t0=t0, v0=vs, settings=settings)
        vs = y_k[3:].copy()
    orbit = None
    v_an = vs
    if find_orbit:
        v, run, it, hist, ost, omsg = _newton(tight, kin, vs, t0, orbit_tol, max_iter)
        orbit = _orbit_result(k, x_f, v, vs, run, it, hist, ost, omsg, ORBIT_RTOL)
        v_an = v
        if ost != 0:
            notes.append(omsg)
    y0 = np.r_[0.0, 0.0, 0.0, v_an]
    if method == "variational":
        run = variational_monodromy(sim, kin, y0, t0, n_samples)
    else:
        run = fd_monodromy(sim, kin, y0, t0, n_samples, fd_step, FD_RTOL)
    if run.status != 0 or not np.all(np.isfinite(run.M)):
        msg = f"the wingbeat could not be simulated from v0 = {v_an.tolist()}: {run.message}"
        return FloquetResult(status=-1, message=msg, method=method, T=T, t0=t0, v0=v_an, orbit=orbit,
                             settings=settings, nfev=run.nfev)
    res = _result(run, T, t0, v_an, method, orbit, notes, settings, periodic_tol, find_orbit)
    if allow_out_of_bounds and hasattr(k, "violations"):  # an experiment outside Table 1: the result says so
        res.warnings[:0] = [f"out of bounds (allow_out_of_bounds): {v}" for v in k.violations(ins_obj.f_n)]
    return res


def _result(run: MonodromyRun, T, t0, v0, method, orbit, notes, settings, periodic_tol, find_orbit) -> FloquetResult:
    mult, expo, vec, labels, struct = analyse_monodromy(run.M, T)
    vel = np.abs(mult[3:])
    stable = bool(np.all(vel < 1.0))
    re = expo[3:].real
    slow = int(3 + np.argmax(re))
    resid = float(np.linalg.norm(run.y_T[3:] - run.y0[3:]))
    wingbeat_resid = resid
    if orbit is not None and orbit.status == 0:
        # the orbit's residual at the tight accuracy of the search (the evaluation run
        # at EVAL_RTOL sees its own integration error, a few 1e-9 m/s)
        resid = orbit.residual
    drift = run.y_T[:3] - run.y0[:3]
    status = 0
    wl: list[str] = []
    if orbit is not None and orbit.status != 0:
        status = -2
    elif wingbeat_resid > periodic_tol:
        status = 1
        w = (f"the analysed wingbeat is not periodic: |v(T) - v(0)| = {wingbeat_resid:.3g} m/s > {periodic_tol:g}; "
             "its multipliers describe this wingbeat, not a periodic orbit (find_orbit=True finds the orbit)")
        wl.append(w)
        warnings.warn(w, RuntimeWarning, stacklevel=3)
    modes = pp = None
    if run.t.shape[0] > 2 or settings["n_samples"]:
        tt = run.t - t0
        modes = np.einsum("mij,jk->kmi", run.Psi.astype(complex), vec)
        pp = modes * np.exp(-np.outer(expo, tt))[:, :, None]
        pp[:3] = modes[:3]
    verdict = "stable" if stable else "unstable"
    lead = {0: "", 1: "not periodic; ", -2: "orbit not found; "}[status]
    msg = (f"{lead}{verdict}: velocity multipliers |rho| = {', '.join(f'{x:.4f}' for x in vel)}, "
           f"slowest exponent {re.max():.4f} 1/s ({labels[slow]})")
    if not stable:
        msg += f"; a velocity multiplier has modulus {vel.max():.4f} >= 1, so perturbations grow"
    if notes:
        msg += "; " + "; ".join(notes)
    return FloquetResult(
        status=status, message=msg, method=run.method, T=T, t0=t0, v0=np.asarray(v0, dtype=float), monodromy=run.M,
        multipliers=mult, exponents=expo, eigenvectors=vec, labels=labels, slowest_exponent=float(re.max()),
        slowest_mode=slow, stable=stable, orbit_residual=resid, wingbeat_residual=wingbeat_resid, x_drift=drift, structure_error=struct,
        t=run.t if modes is not None else None, modes=modes, periodic_parts=pp, trajectory=run.y, orbit=orbit,
        warnings=wl, settings=settings, nfev=run.nfev,
    )
