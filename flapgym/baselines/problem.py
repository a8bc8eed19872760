"""The periodic-gait problem of paper section 3 in reduced form.

Paper problem (eqs 19-21): over the 18 free kinematic parameters (psi_N = 2 fixed) and
v0, minimise ``J = w1 |int E| + w2 |int ||tau|||`` subject to ``x(T) - x(0) = x_f``,
``v(T) = v(0)``, the Table 1 bounds and ``|phi_m| + |phi_0| <= 5 pi/12``,
``|psi_m| + |psi_0| <= pi/36``.

Structure used here:

- The right-hand side does not depend on x, and the lateral velocity stays exactly 0
  for the symmetric kinematics, so v0_y = 0 and the periodicity conditions
  reduce to two velocity and two position equations (x and z).
- The velocity condition ``v(T; p, v0) = v0`` is solved for v0 = v*(p) by Newton
  shooting inside every evaluation (:meth:`Problem.shoot`): the wingbeat map
  v0 -> v(T) is a contraction for these gaits, its 2x2 Jacobian is taken by finite
  differences and updated by Broyden steps between evaluations.
- Gradients of J, of the position residual and of v* with respect to p come from one
  batched call (:func:`flapgym.sim.simulate.simulate_batch`) of forward differences in
  (p, v0) and the implicit-function theorem:
  ``dv*/dp = -(dv_T/dv0 - I)^-1 dv_T/dp``, ``dF/dp = F_p + F_v dv*/dp``.

A speed task (the flight envelope, ``task="cruise"`` with ``speed`` and ``climb_angle``)
asks for the flight velocity U_vec instead of a fixed displacement: the target
displacement of a wingbeat is ``x_f + U_vec / f`` with the gait's own frequency f
(:meth:`Problem.target`), so the position condition is ``x(T) - x(0) = U_vec T``; its
derivative with respect to f enters the position residual's gradient through the
differenced rows' own targets.

Parameters are optimised in normalised coordinates ``u`` in [0, 1]: ``p = lo + u (hi - lo)``.
All simulation goes through :mod:`flapgym.sim`; this module integrates nothing itself.
The Newton loop of :meth:`Problem.shoot` is :func:`flapgym.sim.shooting.shoot` (shared with
the Floquet orbit finder, which gives it the variational Jacobian instead of differences).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import numpy as np

from flapgym.errors import FlapgymValueError, SimulationError
from flapgym.model.gait import PARAM_NAMES, PHI_MAX, PSI_MAX, V0_BOUNDS, Gait, bounds, kin_rows
from flapgym.model.insect import load_insect
from flapgym.model.task import flight_velocity, load_task_spec
from flapgym.physics import layout as L
from flapgym.sim.shooting import shoot
from flapgym.sim.simulate import STATUS_MESSAGES, ModelOptions, RunResult, Simulator

__all__ = ["TASKS", "SPEED_TASK", "Problem", "ShootingError", "Evaluation", "OPEN_MARGIN"]

#: Target displacement per wingbeat x_f (m) of each optimizer task: the monarch task specs'
#: (flapgym/data/tasks; hover 0, climb paper Table 1), for any insect.
TASKS: dict[str, tuple[float, float, float]] = {
    "hover": load_task_spec("monarch-hover").x_f,
    "climb": load_task_spec("monarch-climb").x_f,
}

#: The optimizer's speed task: fly at a speed U along a climb angle (x_f = U_vec / f per wingbeat).
SPEED_TASK = "cruise"

#: phi_K in (0, 1) and theta_C > 0 are open (paper Table 1): the optimiser's box is shrunk by this.
OPEN_MARGIN = 1e-3

#: velocity components solved by shooting / position components constrained (x and z;
#: the lateral components are identically 0 for symmetric kinematics).
_IV = (0, 2)


class ShootingError(SimulationError):
    """No periodic velocity found for a gait (simulation failure or no convergence)."""


#: The optimizer's wording of the shooting outcomes (see :data:`flapgym.sim.shooting.MESSAGES`).
_SHOOT_MESSAGES = {
    "map_failed": "{why}",
    "singular": "shooting failed: singular velocity-map Jacobian",
    "nonfinite_step": "shooting failed: non-finite Newton step",
    "limit": "shooting diverged: |v0| = {size:.3g} m/s",
    "max_iter": "shooting did not converge: |v(T) - v0| = {r:.3g} m/s after {max_iter} iterations",
}


@dataclass
class Evaluation:
    """One point u of the reduced problem.

    ``v0`` (3,) the periodic initial velocity v*(p) (m/s), ``shoot_residual`` |v(T) - v0|
    after shooting, ``X`` (2,) the position residual x(T) - x(0) - x_f (x and z, m),
    ``E_int``/``T_int`` the two integrals of eq 19, ``J`` the objective, ``n_sim`` the
    simulations it took (set by :meth:`Problem.evaluate`).
    """

    u: np.ndarray
    v0: np.ndarray
    shoot_residual: float
    X: np.ndarray
    E_int: float
    T_int: float
    J: float
    n_sim: int = 0


class Problem:
    """Reduced periodic-gait problem for one insect, task and abdomen setting.

    ``n_samples`` is the objective's sample count while optimising (the reference 1001
    is used by :meth:`verify`); ``options`` the model and tolerance options.
    The full formulation's variables are ``(u, w)``: u the normalised free parameters and
    w the ``n_state`` normalised initial-state variables (here v0_x, v0_z); its residual
    vector (:meth:`residuals_full`) is ``[X (2), G (n_state), E_int, T_int]`` with the
    periodicity rows G scaled by :meth:`eq_scales`. The free-thorax trim
    (:class:`flapgym.baselines.free_problem.FreeProblem`) has the same shape.
    """

    #: the thorax model of the flights this problem flies
    body = "prescribed"
    #: initial-state variables of the full formulation (v0_x, v0_z)
    n_state = 2

    def __init__(self, insect: str = "monarch", task: str = "hover", abdomen: bool = True, *,
                 x_f: Any = None, n_samples: int = 201, options: ModelOptions | None = None,
                 speed: float | None = None, climb_angle: float = 0.0):
        if task == SPEED_TASK:
            if speed is None:
                raise FlapgymValueError(f"task {SPEED_TASK!r} needs speed (m/s)")
            x_f = (0.0, 0.0, 0.0) if x_f is None else x_f
        elif speed is not None:
            raise FlapgymValueError(f"speed is for task {SPEED_TASK!r}, not {task!r}")
        if task not in TASKS and task != SPEED_TASK and x_f is None:
            raise FlapgymValueError(f"unknown task {task!r}: valid tasks are {sorted(TASKS) + [SPEED_TASK]}")
        #: the flight velocity U_vec (m/s, NED) of a speed task, else None
        self.velocity = None if speed is None else np.asarray(flight_velocity(speed, climb_angle), dtype=float)
        self.speed = None if speed is None else float(speed)
        self.climb_angle = float(climb_angle)
        if not (isinstance(n_samples, (int, np.integer)) and n_samples >= 3):
            raise FlapgymValueError(f"n_samples must be an integer >= 3, got {n_samples!r}")
        self.insect = load_insect(insect)
        self.task = task
        self.abdomen = bool(abdomen)
        self.x_f = np.asarray(TASKS[task] if x_f is None else x_f, dtype=float)
        if self.x_f.shape != (3,) or not np.all(np.isfinite(self.x_f)):
            raise FlapgymValueError(f"x_f must be 3 finite numbers (m), got {x_f!r}")
        self.n_samples = int(n_samples)
        self.options = options or ModelOptions()
        self.sim = Simulator(self.insect, self.options)
        b = bounds(self.insect.f_n)
        b["phi_K"] = (OPEN_MARGIN, 1.0 - OPEN_MARGIN)
        b["theta_C"] = (OPEN_MARGIN, b["theta_C"][1])
        self.fixed: dict[str, float] = {"psi_N": 2.0}
        if not self.abdomen:
            self.fixed.update(theta_Am=0.0, theta_Aa=-math.pi)
        self._set_names(b)
        self.length_scale = float(self.insect.l)  # m, wing length: scales the position residual
        self.v_scale = 1.0  # m/s
        self.h_fd = 1e-6  # forward-difference step in u (and in v0, m/s, times v_scale)
        self.shoot_tol = 1e-10  # m/s
        self.reset()

    def _set_names(self, b: dict[str, tuple[float, float]]) -> None:
        """The free parameters (those not in ``self.fixed``), their box ``b`` and kin slots."""
        self.names: tuple[str, ...] = tuple(k for k in PARAM_NAMES if k not in self.fixed)
        self.lo = np.array([b[k][0] for k in self.names])
        self.hi = np.array([b[k][1] for k in self.names])
        self.n = len(self.names)
        self._idx = {k: i for i, k in enumerate(self.names)}
        # kin-array slot of every free parameter
        self._kslot = np.array([L.K_F + PARAM_NAMES.index(k) for k in self.names])

    # -- state ------------------------------------------------------------------------
    def reset(self) -> None:
        """Forget warm starts and caches (each local solve starts from a clean state)."""
        self._v_warm = np.zeros(3)
        self._Gv: np.ndarray | None = None
        self._cache: OrderedDict[bytes, Evaluation] = OrderedDict()
        self._gcache: OrderedDict[bytes, dict[str, np.ndarray]] = OrderedDict()
        self._fcache: OrderedDict[bytes, np.ndarray] = OrderedDict()
        self.n_sim = 0

    # -- parameter maps ---------------------------------------------------------------
    def params(self, u: np.ndarray) -> np.ndarray:
        """The 18-vector of :data:`PARAM_NAMES` for normalised point u."""
        u = np.asarray(u, dtype=float)
        p = np.empty(len(PARAM_NAMES))
        free = self.lo + u * (self.hi - self.lo)
        for i, k in enumerate(PARAM_NAMES):
            p[i] = self.fixed[k] if k in self.fixed else free[self._idx[k]]
        return p

    def u_of(self, gait: Gait) -> np.ndarray:
        """Normalised coordinates of a gait's free parameters (inverse of :meth:`params`)."""
        return np.array([(getattr(gait, k) - lo) / (hi - lo) for k, lo, hi in zip(self.names, self.lo, self.hi)])

    def kin(self, u: np.ndarray) -> np.ndarray:
        return kin_rows(self.params(u))

    def target(self, kin: np.ndarray) -> np.ndarray:
        """Target displacement per wingbeat (m, NED) of each kinematics row: ``x_f``, plus
        ``U_vec / f`` (f the row's own frequency) for a speed task. (rows, 3) for a
        (rows, K) array, (3,) for one row."""
        kin = np.asarray(kin, dtype=float)
        if self.velocity is None:
            return np.broadcast_to(self.x_f, kin.shape[:-1] + (3,))
        f = kin[..., L.K_F]
        return self.x_f + self.velocity * (1.0 / f)[..., None]

    def gait(self, u: np.ndarray, v0: Any, **kw: Any) -> Gait:
        v = np.asarray(v0, dtype=float).copy()
        v[1] = 0.0
        xt = self.target(self.kin(np.clip(u, 0.0, 1.0)))
        x_f = None if not np.any(xt) else tuple(xt.tolist())
        return Gait.from_params(self.params(np.clip(u, 0.0, 1.0)), v0=tuple(v.tolist()), x_f=x_f, **kw)

    def linear_constraints(self) -> tuple[np.ndarray, np.ndarray]:
        """``A u + b >= 0`` for |phi_m| + |phi_0| <= phi_max and |psi_m| + |psi_0| <= psi_max."""
        rows, rhs = [], []
        for (a, c, cmax) in (("phi_m", "phi_0", PHI_MAX), ("psi_m", "psi_0", PSI_MAX)):
            ia, ic = self._idx[a], self._idx[c]
            sa, sc = self.hi[ia] - self.lo[ia], self.hi[ic] - self.lo[ic]
            for sgn in (1.0, -1.0):
                # cmax - (lo_a + sa u_a) - sgn (lo_c + sc u_c) >= 0  (phi_m, psi_m >= 0 by their bounds)
                r = np.zeros(self.n)
                r[ia] = -sa
                r[ic] = -sgn * sc
                rows.append(r)
                rhs.append(cmax - self.lo[ia] - sgn * self.lo[ic])
        return np.array(rows), np.array(rhs)

    def project(self, u: np.ndarray, margin: float = 1e-12) -> np.ndarray:
        """Clip u to the box and pull phi_m / psi_m in just enough to satisfy the two
        nonlinear constraints exactly (the local solver meets them only to its tolerance)."""
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0).copy()
        for (a, c, cmax) in (("phi_m", "phi_0", PHI_MAX), ("psi_m", "psi_0", PSI_MAX)):
            ia, ic = self._idx[a], self._idx[c]
            va = self.lo[ia] + u[ia] * (self.hi[ia] - self.lo[ia])
            vc = self.lo[ic] + u[ic] * (self.hi[ic] - self.lo[ic])
            if abs(va) + abs(vc) > cmax - margin:
                va = max(0.0, cmax - margin - abs(vc))
                u[ia] = (va - self.lo[ia]) / (self.hi[ia] - self.lo[ia])
        return u

    # -- simulation -------------------------------------------------------------------
    def _flight(self, kin: np.ndarray, v: np.ndarray, objective: bool, sim: Simulator | None = None,
                n_samples: int | None = None, grid: bool = False) -> RunResult:
        sim = sim or self.sim
        r = sim.run(kin, np.concatenate([np.zeros(3), v]), n_samples=n_samples or self.n_samples,
                    objective=objective, outputs=grid)
        self.n_sim += 1
        st = int(r.status[0])
        if st != 0:
            raise ShootingError(f"simulation failed: {STATUS_MESSAGES.get(st, st)}")
        if not np.all(np.isfinite(r.y_T[0])):
            raise ShootingError("simulation failed: non-finite state at the end of the wingbeat")
        return r

    def shoot(self, kin: np.ndarray, v_guess: np.ndarray | None = None, *, sim: Simulator | None = None,
              tol: float | None = None, accept: float = 1e-6,
              max_iter: int = 30) -> tuple[np.ndarray, float, dict[str, Any]]:
        """Newton shooting for the periodic initial velocity v* with v(T; v*) = v*.

        Damped Newton on ``G(v) = v(T; v) - v`` (x and z components) with a backtracking
        line search on |G|; the 2x2 Jacobian comes from forward differences and Broyden
        updates (rebuilt when progress stalls). Starts from ``v_guess`` (default: the last
        solution, a warm start) and retries once from v = 0 with a fresh Jacobian. When
        Newton stalls (the map is only as smooth as the integrator's tolerance), the best
        iterate is accepted if its residual is below ``accept`` (m/s).
        Returns (v*, |v(T) - v*|, the wingbeat output at v*).
        Raises :class:`ShootingError` when a simulation fails or Newton does not converge.
        """
        tol = self.shoot_tol if tol is None else tol
        v = np.array(self._v_warm if v_guess is None else v_guess, dtype=float)
        try:
            return self._newton(kin, v, self._Gv, sim, tol, accept, max_iter)
        except ShootingError as first:
            if not np.any(v) and self._Gv is None:
                raise
            try:
                return self._newton(kin, np.zeros(3), None, sim, tol, accept, max_iter)
            except ShootingError:
                raise first from None

    def _newton(self, kin, v, Gv, sim, tol, accept, max_iter):
        """One damped-Newton search (:func:`flapgym.sim.shooting.shoot`) on the x and z
        velocity components: forward-difference Jacobian with Broyden updates, steps of at
        most 1 m/s, 6 trials per step with sufficient decrease, |v0| <= 20 m/s."""
        iv = list(_IV)

        def resid(z):
            vv = np.zeros(3)
            vv[iv] = z
            try:
                yT = self._flight(kin, vv, False, sim).y_T[0]
            except ShootingError as e:
                return None, None, None, str(e)
            return yT[3:][iv] - z, None, yT

        res = shoot(resid, np.asarray(v, dtype=float)[iv], tol=tol, max_iter=max_iter, max_halvings=6,
                    broyden=True, jacobian=Gv, fd_step=1e-6, max_step=1.0, limit=20.0, limit_fails=True,
                    decrease=1e-4, trial_failure_fails=True, accept=accept, messages=_SHOOT_MESSAGES)
        if res.status < 0:
            raise ShootingError(res.message)
        v = np.zeros(3)
        v[iv] = res.z
        self._Gv = res.jacobian
        self._v_warm = v.copy()
        return v, res.residual, {"y_T": res.point.data}

    def evaluate(self, u: np.ndarray) -> Evaluation:
        """:meth:`_evaluate` at u, cached by u (the 64 newest kept); ``n_sim`` the simulations it took."""
        u = np.ascontiguousarray(u, dtype=float)
        key = u.tobytes()
        ev = self._cache.get(key)
        if ev is not None:
            return ev
        n0 = self.n_sim
        ev = self._evaluate(u)
        ev.n_sim = self.n_sim - n0
        self._cache[key] = ev
        if len(self._cache) > 64:
            self._cache.popitem(last=False)
        return ev

    def _evaluate(self, u: np.ndarray) -> Evaluation:
        """Shoot for v*, then fly one wingbeat with the objective."""
        kin = self.kin(u)
        v, r, _ = self.shoot(kin)
        out = self._flight(kin, v, True)
        x_T = out.x_T[0]
        X = x_T[list(_IV)] - self.target(kin)[list(_IV)]
        return Evaluation(u=u.copy(), v0=v.copy(), shoot_residual=r, X=X.copy(),
                          E_int=float(out.energy_integral[0]), T_int=float(out.torque_integral[0]), J=float(out.J[0]))

    def gradient(self, u: np.ndarray) -> dict[str, np.ndarray]:
        """Reduced gradients at u: ``E_int``, ``T_int`` (n,), ``X`` (2, n), ``v0`` (2, n) (x, z)."""
        u = np.ascontiguousarray(u, dtype=float)
        key = u.tobytes()
        g = self._gcache.get(key)
        if g is not None:
            return g
        ev = self.evaluate(u)
        base = self.kin(u)
        n = self.n
        h = self.h_fd
        kins = np.tile(base, (n + 3, 1))
        v0s = np.tile(ev.v0, (n + 3, 1))
        du = np.empty(n)
        for j in range(n):
            # step inward at the upper bound so the kinematics stay inside the box
            du[j] = -h if u[j] + h > 1.0 else h
            kins[1 + j, self._kslot[j]] += du[j] * (self.hi[j] - self.lo[j])
        for j, c in enumerate(_IV):
            v0s[1 + n + j, c] += h * self.v_scale
        br = self._batch(kins, v0s)
        self.n_sim += n + 3
        xt = self.target(kins)
        F = np.column_stack([br.x_T[:, 0] - xt[:, 0], br.x_T[:, 2] - xt[:, 2],
                             br.v_T[:, 0], br.v_T[:, 2], br.energy_integral, br.torque_integral])
        if not np.all(np.isfinite(F)):
            raise ShootingError("simulation failed while differencing: non-finite result")
        Fu = (F[1 : n + 1] - F[0]).T / du  # (6, n)
        Fv = (F[n + 1 :] - F[0]).T / (h * self.v_scale)  # (6, 2)
        Gv = Fv[2:4] - np.eye(2)
        Gu = Fu[2:4]
        try:
            S = -np.linalg.solve(Gv, Gu)  # dv*/du (2, n)
        except np.linalg.LinAlgError:
            raise ShootingError("singular velocity-map Jacobian") from None
        self._Gv = Gv
        D = Fu + Fv @ S
        g = {"X": D[0:2], "v0": S, "E_int": D[4], "T_int": D[5]}
        self._gcache[key] = g
        if len(self._gcache) > 16:
            self._gcache.popitem(last=False)
        return g

    def _batch(self, kins: np.ndarray, v0s: np.ndarray) -> RunResult:
        """The finite-difference rows in one batched call (from x = 0)."""
        r = self.sim.run(kins, np.hstack([np.zeros((kins.shape[0], 3)), v0s]), n_samples=self.n_samples)
        if np.any(r.status != 0):
            raise ShootingError("simulation failed while differencing: "
                                + STATUS_MESSAGES.get(int(r.status[r.status != 0][0]), "unknown status"))
        return r

    # -- full-space formulation (v0 as variables) -------------------------------------
    def eq_scales(self) -> np.ndarray:
        """Scales of the equality rows ``[X (2), G (n_state)]`` of :meth:`residuals_full`:
        a wing length (m) for the position, a wing length per wingbeat for the velocity."""
        ls, vs = self.length_scale, self.length_scale * self.insect.f_n
        return np.array([ls, ls, vs, vs])

    def start_w(self, u0: np.ndarray) -> np.ndarray:
        """The full formulation's initial w at u0: the shot periodic velocity (v0 = 0 if shooting fails)."""
        try:
            v_start = self.evaluate(u0).v0
        except ShootingError:
            v_start = np.zeros(3)
        return np.clip(self.w_of_v(v_start), 0.0, 1.0)

    def working_feasible(self, F: np.ndarray) -> bool:
        """Whether :meth:`residuals_full` rows ``F`` are periodic enough to be the local phase's
        best iterate: |X| and |G| <= 1e-5 (m, m/s)."""
        return bool(np.max(np.abs(F[0:2])) <= 1e-5 and np.max(np.abs(F[2:2 + self.n_state])) <= 1e-5)

    def start_y(self, u0: np.ndarray, deadline: float | None = None) -> np.ndarray:
        """The full formulation's start ``(u, w)`` from u0: u0 and :meth:`start_w`."""
        return np.concatenate([u0, self.start_w(u0)])

    def v_of_w(self, w: np.ndarray) -> np.ndarray:
        """v0 (3,) from its normalised x and z components w in [0, 1]^2 (bounds [-2, 2] m/s)."""
        lo, hi = V0_BOUNDS
        v = np.zeros(3)
        v[list(_IV)] = lo + np.asarray(w, dtype=float) * (hi - lo)
        return v

    def w_of_v(self, v: np.ndarray) -> np.ndarray:
        lo, hi = V0_BOUNDS
        return (np.asarray(v, dtype=float)[list(_IV)] - lo) / (hi - lo)

    def residuals_full(self, y: np.ndarray) -> np.ndarray:
        """At y = (u, w): [X (2, m), G = v(T) - v0 (2, m/s), E_int, T_int] from one wingbeat
        (no shooting). Cached by y."""
        y = np.ascontiguousarray(y, dtype=float)
        key = b"F" + y.tobytes()
        F = self._fcache.get(key)
        if F is None:
            u, v = y[: self.n], self.v_of_w(y[self.n :])
            kin = self.kin(u)
            out = self._flight(kin, v, True)
            yT = out.y_T[0]
            xt = self.target(kin)
            F = self._keep_residuals(key, np.array([yT[0] - xt[0], yT[2] - xt[2], yT[3] - v[0], yT[5] - v[2],
                                                    out.energy_integral[0], out.torque_integral[0]]))
        return F

    def _keep_residuals(self, key: bytes, F: np.ndarray) -> np.ndarray:
        """``F`` cached under ``key`` (the 64 newest kept); a non-finite residual raises
        :class:`ShootingError` instead."""
        if not np.all(np.isfinite(F)):
            raise ShootingError("simulation failed: non-finite result")
        self._fcache[key] = F
        if len(self._fcache) > 64:
            self._fcache.popitem(last=False)
        return F

    def jacobian_full(self, y: np.ndarray) -> np.ndarray:
        """d residuals_full / dy (6, n + 2) by forward differences in one batched call."""
        y = np.ascontiguousarray(y, dtype=float)
        key = b"D" + y.tobytes()
        D = self._fcache.get(key)
        if D is not None:
            return D
        n, h = self.n, self.h_fd
        u, v = y[:n], self.v_of_w(y[n:])
        m = n + 2
        kins = np.tile(self.kin(u), (m + 1, 1))
        v0s = np.tile(v, (m + 1, 1))
        steps = np.where(y + h > 1.0, -h, h)
        for j in range(n):
            kins[1 + j, self._kslot[j]] += steps[j] * (self.hi[j] - self.lo[j])
        lo, hi = V0_BOUNDS
        for j, c in enumerate(_IV):
            v0s[1 + n + j, c] += steps[n + j] * (hi - lo)
        br = self._batch(kins, v0s)
        self.n_sim += m + 1
        xt = self.target(kins)
        F = np.column_stack([br.x_T[:, 0] - xt[:, 0], br.x_T[:, 2] - xt[:, 2],
                             br.v_T[:, 0] - v0s[:, 0], br.v_T[:, 2] - v0s[:, 2],
                             br.energy_integral, br.torque_integral])
        if not np.all(np.isfinite(F)):
            raise ShootingError("simulation failed while differencing: non-finite result")
        D = (F[1:] - F[0]).T / steps
        self._fcache[key] = D
        return D

    # -- verification -----------------------------------------------------------------
    def verify(self, u: np.ndarray, v_guess: np.ndarray, *, rtol: float = 1e-10,
               n_samples: int = 1001) -> dict[str, Any]:
        """Re-shoot and re-simulate at a tight tolerance on the reference grid.

        Returns the gait (v0 from the tight shooting), J, dx (3,), dv (3,) and the
        constraint violation of the bounds and nonlinear constraints.
        """
        tight = Simulator(self.insect, self.options, rtol=rtol)
        kin = self.kin(np.clip(u, 0.0, 1.0))
        save = (self._v_warm, self._Gv)
        try:
            v, _, _ = self.shoot(kin, v_guess, sim=tight, tol=1e-12, accept=1e-9)
        finally:
            self._v_warm, self._Gv = save
        out = self._flight(kin, v, True, tight, n_samples, grid=True)
        y = out.y[0]
        dx = y[-1, :3] - y[0, :3] - self.target(kin)
        dv = y[-1, 3:] - y[0, 3:]
        g = self.gait(u, v)
        return {
            "gait": g, "J": float(out.J[0]), "dx": dx.copy(), "dv": dv.copy(),
            "energy_integral": float(out.energy_integral[0]), "torque_integral": float(out.torque_integral[0]),
            "constraint_violation": g.constraint_violation(self.insect.f_n),
            "violations": g.violations(self.insect.f_n),
        }

    def describe(self) -> dict[str, Any]:
        d = {"insect": self.insect.name, "task": self.task, "abdomen": self.abdomen}
        if self.velocity is not None:
            d.update(speed=self.speed, climb_angle=self.climb_angle, velocity=self.velocity.tolist())
        return d | {"x_f": self.x_f.tolist(), "free_parameters": list(self.names), "fixed": dict(self.fixed),
                "n_samples": self.n_samples, "options": self.options.to_dict()}
