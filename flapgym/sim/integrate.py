"""The one integrator: adaptive Dormand-Prince 5(4) with dense output, compiled.

A method is data (its tableau, below) plus one step loop, as in SciPy's ``rk.py``.
Every simulation in flapgym (trajectories, objective, environments, optimizer,
Floquet, passive abdomen) goes through :func:`dp5`; the right-hand side is chosen by
an integer ``model`` code in :func:`flapgym.sim.models.rhs`, so the loop is compiled
once per model and never duplicated.

Dense output is the 4th-order continuous extension of Shampine (1986), so the
objective is sampled on its 1001-point grid without forcing the step size.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from flapgym.sim.models import rhs

__all__ = ["dp5", "STATUS_MESSAGES", "C", "A", "B", "E", "P"]

C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0])
A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    ]
)
B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
# error estimate weights (5th minus 4th order), over the 7 stages (FSAL)
E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
# dense output: y(t + s h) = y + h sum_k K_k (P[k] . [s, s^2, s^3, s^4])
P = np.array(
    [
        [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
        [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
        [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ]
)

SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0

STATUS_MESSAGES = {
    0: "The integration reached the end of the interval.",
    -1: "Too many steps: the maximum step count was reached before the end of the interval.",
    -2: "The state or its derivative became non-finite (NaN or inf).",
    -3: "The step size fell below the floating-point resolution of t.",
}


@njit(cache=True, nogil=True)
def dp5(model, kin, ins, t0, t1, y0, rtol, atol, h0, max_steps, t_eval, y_eval, y_end):
    """Integrate ``model`` from t0 to t1 (t1 > t0).

    Parameters: ``y0`` (n,) initial state; ``rtol`` scalar; ``atol`` (n,) absolute
    tolerances; ``h0`` initial step (s); ``t_eval`` (m,) increasing times in [t0, t1]
    at which the dense output is written into ``y_eval`` (m, n); ``y_end`` (n,)
    receives y(t1). Returns (status, nfev, n_accepted, n_rejected), status per
    :data:`STATUS_MESSAGES`.
    """
    n = y0.shape[0]
    K = np.empty((7, n))
    y = y0.copy()
    ynew = np.empty(n)
    tmp = np.empty(n)
    m_eval = t_eval.shape[0]
    j = 0
    # points at t0 exactly
    while j < m_eval and t_eval[j] <= t0:
        for i in range(n):
            y_eval[j, i] = y0[i]
        j += 1
    t = t0
    rhs(model, t, y, kin, ins, K[0])
    nfev = 1
    for i in range(n):
        if not np.isfinite(K[0, i]):
            y_end[:] = y
            return -2, nfev, 0, 0
    h = min(h0, t1 - t0)
    nacc = 0
    nrej = 0
    rejected = False
    steps = 0
    while t < t1:
        if steps >= max_steps:
            y_end[:] = y
            return -1, nfev, nacc, nrej
        steps += 1
        if h < 10.0 * abs(np.nextafter(t, np.inf) - t):
            y_end[:] = y
            return -3, nfev, nacc, nrej
        if t + h > t1 or t + 1.01 * h > t1:
            h = t1 - t
        # stages
        for s in range(1, 6):
            for i in range(n):
                acc = 0.0
                for q in range(s):
                    acc += A[s, q] * K[q, i]
                tmp[i] = y[i] + h * acc
            rhs(model, t + C[s] * h, tmp, kin, ins, K[s])
        for i in range(n):
            acc = 0.0
            for q in range(6):
                acc += B[q] * K[q, i]
            ynew[i] = y[i] + h * acc
        tn = t + h if t + h < t1 else t1
        rhs(model, tn, ynew, kin, ins, K[6])
        nfev += 6
        err = 0.0
        finite = True
        for i in range(n):
            if not (np.isfinite(ynew[i]) and np.isfinite(K[6, i])):
                finite = False
                break
            e = 0.0
            for q in range(7):
                e += E[q] * K[q, i]
            sc = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
            r = h * e / sc
            err += r * r
        if not finite:
            if h > 1e-6 * (t1 - t0):
                h *= 0.25
                rejected = True
                nrej += 1
                continue
            y_end[:] = y
            return -2, nfev, nacc, nrej
        err = np.sqrt(err / n)
        if err < 1.0:
            # dense output for eval points in (t, tn]
            while j < m_eval and t_eval[j] <= tn:
                th = (t_eval[j] - t) / h
                th2 = th * th
                for i in range(n):
                    acc = 0.0
                    for q in range(7):
                        acc += K[q, i] * (P[q, 0] * th + P[q, 1] * th2 + P[q, 2] * th2 * th + P[q, 3] * th2 * th2)
                    y_eval[j, i] = y[i] + h * acc
                j += 1
            if err == 0.0:
                factor = MAX_FACTOR
            else:
                factor = min(MAX_FACTOR, SAFETY * err ** -0.2)
            if rejected:
                factor = min(1.0, factor)
            t = tn
            for i in range(n):
                y[i] = ynew[i]
                K[0, i] = K[6, i]
            h *= factor
            rejected = False
            nacc += 1
        else:
            h *= max(MIN_FACTOR, SAFETY * err ** -0.2)
            rejected = True
            nrej += 1
    # eval points at t1 (rounding)
    while j < m_eval:
        for i in range(n):
            y_eval[j, i] = y[i]
        j += 1
    y_end[:] = y
    return 0, nfev, nacc, nrej
