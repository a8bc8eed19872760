"""Damped Newton shooting for periodic orbits: one solver for the optimizer and the Floquet module.

A periodic wingbeat solves ``G(z) = F(z) - z = 0``, where ``F`` maps the start of a
wingbeat to its end (the velocity v(T) as a function of v(0) for the prescribed
kinematics, paper section 3 eqs 20-21 and section 4.1). :func:`shoot` solves it by
damped Newton steps ``dz = -J^-1 G`` with step halving; the caller supplies the map
and says where the Jacobian ``J = dG/dz`` comes from:

- from the map itself (``fun`` returns it, e.g. ``A - I`` with A the velocity block of
  the variational monodromy, :mod:`flapgym.stability.floquet`), fresh at every iterate;
- or by forward differences of ``fun`` (``fun`` returns ``None`` for it), optionally kept
  between iterations by Broyden's rank-one update and rebuilt when progress stalls
  (:class:`flapgym.baselines.problem.Problem`, 2 unknowns).

The solver never raises for a diverging or failing search: it returns a
:class:`ShootResult` whose ``status`` and ``message`` say what happened (callers that
want an exception raise it from the result).

>>> import numpy as np
>>> from flapgym.sim.shooting import shoot
>>> def fun(z):  # the map z -> 0.5 z + 1 has the fixed point z = 2; G = F(z) - z
...     return -0.5 * z + 1.0, -0.5 * np.eye(1), None
>>> res = shoot(fun, np.zeros(1), tol=1e-12, max_iter=5)
>>> res.status, res.z.tolist(), res.iterations
(0, [2.0], 1)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

__all__ = ["shoot", "ShootResult", "Point", "MESSAGES", "STATUS"]

#: ``ShootResult.status`` values.
STATUS = {
    0: "converged: |G| < tol",
    1: "not converged, best iterate accepted: |G| < accept",
    -1: "the map failed (e.g. the simulation failed)",
    -2: "no convergence (iteration limit, singular Jacobian, non-finite step, divergence)",
}

#: Default message of each ``ShootResult.reason`` (str.format fields: r (|G|), it (Newton
#: iterations), max_iter, tol, z (the iterate, list), size (max |z|), limit, why (the map's
#: failure text)); ``shoot(messages=...)`` replaces any of them.
MESSAGES = {
    "converged": "periodic orbit found: |G| = {r:.3g} after {it} Newton iterations",
    "accepted": "best iterate accepted: |G| = {r:.3g} after {max_iter} iterations",
    "max_iter": "no periodic orbit within {max_iter} Newton iterations: |G| = {r:.3g} (tolerance {tol:g})",
    "map_failed": "the map failed at z = {z}: {why}",
    "singular": "the Newton matrix is singular",
    "nonfinite_step": "the Newton step is not finite",
    "limit": "the search diverged: max |z| = {size:.3g} > {limit:g}",
    "diverged": "the search diverges: no damped Newton step reduces |G| = {r:.3g} "
                "and the fallback leaves max |z| <= {limit:g}",
}


@dataclass(frozen=True, eq=False)
class Point:
    """One evaluation of the map at ``z``: ``G`` (None if the map failed there), its norm
    ``r``, the Jacobian ``J`` if the map provided one, the map's ``data`` (anything,
    e.g. the simulation run) and ``why`` (the map's failure text)."""

    z: np.ndarray
    G: np.ndarray | None
    r: float
    J: np.ndarray | None
    data: Any
    why: str = ""

    @property
    def ok(self) -> bool:
        return self.G is not None


@dataclass(frozen=True, eq=False)
class ShootResult:
    """Outcome of :func:`shoot`.

    ``z`` the final iterate (the accepted best one for status 1), ``point`` its
    :class:`Point` (with the map's data), ``residual`` |G(z)|, ``history`` |G| at each
    iterate (the start included), ``iterations`` the Newton steps taken, ``jacobian``
    the Newton matrix last used (the Broyden-updated one in that mode; None if no step
    was taken and none was given), ``status`` (:data:`STATUS`), ``reason`` (a key of
    :data:`MESSAGES`), ``message``.
    """

    z: np.ndarray
    point: Point
    residual: float
    history: list[float]
    iterations: int
    jacobian: np.ndarray | None
    status: int
    reason: str
    message: str
    nfev: int = 0

    @property
    def converged(self) -> bool:
        return self.status == 0

    @property
    def success(self) -> bool:
        return self.status >= 0


def shoot(fun: Callable[[np.ndarray], tuple], z0: np.ndarray, *, tol: float, max_iter: int,
          max_halvings: int = 8, broyden: bool = False, jacobian: np.ndarray | None = None,
          fd_step: float = 1e-6, max_step: float | None = None, limit: float = np.inf,
          limit_fails: bool = False, decrease: float = 0.0, trial_failure_fails: bool = False,
          fallback: Callable[[Point], np.ndarray] | None = None, accept: float | None = None,
          messages: dict[str, str] | None = None) -> ShootResult:
    """Damped Newton on ``G(z) = 0`` from ``z0``.

    ``fun(z)`` returns ``(G, J, data)``: the residual (n,), the Jacobian dG/dz (n, n) or
    None, and anything the caller wants back (:attr:`ShootResult.point`); on failure
    ``(None, None, data, why)``.

    Jacobian: if ``fun`` returns one and ``broyden`` is False, each iterate's own;
    otherwise forward differences of ``fun`` with step ``fd_step * max(1, max |z|)``.
    With ``broyden=True`` the Jacobian (starting from ``jacobian`` if given, a warm
    start) is updated by Broyden's rank-one formula after every step and rebuilt by
    differences when the residual did not halve in the last step.

    Step: ``dz = -J^-1 G``, scaled down to length ``max_step`` if longer; then up to
    ``max_halvings`` trials ``z + lam dz``, lam = 1, 1/2, 1/4, ..., accepting the first
    with ``|G_new| < |G| (1 - decrease lam)`` or ``|G_new| < tol``. A trial with
    ``max |z| > limit`` ends the search (``limit_fails``) or is halved; a trial where the
    map fails ends it (``trial_failure_fails``) or is halved. When no trial is accepted,
    ``fallback(point)`` gives the next iterate (e.g. one wingbeat of flight, z <- F(z))
    if given, else the last trial is taken.

    Stops when ``|G| < tol`` (status 0) or after ``max_iter`` steps; then, if ``accept``
    is given, the best iterate is returned, with status 1 if its residual is below
    ``max(tol, accept)`` (else -2). ``messages`` replaces entries of :data:`MESSAGES`.
    """
    msgs = MESSAGES if messages is None else {**MESSAGES, **messages}
    nfev = 0

    def evaluate(z: np.ndarray) -> Point:
        nonlocal nfev
        nfev += 1
        out = fun(z)
        G, J, data = out[0], out[1], out[2]
        if G is None:
            return Point(z, None, float("nan"), None, data, str(out[3]) if len(out) > 3 else "")
        return Point(z, G, float(np.linalg.norm(G)), J, data)

    hist: list[float] = []
    it = 0
    J = jacobian
    stalls = 0

    def done(p: Point, status: int, reason: str, **kw: Any) -> ShootResult:
        fields = {"r": p.r, "it": it, "max_iter": max_iter, "tol": tol, "z": p.z.tolist(), "limit": limit,
                  "why": p.why, "size": float("nan")}
        fields.update(kw)
        return ShootResult(z=p.z, point=p, residual=p.r, history=hist, iterations=it, jacobian=J, status=status,
                           reason=reason, message=msgs[reason].format(**fields), nfev=nfev)

    cur = evaluate(np.array(z0, dtype=float))
    best = cur
    while True:
        if not cur.ok:
            return done(cur, -1, "map_failed")
        hist.append(cur.r)
        if cur.r < tol:
            return done(cur, 0, "converged")
        if it >= max_iter:
            if accept is None:
                return done(cur, -2, "max_iter")
            if best.r < max(tol, accept):
                return done(best, 1, "accepted")
            return done(best, -2, "max_iter")
        z, G, r = cur.z, cur.G, cur.r
        if broyden:
            if J is None or stalls > 0:
                J = _fd_jacobian(evaluate, cur, fd_step)
                if not isinstance(J, np.ndarray):
                    return done(J, -1, "map_failed")
        elif cur.J is not None:
            J = cur.J
        else:
            J = _fd_jacobian(evaluate, cur, fd_step)
            if not isinstance(J, np.ndarray):
                return done(J, -1, "map_failed")
        try:
            dz = -np.linalg.solve(J, G)
        except np.linalg.LinAlgError:
            return done(cur, -2, "singular")
        if not np.all(np.isfinite(dz)):
            return done(cur, -2, "nonfinite_step")
        if max_step is not None:
            nd = float(np.linalg.norm(dz))
            if not np.isfinite(nd):
                return done(cur, -2, "nonfinite_step")
            if nd > max_step:
                dz *= max_step / nd
        lam = 1.0
        it += 1
        new: Point | None = None
        for _ in range(max_halvings):
            zn = z + lam * dz
            size = float(np.max(np.abs(zn)))
            if size > limit:
                if limit_fails:
                    return done(cur, -2, "limit", size=size)
                lam *= 0.5
                new = None
                continue
            new = evaluate(zn)
            if not new.ok:
                if trial_failure_fails:
                    return done(new, -1, "map_failed")
            elif new.r < r * (1 - decrease * lam) or new.r < tol:
                break
            lam *= 0.5
        else:
            if fallback is not None:
                zn = fallback(cur)
                if not (np.all(np.isfinite(zn)) and np.max(np.abs(zn)) <= limit):
                    return done(cur, -2, "diverged")
                new = evaluate(zn)
            elif new is None or not new.ok:
                return done(cur, -2, "diverged")
        if broyden and new.ok:
            step = lam * dz
            J = J + np.outer(new.G - G - J @ step, step) / float(step @ step)
            stalls = stalls + 1 if new.r > 0.5 * r else 0
        cur = new
        if cur.ok and cur.r < best.r:
            best = cur


def _fd_jacobian(evaluate: Callable[[np.ndarray], Point], cur: Point, fd_step: float) -> np.ndarray | Point:
    """Forward-difference dG/dz at ``cur`` (one map evaluation per column); the failing
    :class:`Point` if the map fails."""
    z, G = cur.z, cur.G
    J = np.empty((G.shape[0], z.shape[0]))
    h = fd_step * max(1.0, float(np.max(np.abs(z))))
    for j in range(z.shape[0]):
        zp = z.copy()
        zp[j] += h
        p = evaluate(zp)
        if not p.ok:
            return p
        J[:, j] = (p.G - G) / h
    return J
