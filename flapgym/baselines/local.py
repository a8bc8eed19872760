"""Local constrained phase: SLSQP from one start, then a tight-tolerance check.

Two formulations (docs/optimizer.md has the measurements that chose the default):

- :func:`local_solve_full` (default): variables ``(u, w, sigma)``: the normalised free
  parameters, the normalised initial velocity (x and z) and an epigraph variable for the
  energy term; position and velocity periodicity are four equality constraints.
- :func:`local_solve` (reduced): variables ``(u, sigma)``; v0 = v*(u) is shot inside every
  evaluation and only the position residual is a constraint (gradients by the implicit
  function theorem, :meth:`Problem.gradient`); v* within [-2, 2] m/s is an inequality.

In both, the objective ``sigma + w2 T_int / J_s`` is smooth although eq 19 takes
``|int E dt|`` (``sigma >= +-w1 E_int / J_s``); the two nonlinear constraints of Table 1 are
linear in u. :func:`polish` re-shoots v0 at rel 1e-10 and corrects the position residual.
"""

from __future__ import annotations

import math
import time
from typing import Any, Callable

import numpy as np
from scipy.optimize import minimize

from flapgym.baselines.problem import Problem, ShootingError
from flapgym.model.gait import V0_BOUNDS
from flapgym.sim.simulate import objective_J, objective_terms

__all__ = ["local_solve", "local_solve_full", "polish", "Deadline"]


class _Penalty:
    """Stand-in evaluation for a trial point whose shooting failed."""

    def __init__(self, v0, X, T_int):
        self.v0 = np.asarray(v0, dtype=float)
        self.X = np.array([X, X])
        self.E_int = 0.0
        self.T_int = T_int
        self.J = float("inf")


class Deadline(Exception):
    """The wall-clock budget ran out inside a local solve."""


def local_solve(prob: Problem, u0: np.ndarray, *, maxiter: int = 150, ftol: float = 1e-10,
                deadline: float | None = None, J_scale: float | None = None,
                callback: Callable[[dict[str, Any]], None] | None = None) -> dict[str, Any]:
    """SLSQP from u0. Returns the final point, its evaluation, the iterate history and why it stopped."""
    prob.reset()
    u0 = np.clip(np.asarray(u0, dtype=float), 0.0, 1.0)
    ev0 = prob.evaluate(u0)
    Js = float(J_scale or ev0.J)
    if not (math.isfinite(Js) and Js > 0):
        raise ShootingError(f"objective at the start is not a positive number ({Js!r})")
    ls = prob.length_scale
    vlo, vhi = V0_BOUNDS
    n = prob.n
    A, b = prob.linear_constraints()

    failed: dict[bytes, str] = {}

    def evaluate(u):
        """The evaluation at u; a point where shooting fails gets a large objective and
        residual, so SLSQP's line search backs off instead of the start ending."""
        key = np.ascontiguousarray(u).tobytes()
        try:
            return prob.evaluate(u)
        except ShootingError as e:
            failed[key] = str(e)
            return _Penalty(ev_last["ev"].v0, 10.0 * ls, 1e3 * Js / objective_terms(0.0, 1.0)[1])

    ev_last = {"ev": ev0}

    def check_time() -> None:
        if deadline is not None and time.monotonic() > deadline:
            raise Deadline()

    def f(z):
        check_time()
        ev = evaluate(z[:n])
        return z[n] + objective_terms(ev.E_int, ev.T_int)[1] / Js

    def df(z):
        check_time()
        g = prob.gradient(z[:n])
        return np.concatenate([objective_terms(g["E_int"], g["T_int"])[1] / Js, [1.0]])

    def c_eq(z):
        check_time()
        return evaluate(z[:n]).X / ls

    def dc_eq(z):
        check_time()
        return np.hstack([prob.gradient(z[:n])["X"] / ls, np.zeros((2, 1))])

    def c_in(z):
        check_time()
        ev = evaluate(z[:n])
        e = objective_terms(ev.E_int, ev.T_int)[0] / Js
        v = ev.v0[[0, 2]]
        return np.concatenate([[z[n] - e, z[n] + e], vhi - v, v - vlo, A @ z[:n] + b])

    def dc_in(z):
        check_time()
        g = prob.gradient(z[:n])
        de = objective_terms(g["E_int"], g["T_int"])[0] / Js
        S = g["v0"]
        rows = np.vstack([-de, de, -S, S, A])
        col = np.zeros((rows.shape[0], 1))
        col[0:2, 0] = 1.0
        return np.hstack([rows, col])

    history: list[dict[str, Any]] = []
    best: dict[str, Any] = {}
    last: dict[str, np.ndarray] = {}

    def record(z) -> None:
        ev = prob.evaluate(z[:n])
        ev_last["ev"] = ev
        last["u"] = ev.u.copy()
        viol = max(0.0, float(np.max(-(A @ z[:n] + b))))
        h = {"it": len(history), "J": ev.J, "dx": float(np.max(np.abs(ev.X))), "viol": viol, "n_sim": prob.n_sim}
        history.append(h)
        if h["dx"] <= 1e-5 and viol <= 1e-9 and (not best or ev.J < best["J"]):
            best.update(J=ev.J, u=ev.u.copy(), v0=ev.v0.copy())
        if callback:
            callback(h)

    z0 = np.concatenate([u0, [abs(objective_terms(ev0.E_int, ev0.T_int)[0] / Js)]])
    record(z0)
    bnds = [(0.0, 1.0)] * n + [(0.0, None)]
    stop = "converged"
    status = 0
    try:
        res = minimize(f, z0, jac=df, method="SLSQP", bounds=bnds,
                       constraints=[{"type": "eq", "fun": c_eq, "jac": dc_eq},
                                    {"type": "ineq", "fun": c_in, "jac": dc_in}],
                       options={"maxiter": maxiter, "ftol": ftol}, callback=record)
        z = res.x
        stop = f"SLSQP: {res.message}"
        status = int(res.status)
        nit = int(res.nit)
    except Deadline:
        stop = "time budget exhausted"
        status = -2
        nit = len(history) - 1
        z = None
    except ShootingError as e:
        stop = f"stopped at the best iterate: {e}"
        status = -3
        nit = len(history) - 1
        z = None
    if z is None or not np.all(np.isfinite(z)):
        u = best["u"] if best else last["u"]
    else:
        u = np.clip(z[:n], 0.0, 1.0)
        # SLSQP returns its last iterate; keep the best feasible one if that is better
        try:
            evf = prob.evaluate(u)
            if best and (np.max(np.abs(evf.X)) > 1e-5 or evf.J > best["J"]):
                u = best["u"]
        except ShootingError:
            u = best["u"] if best else last["u"]
    ev = prob.evaluate(u)
    return {"u": np.asarray(u, dtype=float), "v0": ev.v0, "J": ev.J, "X": ev.X, "status": status,
            "message": stop, "nit": nit, "n_sim": prob.n_sim, "history": history}


