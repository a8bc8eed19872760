"""The free-flight trim (issue 28, item 4): the periodic-gait problem with the thorax free.

With ``ModelOptions(body="free")`` the thorax is unactuated (docs/model.md, Free thorax): its
attitude R and rate W are state, and the gait's thorax law (theta_Bm, theta_B0, theta_Ba,
eq 7) sets nothing but the initial attitude and rate. The trim therefore replaces those three
parameters by the initial free state itself:

- **Variables** ``(u, w)``: u the normalised wing and abdomen parameters of the prescribed
  problem (:class:`flapgym.baselines.problem.Problem`, Table 1 bounds, the two nonlinear
  constraints), w the normalised longitudinal initial state :data:`STATE_NAMES`: thorax pitch
  (R(0) = exp(pitch e2^)), v0_x, v0_z and the pitch rate W2(0). A symmetric gait keeps the
  lateral state (v0_y, roll, yaw and their rates) exactly zero, so they are not variables.
- **Constraints**: the longitudinal tangent residual of the wingbeat map (pitch, v1, v3, W2
  rows of ``difference(y0, y_T)``, :mod:`flapgym.sim.free`) = 0, and the task's displacement
  ``x(T) - x(0) = x_f`` (x and z).
- **Objective**: the one J of eq 19 (``n_samples`` samples), as for the prescribed problem.

The bounds of the state are the ones the paper's own thorax law can reach inside Table 1:
pitch in [theta_B0 lo - theta_Bm hi, theta_B0 hi + theta_Bm hi] = [0, 5 pi/12], |W2| at most
``2 pi f_hi theta_Bm hi``, v0 in [-2, 2] m/s (Table 1). The local phase is the prescribed
problem's full formulation (:func:`flapgym.baselines.local.local_solve_full`, SLSQP), with
Jacobians by forward differences through :meth:`flapgym.sim.simulate.Simulator.run` (one
batched call); :meth:`FreeProblem.polish` re-shoots the state at rel 1e-10, corrects the
residuals by minimum-norm Gauss-Newton steps and evaluates J on the reference 1001 samples.
A tumbling orbit (the attitude returns after whole pitch turns) is periodic on SO(3) but is
not a trim: :meth:`FreeProblem.verify` counts the turns and such a point is not feasible.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from flapgym.baselines.problem import TASKS, Evaluation, Problem, ShootingError
from flapgym.baselines.settings import FEAS_TOL
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import PARAM_NAMES, PHI_MAX, PSI_MAX, V0_BOUNDS, FreeOrbit, Gait, bounds
from flapgym.sim.free import difference, free_state, state_parts
from flapgym.sim.shooting import shoot
from flapgym.sim.simulate import STATUS_MESSAGES, ModelOptions, Simulator

REFERENCE_SAMPLES = 1001  # the verified J's grid (paper section 7's trapezoid)

__all__ = ["FreeProblem", "STATE_NAMES", "THORAX_LAW", "LONGITUDINAL_ROWS", "periodicity_residual", "seed_gaits"]

#: the free trim's initial-state variables (rad, m/s, m/s, rad/s; thorax frame for the rate)
STATE_NAMES = ("pitch_0", "v0_x", "v0_z", "omega0_y")
#: the thorax law's parameters: unused in free flight (the state variables replace them)
THORAX_LAW = ("theta_Bm", "theta_B0", "theta_Ba")
#: tangent rows of the wingbeat map's residual that a symmetric trim makes zero: dR2, v1, v3, W2
LONGITUDINAL_ROWS = (4, 6, 8, 10)
#: SLSQP iterations of each continuation step of :meth:`FreeProblem.start_y`
CONTINUATION_ITER = 100
#: a continuation step is kept when its scaled equality residual is at most this (else halved)
CONTINUATION_TOL = 1e-4
#: published gait of each task: its thorax law at t = 0 and v0 are the default state guess
_SEED_GAIT = {"hover": "monarch-hover", "climb": "monarch-climb"}


def seed_gaits(insect: str, task: str, abdomen: bool = True) -> list[Gait]:
    """Seeds of a free trim (``optimize(extra_starts=...)``): the monarch's published gait of the
    task (paper Table 1) and the prescribed optimum shipped in ``flapgym/data/gaits/optimized/``
    (with or without abdomen undulation), those that exist; none for another insect."""
    from flapgym.model.gait import load_gait

    if insect != "monarch" or task not in _SEED_GAIT:
        return []
    suffix = "" if abdomen else "-fixed-abdomen"
    out = [load_gait(_SEED_GAIT[task] + suffix)]
    try:
        out.append(load_gait(f"monarch-{task}{suffix}-optimized"))
    except FlapgymValueError:
        pass
    return out


def _pitch_R(pitch: float) -> np.ndarray:
    c, s = math.cos(pitch), math.sin(pitch)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def periodicity_residual(ver: dict[str, Any]) -> float:
    """The largest periodicity residual of a verified free point: |dx| (m), |dR| (rad), |dv| (m/s),
    |dW| (rad/s), each as :meth:`FreeProblem.verify` reports it (the feasibility test's quantity)."""
    return float(max(np.max(np.abs(ver[k])) for k in ("dx", "dR", "dv", "dW")))


class FreeProblem(Problem):
    """The trim problem for one insect, task (``hover`` or ``climb``) and abdomen setting with the
    thorax free (module docstring). ``options`` are the model options (``body`` is set to
    ``"free"``; ``thorax_row`` and ``body_rate_frame`` as given)."""

    body = "free"
    n_state = len(STATE_NAMES)

    def __init__(self, insect: str = "monarch", task: str = "hover", abdomen: bool = True, *,
                 n_samples: int = 201, options: ModelOptions | None = None, x_f: Any = None, **kw: Any):
        if task not in TASKS or kw:
            raise FlapgymValueError(f"the free-thorax trim flies the tasks {sorted(TASKS)} "
                                    f"(a fixed displacement per wingbeat), not {task!r}")
        opts = dataclasses.replace(options or ModelOptions(), body="free")
        # x_f: another displacement than the task's (the continuation steps of start_y)
        super().__init__(insect, task, abdomen, n_samples=n_samples, options=opts, x_f=x_f)
        b = bounds(self.insect.f_n)
        b["phi_K"] = (self.lo[self._idx["phi_K"]], self.hi[self._idx["phi_K"]])
        b["theta_C"] = (self.lo[self._idx["theta_C"]], self.hi[self._idx["theta_C"]])
        # the thorax law does nothing in free flight; hold it at a constant pitch inside Table 1
        self.fixed.update(theta_Bm=0.0, theta_B0=b["theta_B0"][0], theta_Ba=b["theta_Ba"][0])
        self._set_names(b)
        bm, b0, fhi = b["theta_Bm"][1], b["theta_B0"], b["f"][1]
        vlo, vhi = V0_BOUNDS
        w2 = 2.0 * math.pi * fhi * bm
        #: bounds of the state variables (module docstring)
        self.state_lo = np.array([b0[0] - bm, vlo, vlo, -w2])
        self.state_hi = np.array([b0[1] + bm, vhi, vhi, w2])
        from flapgym.model.gait import load_gait
        from flapgym.physics.kinematics import angles_of

        g = load_gait(_SEED_GAIT[task])
        a = angles_of(g.kin(), 0.0)
        self._w_seed = np.clip(self.w_of_state(float(a[9]), g.v0[0], g.v0[2], float(a[10])), 0.0, 1.0)
        self._w_warm = self._w_seed.copy()

    # -- state maps -------------------------------------------------------------------
    def reset(self) -> None:
        super().reset()
        if hasattr(self, "_w_seed"):
            self._w_warm = self._w_seed.copy()

    def state_of_w(self, w: np.ndarray) -> np.ndarray:
        """(pitch_0, v0_x, v0_z, omega0_y) of normalised ``w`` (4,)."""
        return self.state_lo + np.asarray(w, dtype=float) * (self.state_hi - self.state_lo)

    def w_of_state(self, pitch: float, vx: float, vz: float, wy: float) -> np.ndarray:
        return (np.array([pitch, vx, vz, wy], dtype=float) - self.state_lo) / (self.state_hi - self.state_lo)

    def y0_of_w(self, w: np.ndarray) -> np.ndarray:
        """The 21-number free state at t = 0 (x = 0) of normalised ``w``."""
        p, vx, vz, wy = self.state_of_w(w)
        return free_state(R=_pitch_R(p), v=(vx, 0.0, vz), omega=(0.0, wy, 0.0))

    def v_of_w(self, w: np.ndarray) -> np.ndarray:
        s = self.state_of_w(w)
        return np.array([s[1], 0.0, s[2]])

    def eq_scales(self) -> np.ndarray:
        """Scales of ``[X (2), dR2, dv1, dv3, dW2]``: a wing length (m), 1 rad, a wing length per
        wingbeat (m/s), the flapping frequency (rad/s)."""
        ls, f = self.length_scale, self.insect.f_n
        return np.array([ls, ls, 1.0, ls * f, ls * f, f])

    def working_feasible(self, F: np.ndarray) -> bool:
        """|X| <= 1e-5 m and the scaled periodicity rows (:meth:`eq_scales`) <= 1e-5 (the
        polish at rel 1e-10 then brings them within the feasibility tolerance)."""
        return bool(np.max(np.abs(F[0:2])) <= 1e-5 and np.max(np.abs(F[2:6] / self.eq_scales()[2:])) <= 1e-5)

    def start_w(self, u0: np.ndarray) -> np.ndarray:
        try:
            return np.clip(self.evaluate(u0).w, 0.0, 1.0)
        except ShootingError:
            return self._w_seed.copy()

    def start_y(self, u0: np.ndarray, deadline: float | None = None) -> np.ndarray:
        """The local phase's start (u, w): u0 and its shot periodic state; when that orbit's
        displacement misses x_f by more than a wing length (a climb from a hover-like orbit), a
        continuation in the target: SLSQP (:func:`flapgym.baselines.local.local_solve_full`,
        at most :data:`CONTINUATION_ITER` iterations each) on the same problem with x_f moved in
        steps from the orbit's own displacement to the task's, each from the last point still on
        an orbit (scaled residual <= :data:`CONTINUATION_TOL`; a step that loses it is halved)."""
        from flapgym.baselines.local import local_solve_full

        try:
            ev = self.evaluate(u0)  # its periodic state, possibly a little outside the state's box
        except ShootingError:
            return np.concatenate([u0, self._w_seed])
        y = np.concatenate([u0, np.clip(ev.w, 0.0, 1.0)])
        miss = float(np.max(np.abs(ev.X)))
        if miss <= self.length_scale or np.any(ev.w < -0.25) or np.any(ev.w > 1.25):
            return y  # near enough, or an orbit far outside the bounds (a tumbling one) to continue from
        step = 1.0 / int(min(8, 1 + math.ceil(miss / self.length_scale)))
        x_own = ev.X + self.x_f[[0, 2]]
        n = self.n
        sc = self.eq_scales()
        lam = 0.0
        while lam < 1.0 and step >= 1.0 / 64:
            nxt = min(1.0, lam + step)
            xf = self.x_f.copy()
            xf[[0, 2]] = x_own + nxt * (self.x_f[[0, 2]] - x_own)
            sub = FreeProblem(self.insect.name, self.task, self.abdomen, n_samples=self.n_samples,
                              options=self.options, x_f=xf)
            r = local_solve_full(sub, y[:n], w0=y[n:], maxiter=CONTINUATION_ITER, deadline=deadline)
            self.n_sim += sub.n_sim
            if r["status"] == -2:  # the time budget ran out
                break
            yn = np.concatenate([r["u"], r["w"]])
            try:
                ok = float(np.max(np.abs(sub.residuals_full(yn)[0:6] / sc))) <= CONTINUATION_TOL
            except ShootingError:
                ok = False
            if ok:
                y, lam = yn, nxt
            else:
                step *= 0.5  # the step lost the orbit: a shorter one from the last point on it
        return y

    # -- one wingbeat -----------------------------------------------------------------
    def _residual_rows(self, y0s: np.ndarray, yTs: np.ndarray, kins: np.ndarray) -> np.ndarray:
        """[X (2), G (4)] per row: position minus target (x, z), the longitudinal tangent residual."""
        xt = self.target(kins)
        out = np.empty((y0s.shape[0], 6))
        for i in range(y0s.shape[0]):
            d = difference(y0s[i], yTs[i])
            out[i, 0], out[i, 1] = d[0] - xt[i, 0], d[2] - xt[i, 2]
            out[i, 2:] = d[list(LONGITUDINAL_ROWS)]
        return out

    def _run(self, kins: np.ndarray, y0s: np.ndarray, sim: Simulator | None = None, n_samples: int | None = None,
             grid: bool = False):
        r = (sim or self.sim).run(kins, y0s, n_samples=n_samples or self.n_samples, objective=True, outputs=grid)
        self.n_sim += y0s.shape[0]
        if np.any(r.status != 0):
            raise ShootingError("simulation failed: " + STATUS_MESSAGES.get(int(r.status[r.status != 0][0]), "unknown status"))
        if not np.all(np.isfinite(r.y_T)):
            raise ShootingError("simulation failed: non-finite state at the end of the wingbeat")
        return r

    def residuals_full(self, y: np.ndarray) -> np.ndarray:
        """At y = (u, w): [X (2, m), G (4: rad, m/s, m/s, rad/s), E_int, T_int] from one free
        wingbeat from the state of w. Cached by y."""
        y = np.ascontiguousarray(y, dtype=float)
        key = b"F" + y.tobytes()
        F = self._fcache.get(key)
        if F is None:
            u, w = y[: self.n], y[self.n :]
            kin = self.kin(u)[None]
            y0 = self.y0_of_w(w)[None]
            r = self._run(kin, y0)
            F = self._keep_residuals(key, np.concatenate([self._residual_rows(y0, r.y_T, kin)[0],
                                                          [r.energy_integral[0], r.torque_integral[0]]]))
        return F

    def jacobian_full(self, y: np.ndarray, sim: Simulator | None = None) -> np.ndarray:
        """d residuals_full / dy (8, n + 4) by forward differences in one batched call."""
        y = np.ascontiguousarray(y, dtype=float)
        key = b"D" + y.tobytes()
        D = self._fcache.get(key) if sim is None else None
        if D is not None:
            return D
        n, h = self.n, self.h_fd
        m = n + self.n_state
        u, w = y[:n], y[n:]
        steps = np.where(y + h > 1.0, -h, h)
        kins = np.tile(self.kin(u), (m + 1, 1))
        for j in range(n):
            kins[1 + j, self._kslot[j]] += steps[j] * (self.hi[j] - self.lo[j])
        y0s = np.empty((m + 1, 21))
        y0s[:] = self.y0_of_w(w)
        for j in range(self.n_state):
            wj = w.copy()
            wj[j] += steps[n + j]
            y0s[1 + n + j] = self.y0_of_w(wj)
        r = self._run(kins, y0s, sim)
        F = np.column_stack([self._residual_rows(y0s, r.y_T, kins), r.energy_integral, r.torque_integral])
        if not np.all(np.isfinite(F)):
            raise ShootingError("simulation failed while differencing: non-finite result")
        D = (F[1:] - F[0]).T / steps
        if sim is None:
            self._fcache[key] = D
        return D

    # -- shooting for the state at fixed wing motion ------------------------------------
    def shoot_state(self, u: np.ndarray, w_guess: np.ndarray | None = None, *, sim: Simulator | None = None,
                    tol: float = 1e-10, max_iter: int = 30, n_samples: int | None = None) -> tuple[np.ndarray, float]:
        """Newton shooting (:func:`flapgym.sim.shooting.shoot`, forward differences, Broyden
        updates) on w for the wingbeat map's longitudinal tangent residual at fixed u:
        returns (w, the scaled residual norm). Raises :class:`ShootingError` if it fails."""
        kin = self.kin(u)[None]
        sc = self.eq_scales()[2:]

        def resid(z):
            y0 = self.y0_of_w(z)[None]
            try:
                r = self._run(kin, y0, sim, n_samples)
            except ShootingError as e:
                return None, None, None, str(e)
            return self._residual_rows(y0, r.y_T, kin)[0, 2:] / sc, None, None

        w0 = np.asarray(self._w_warm if w_guess is None else w_guess, dtype=float)
        res = shoot(resid, w0, tol=tol, max_iter=max_iter, max_halvings=6, broyden=True, fd_step=1e-6,
                    max_step=0.25, limit=10.0, limit_fails=True, trial_failure_fails=False, accept=1e-7)
        if res.status < 0:
            raise ShootingError(f"no periodic free state: {res.message}")
        self._w_warm = res.z.copy()
        return res.z.copy(), float(res.residual)

    def _evaluate(self, u: np.ndarray) -> Evaluation:
        """Shoot for the periodic free state at u, then fly one wingbeat with the objective;
        ``X`` the position residual, ``w`` the normalised state, ``v0`` its velocity."""
        w, r = self.shoot_state(u)
        F = self.residuals_full(np.concatenate([u, w]))
        ev = Evaluation(u=u.copy(), v0=self.v_of_w(w), shoot_residual=r, X=F[0:2].copy(), E_int=float(F[-2]),
                        T_int=float(F[-1]), J=float(self.objective(F)))
        ev.w = w
        return ev

    @staticmethod
    def objective(F: np.ndarray) -> float:
        from flapgym.sim.simulate import objective_J

        return float(objective_J(F[-2], F[-1]))

    def gradient(self, u: np.ndarray) -> dict[str, np.ndarray]:
        raise FlapgymValueError("the free-thorax trim uses the full formulation (formulation='full')")

    # -- verification -----------------------------------------------------------------
    def gait(self, u: np.ndarray, v0: Any = None, w: np.ndarray | None = None, **kw: Any) -> Gait:
        """The trimmed gait: the wing and abdomen parameters of u, the thorax law held constant
        (unused in free flight), v0 and the orbit (R0, omega0, options) of the state w."""
        u = np.clip(u, 0.0, 1.0)
        s = self.state_of_w(np.clip(w, 0.0, 1.0))
        orbit = FreeOrbit(R0=_pitch_R(float(s[0])).ravel(), omega0=(0.0, float(s[3]), 0.0),
                          thorax_row=self.options.thorax_row, body_rate_frame=self.options.body_rate_frame)
        xt = self.target(self.kin(u))
        x_f = None if not np.any(xt) else tuple(xt.tolist())
        return Gait.from_params(self.params(u), v0=(float(s[1]), 0.0, float(s[2])), x_f=x_f, orbit=orbit, **kw)

    def verify(self, u: np.ndarray, w: np.ndarray, *, rtol: float = 1e-10, n_samples: int = REFERENCE_SAMPLES,
               sim: Simulator | None = None) -> dict[str, Any]:
        """One free wingbeat of (u, w) at ``rtol`` on the reference grid: the gait (with its
        orbit), J, dx (3, m: x(T) - x(0) - x_f), dR (3, rad), dv (3, m/s), dW (3, rad/s) (the
        tangent residual ``difference(y0, y_T)``), ``turns`` (whole pitch turns over the
        wingbeat: a tumbling orbit has turns != 0), the pitch's mean and half range (rad),
        the bound and constraint violations and the active bounds."""
        sim = sim or Simulator(self.insect, self.options, rtol=rtol)
        u = np.clip(u, 0.0, 1.0)
        w = np.clip(w, 0.0, 1.0)
        kin = self.kin(u)
        y0 = self.y0_of_w(w)
        r = self._run(kin[None], y0[None], sim, n_samples, grid=True)
        yT = r.y_T[0]
        d = difference(y0, yT)
        R = state_parts(r.y[0])["R"]
        pitch = np.unwrap(np.arctan2(-R[:, 2, 0], R[:, 0, 0]))
        g = self.gait(u, w=w)
        return {
            "gait": g, "J": float(r.J[0]), "dx": (d[0:3] - self.target(kin)).copy(), "dR": d[3:6].copy(),
            "dv": d[6:9].copy(), "dW": d[9:12].copy(),
            "turns": int(round((pitch[-1] - pitch[0]) / (2.0 * math.pi))),
            "pitch_mean": float(np.mean(pitch[:-1])), "pitch_amplitude": float(0.5 * (pitch.max() - pitch.min())),
            "energy_integral": float(r.energy_integral[0]), "torque_integral": float(r.torque_integral[0]),
            "constraint_violation": g.constraint_violation(self.insect.f_n), "violations": g.violations(self.insect.f_n),
            "active_bounds": self.active_bounds(u, w), "state": dict(zip(STATE_NAMES, map(float, self.state_of_w(w)))),
            "w": w.copy(),
        }

    def polish(self, u: np.ndarray, w: np.ndarray | None, *, rtol: float = 1e-10, tol: float = 2e-6,
               max_iter: int = 6) -> tuple[np.ndarray, dict[str, Any]]:
        """At ``rtol``: shoot the state at u; while a residual of the 6 equality rows exceeds
        ``tol`` (scaled), take minimum-norm Gauss-Newton steps in (u, w) (Jacobian at ``rtol``;
        variables on their bounds held) and keep a step only if it lowers the residual; then
        :meth:`verify` on 1001 samples."""
        tight = Simulator(self.insect, self.options, rtol=rtol)
        u = self.project(u)
        w = self._w_seed.copy() if w is None else np.clip(np.asarray(w, dtype=float), 0.0, 1.0)
        save = self._w_warm
        try:
            # on verify's grid: the sample times are step ends of the integrator, and a strongly
            # unstable orbit's residual at rel 1e-10 depends on them at the 1e-5 level
            ns = REFERENCE_SAMPLES
            try:
                w, _ = self.shoot_state(u, w, sim=tight, tol=1e-11, n_samples=ns)
            except ShootingError:
                pass  # keep SLSQP's state: verify reports its residual
            sc = self.eq_scales()

            def rows(uu, ww):
                kin = self.kin(uu)[None]
                y0 = self.y0_of_w(ww)[None]
                return self._residual_rows(y0, self._run(kin, y0, tight, ns).y_T, kin)[0] / sc

            try:
                c = rows(u, w)
                for _ in range(max_iter):
                    if np.max(np.abs(c)) <= tol and np.max(np.abs(c * sc)) <= 0.5 * FEAS_TOL:
                        break
                    yy = np.concatenate([u, w])
                    D = self.jacobian_full(yy, sim=tight)[0:6] / sc[:, None]
                    D[:, (yy <= 1e-9) | (yy >= 1.0 - 1e-9)] = 0.0  # a variable on its bound stays there
                    dy = -np.linalg.lstsq(D, c, rcond=None)[0]
                    for s in (1.0, 0.5, 0.25, 0.125):  # halved until the residual falls
                        un, wn = self.project(u + s * dy[: self.n]), np.clip(w + s * dy[self.n :], 0.0, 1.0)
                        cn = rows(un, wn)
                        if np.max(np.abs(cn)) < np.max(np.abs(c)):
                            break
                    else:
                        break
                    u, w, c = un, wn, cn
            except (ShootingError, np.linalg.LinAlgError):
                pass
        finally:
            self._w_warm = save
        return u, self.verify(u, w, sim=tight)

    def active_bounds(self, u: np.ndarray, w: np.ndarray, tol: float = 1e-6) -> list[str]:
        """The bounds (Table 1, the state's) and nonlinear constraints that (u, w) sits on."""
        out = []
        for k, ui, lo, hi in zip(self.names, u, self.lo, self.hi):
            if ui <= tol or ui >= 1.0 - tol:
                out.append(f"{k} at its {'lower' if ui <= tol else 'upper'} bound {lo if ui <= tol else hi:.6g}")
        for k, wi, lo, hi in zip(STATE_NAMES, w, self.state_lo, self.state_hi):
            if wi <= tol or wi >= 1.0 - tol:
                out.append(f"{k} at its {'lower' if wi <= tol else 'upper'} bound {lo if wi <= tol else hi:.6g}")
        p = dict(zip(PARAM_NAMES, self.params(u)))
        if abs(p["phi_m"]) + abs(p["phi_0"]) >= PHI_MAX - 1e-6:
            out.append("|phi_m| + |phi_0| = phi_max")
        if abs(p["psi_m"]) + abs(p["psi_0"]) >= PSI_MAX - 1e-6:
            out.append("|psi_m| + |psi_0| = psi_max")
        return out

    def describe(self) -> dict[str, Any]:
        d = super().describe()
        d.update(body="free", state_variables=list(STATE_NAMES),
                 state_bounds={k: [float(a), float(b)] for k, a, b in zip(STATE_NAMES, self.state_lo, self.state_hi)},
                 thorax_law="unused in free flight (held constant; the state variables replace it)")
        return d