def local_solve_full(prob: Problem, u0: np.ndarray, *, maxiter: int = 200, ftol: float = 1e-10,
                     deadline: float | None = None, w0: np.ndarray | None = None,
                     callback: Callable[[dict[str, Any]], None] | None = None) -> dict[str, Any]:
    """SLSQP over ``y = (u, w, sigma)``, w the normalised (v0_x, v0_z): the velocity
    periodicity is two more equality constraints instead of being shot for in every
    evaluation. v0 starts at ``w0`` if given, else at the shot periodic velocity of u0 (v0 = 0
    if shooting fails; ``prob.start_y``). Same result dict as :func:`local_solve`."""
    prob.reset()
    n = prob.n
    u0 = np.clip(np.asarray(u0, dtype=float), 0.0, 1.0)
    if w0 is None:
        y0 = prob.start_y(u0, deadline=deadline)
        u0 = y0[:n]
    else:
        y0 = np.concatenate([u0, np.clip(np.asarray(w0, dtype=float), 0.0, 1.0)])
    F0 = prob.residuals_full(y0)
    Js = float(objective_J(F0[-2], F0[-1]))
    if not (math.isfinite(Js) and Js > 0):
        raise ShootingError(f"objective at the start is not a positive number ({Js!r})")
    ls = prob.length_scale
    # equality rows [X (2), G (n_state)] over their scales (a wing length; a wing length per wingbeat)
    sc = prob.eq_scales()
    ne = sc.shape[0]
    A, b = prob.linear_constraints()
    m = n + prob.n_state
    good = {"F": F0}

    def F(z):
        if deadline is not None and time.monotonic() > deadline:
            raise Deadline()
        try:
            Fz = prob.residuals_full(z[:m])
            good["F"] = Fz
            return Fz
        except ShootingError:
            Fp = good["F"].copy()
            Fp[0:2] = 10.0 * ls
            Fp[-1] = 1e3 * Js / objective_terms(0.0, 1.0)[1]
            return Fp

    def D(z):
        if deadline is not None and time.monotonic() > deadline:
            raise Deadline()
        return prob.jacobian_full(z[:m])

    def fun(z):
        return z[m] + objective_terms(0.0, F(z)[-1])[1] / Js

    def jac(z):
        return np.concatenate([objective_terms(0.0, D(z)[-1])[1] / Js, [1.0]])

    def ceq(z):
        return F(z)[0:ne] / sc

    def dceq(z):
        return np.hstack([D(z)[0:ne] / sc[:, None], np.zeros((ne, 1))])

    def cin(z):
        e = objective_terms(F(z)[-2], 0.0)[0] / Js
        return np.concatenate([[z[m] - e, z[m] + e], A @ z[:n] + b])

    def dcin(z):
        de = objective_terms(D(z)[-2], 0.0)[0] / Js
        rows = np.vstack([np.concatenate([-de, [1.0]]), np.concatenate([de, [1.0]]),
                          np.hstack([A, np.zeros((A.shape[0], m - n + 1))])])
        return rows

    history: list[dict[str, Any]] = []
    best: dict[str, Any] = {}
    last: dict[str, Any] = {}

    def record(z) -> None:
        Fz = prob.residuals_full(z[:m])
        J = float(objective_J(Fz[-2], Fz[-1]))
        viol = max(0.0, float(np.max(-(A @ z[:n] + b))))
        h = {"it": len(history), "J": J, "dx": float(np.max(np.abs(Fz[0:2]))),
             "dv": float(np.max(np.abs(Fz[2:ne]))), "viol": viol, "n_sim": prob.n_sim}
        history.append(h)
        last["y"] = np.array(z[:m], dtype=float)
        if prob.working_feasible(Fz) and viol <= 1e-9 and (not best or J < best["J"]):
            best.update(J=J, y=np.array(z[:m], dtype=float))
        if callback:
            callback(h)

    z0 = np.concatenate([y0, [abs(objective_terms(F0[4], F0[5])[0] / Js)]])
    record(z0)
    status, nit = 0, 0
    try:
        res = minimize(fun, z0, jac=jac, method="SLSQP", bounds=[(0.0, 1.0)] * m + [(0.0, None)],
                       constraints=[{"type": "eq", "fun": ceq, "jac": dceq},
                                    {"type": "ineq", "fun": cin, "jac": dcin}],
                       options={"maxiter": maxiter, "ftol": ftol}, callback=record)
        stop, status, nit = f"SLSQP: {res.message}", int(res.status), int(res.nit)
        y = np.clip(res.x[:m], 0.0, 1.0)
        try:
            Fy = prob.residuals_full(y)
            J = objective_J(Fy[-2], Fy[-1])
            if best and (not prob.working_feasible(Fy) or J > best["J"]):
                y = best["y"]
        except ShootingError:
            y = best["y"] if best else last["y"]
    except Deadline:
        stop, status, nit = "time budget exhausted", -2, len(history) - 1
        y = best["y"] if best else last["y"]
    except ShootingError as e:
        stop, status, nit = f"stopped at the best iterate: {e}", -3, len(history) - 1
        y = best["y"] if best else last["y"]
    Fy = prob.residuals_full(y)
    return {"u": y[:n].copy(), "v0": prob.v_of_w(y[n:]), "w": y[n:].copy(),
            "J": float(objective_J(Fy[-2], Fy[-1])),
            "X": Fy[0:2].copy(), "status": status, "message": stop, "nit": nit, "n_sim": prob.n_sim,
            "history": history}


def polish(prob: Problem, u: np.ndarray, v0: np.ndarray, *, w: np.ndarray | None = None, rtol: float = 1e-10,
           tol: float = 2e-6, max_iter: int = 4) -> tuple[np.ndarray, dict[str, Any]]:
    """Check at a tight tolerance; if the position residual exceeds ``tol`` m, take minimum-norm
    Gauss-Newton steps on it (gradients at the working tolerance) until it does not.
    A free-thorax problem polishes its orbit itself (``prob.polish``, from the state ``w``)."""
    if prob.body == "free":
        return prob.polish(u, w, rtol=rtol, tol=tol, max_iter=max_iter)
    u = prob.project(u)
    ver = prob.verify(u, v0, rtol=rtol)
    for _ in range(max_iter):
        X = ver["dx"][[0, 2]]
        if np.max(np.abs(X)) <= tol:
            break
        g = prob.gradient(u)["X"]
        du = -np.linalg.lstsq(g, X, rcond=None)[0]
        u = prob.project(u + du)
        ver = prob.verify(u, ver["gait"].v0, rtol=rtol)
    return u, ver
