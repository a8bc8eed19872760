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
from numba import literally, njit

from flapgym.physics.dynamics import switch_values
from flapgym.sim import _aot
from flapgym.sim.models import (
    classify_state, derivative_after_switches, end_saltation, is_variational, jacobian, jacobian_max_age,
    jump_correction, jumps, MODEL_STATE_SIZE, mirror_symmetric, model_accept, model_dense, model_rhs, n_active_switch, n_switch,
    node_at, partner, saltation_apply,
    switch_saltation,
)

__all__ = ["dp5", "dp5_kernel", "dp5_step", "locate_switches", "dense_output", "STATUS_MESSAGES", "C", "A", "B", "E", "P"]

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
_JIT = dict(cache=True, nogil=True, error_model="numpy")

STATUS_MESSAGES = {
    0: "The integration reached the end of the interval.",
    -1: "Too many steps: the maximum step count was reached before the end of the interval.",
    -2: "The state or its derivative became non-finite (NaN or inf).",
    -3: "The step size fell below the floating-point resolution of t.",
}


@njit(**_JIT, inline="always")
def _dense(y, K, h, th, out):
    """out = y(t + th h) from the step's stages (4th-order continuous extension)."""
    th2 = th * th
    q0 = th
    q1 = th2
    q2 = th2 * th
    q3 = th2 * th2
    for i in range(y.shape[0]):
        acc = 0.0
        for q in range(7):
            acc += K[q, i] * (P[q, 0] * q0 + P[q, 1] * q1 + P[q, 2] * q2 + P[q, 3] * q3)
        out[i] = y[i] + h * acc


@njit(**_JIT, inline="always")
def _dense_accel(K, th):
    """d/dt of the dense output's velocity components (3..5) at step fraction th."""
    d0 = 1.0
    d1 = 2.0 * th
    d2 = 3.0 * th * th
    d3 = 4.0 * th * th * th
    a = [0.0, 0.0, 0.0]
    for i in range(3):
        acc = 0.0
        for q in range(7):
            acc += K[q, 3 + i] * (P[q, 0] * d0 + P[q, 1] * d1 + P[q, 2] * d2 + P[q, 3] * d3)
        a[i] = acc
    return (a[0], a[1], a[2])


# monomial coefficients of the cubic through s = 0, 1/3, 2/3, 1: c = VINV @ u
_V = np.array([[1.0, sv, sv * sv, sv**3] for sv in (0.0, 1 / 3, 2 / 3, 1.0)])
VINV = np.linalg.inv(_V)


@njit(**_JIT, inline="always")
def _poly(c0, c1, c2, c3, x):
    return c0 + x * (c1 + x * (c2 + x * c3))


@njit(**_JIT)
def _cubic_roots(u0, u1, u2, u3, roots):
    """Roots in (0, 1] of the cubic through (0, u0), (1/3, u1), (2/3, u2), (1, u3),
    in increasing order, written to ``roots``; returns their number (<= 3).

    The cubic is split at its extrema into monotone pieces and each piece with a sign
    change is bisected, so a switching function that crosses zero and back within
    one step is found, not only one whose end values differ in sign.
    """
    c0 = VINV[0, 0] * u0 + VINV[0, 1] * u1 + VINV[0, 2] * u2 + VINV[0, 3] * u3
    c1 = VINV[1, 0] * u0 + VINV[1, 1] * u1 + VINV[1, 2] * u2 + VINV[1, 3] * u3
    c2 = VINV[2, 0] * u0 + VINV[2, 1] * u1 + VINV[2, 2] * u2 + VINV[2, 3] * u3
    c3 = VINV[3, 0] * u0 + VINV[3, 1] * u1 + VINV[3, 2] * u2 + VINV[3, 3] * u3
    # breakpoints: 0, extrema in (0, 1), 1
    bp = np.empty(4)
    nb = 0
    bp[nb] = 0.0
    nb += 1
    qa = 3.0 * c3
    qb = 2.0 * c2
    qc = c1
    e1 = -1.0
    e2 = -1.0
    if qa != 0.0:
        disc = qb * qb - 4.0 * qa * qc
        if disc > 0.0:
            sq = np.sqrt(disc)
            r1 = (-qb - sq) / (2.0 * qa)
            r2 = (-qb + sq) / (2.0 * qa)
            e1 = min(r1, r2)
            e2 = max(r1, r2)
    elif qb != 0.0:
        e1 = -qc / qb
    if 0.0 < e1 < 1.0:
        bp[nb] = e1
        nb += 1
    if 0.0 < e2 < 1.0:
        bp[nb] = e2
        nb += 1
    bp[nb] = 1.0
    nb += 1
    nr = 0
    for i in range(nb - 1):
        lo = bp[i]
        hi = bp[i + 1]
        flo = _poly(c0, c1, c2, c3, lo) if i > 0 else u0
        fhi = _poly(c0, c1, c2, c3, hi) if i < nb - 2 else u3
        if flo == 0.0 or fhi == 0.0 or (flo < 0.0) == (fhi < 0.0):
            continue
        # Illinois iteration on the bracket [lo, hi]
        side = 0
        xr = lo
        for _ in range(60):
            xr = (lo * fhi - hi * flo) / (fhi - flo)
            fr = _poly(c0, c1, c2, c3, xr)
            if fr == 0.0 or hi - lo < 1e-13:
                break
            if (fr < 0.0) == (fhi < 0.0):
                hi = xr
                fhi = fr
                if side == -1:
                    flo *= 0.5
                side = -1
            else:
                lo = xr
                flo = fr
                if side == 1:
                    fhi *= 0.5
                side = 1
            if abs(fr) < 1e-15 * (abs(u0) + abs(u3)):
                break
        roots[nr] = xr
        nr += 1
    return nr


# dp5_step, locate_switches and dense_output are separate functions to read and test, but
# inlined into dp5_kernel (numba inline="always"): as compiled layers of their own they cost
# 3-4 % of a wingbeat (measured side by side, benchmarks/bench_inprocess.py), the price of the
# calls and of their arrays' reference counts, at no gain in compile time.
@njit(**_JIT, inline="always")
def dp5_step(model, t, t1, h, y, K, kin, ins, aux, atol, rtol, tmp, ynew):
    """One Dormand-Prince 5(4) step of size h from (t, y) with stage 0 in ``K[0]`` and the
    signs frozen in ``aux``: the stages ``K[1..6]`` (``K[6]`` at the new point, FSAL),
    ``ynew``; returns (tn, err, finite), err the RMS scaled error estimate."""
    n = y.shape[0]
    for s in range(1, 6):
        for i in range(n):
            acc = 0.0
            for q in range(s):
                acc += A[s, q] * K[q, i]
            tmp[i] = y[i] + h * acc
        model_rhs(model, t + C[s] * h, tmp, kin, ins, aux, K[s])
    for i in range(n):
        acc = 0.0
        for q in range(6):
            acc += B[q] * K[q, i]
        ynew[i] = y[i] + h * acc
    tn = t + h if t + h < t1 else t1
    model_rhs(model, tn, ynew, kin, ins, aux, K[6])
    err = 0.0
    for i in range(n):
        if not (np.isfinite(ynew[i]) and np.isfinite(K[6, i])):
            return tn, np.inf, False
        e = 0.0
        for q in range(7):
            e += E[q] * K[q, i]
        sc = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
        r = h * e / sc
        err += r * r
    return tn, np.sqrt(err / n), True


@njit(**_JIT, inline="always")
def locate_switches(model, t, tn, h, y, ynew, K, kin, ins, aux, ns, y13, y23, sv, roots,
                    flips, sfrom, sto, sstar):
    """The sign changes of the switching functions inside an accepted step (t, tn].

    Each function is evaluated at the step's four nodes s = 0, 1/3, 2/3, 1 (dense output
    between), fitted by the cubic through them and its roots in (0, 1] found
    (:func:`_cubic_roots`). Writes flip k's function ``flips[k]``, its signs before and after
    ``sfrom[k]``, ``sto[k]`` and its step fraction ``sstar[k]``; returns (nf, nq, nodes),
    nq the number of functions watched and nodes the four (frames, basis) of
    :func:`flapgym.sim.models.node_at` (the jumps need them)."""
    nd0 = node_at(model, t, y, kin, ins)
    nd3 = node_at(model, tn, ynew, kin, ins)
    _dense(y, K, h, 1.0 / 3.0, y13)
    nd1 = node_at(model, t + h / 3.0, y13, kin, ins)
    _dense(y, K, h, 2.0 / 3.0, y23)
    nd2 = node_at(model, t + 2.0 * h / 3.0, y23, kin, ins)
    nq = n_active_switch(model, ns, y, kin)
    switch_values(ins, nd0[1], nq, sv[0])
    switch_values(ins, nd1[1], nq, sv[1])
    switch_values(ins, nd2[1], nq, sv[2])
    switch_values(ins, nd3[1], nq, sv[3])
    nf = 0
    for q in range(nq):
        u0 = sv[0, q]
        u1 = sv[1, q]
        u2 = sv[2, q]
        u3 = sv[3, q]
        # cheap exclusion: four values of one sign, far from zero compared with
        # their variation, leave no room for a crossing within the step
        if u0 > 0.0 and u1 > 0.0 and u2 > 0.0 and u3 > 0.0 or u0 < 0.0 and u1 < 0.0 and u2 < 0.0 and u3 < 0.0:
            dmax = max(abs(u1 - u0), abs(u2 - u1), abs(u3 - u2))
            if min(abs(u0), abs(u1), abs(u2), abs(u3)) > 2.0 * dmax:
                continue
        sgn = aux[1 + q]
        if u0 == 0.0:
            # starts exactly on the surface: it takes the sign it moves to
            sgn = 1.0 if u1 > 0.0 else -1.0
            flips[nf] = q
            sfrom[nf] = aux[1 + q]
            sto[nf] = sgn
            sstar[nf] = 0.0
            nf += 1
        nr = _cubic_roots(u0, u1, u2, u3, roots)
        for k in range(nr):
            flips[nf] = q
            sfrom[nf] = sgn
            sgn = -sgn
            sto[nf] = sgn
            sstar[nf] = roots[k]
            nf += 1
    return nf, nq, (nd0, nd1, nd2, nd3)


@njit(**_JIT, inline="always")
def dense_output(model, t, tn, h, y, K, t_eval, y_eval, j, nf, Dn, sstar, Ajac, Zs, dAs, tmp, tmp2, ystar, cwk):
    """Write the dense output at the eval points ``t_eval[j:]`` in (t, tn] into ``y_eval``:
    the step's continuous extension (:func:`_dense`) plus each earlier switch's state
    correction (:func:`flapgym.sim.models.jump_correction`) and the model's own (the
    variational model's saltation, :func:`flapgym.sim.models.saltation_apply`).
    Returns the index of the first eval point after tn."""
    n = y.shape[0]
    m_eval = t_eval.shape[0]
    while j < m_eval and t_eval[j] <= tn:
        _dense(y, K, h, (t_eval[j] - t) / h, tmp)
        sp = (t_eval[j] - t) / h
        for f in range(nf):
            if sp > sstar[f]:
                jump_correction(model, Dn[f], sstar[f], sp, h, Ajac, tmp, tmp2, cwk)
        if is_variational(model):
            for i in range(n):
                ystar[i] = tmp[i]
            for f in range(nf):
                if sp > sstar[f]:
                    saltation_apply(model, Zs[f], dAs[f], Ajac, (sp - sstar[f]) * h, ystar, tmp)
        for i in range(n):
            y_eval[j, i] = tmp[i]
        model_dense(model, y_eval[j])
        j += 1
    return j


def dp5(model, kin, ins, t0, t1, y0, rtol, atol, h0, max_steps, t_eval, y_eval, y_end):
    """:func:`dp5_kernel` called from Python (arguments and results there); input arrays are
    passed C-contiguous, float64 and read-only, so one specialisation is compiled and runs
    whatever the caller holds (:func:`flapgym.sim._compile.kernel_input`)."""
    from flapgym.sim._compile import kernel_input as inp, read_only

    return _DP5_ENTRY[int(model)](inp(kin), read_only(ins), t0, t1, inp(y0), rtol, inp(atol), h0, max_steps,
                                  inp(t_eval), y_eval, y_end)


def _dp5_entry(code):
    @njit(**_JIT)
    def entry(kin, ins, t0, t1, y0, rtol, atol, h0, max_steps, t_eval, y_eval, y_end):
        return dp5_kernel(code, kin, ins, t0, t1, y0, rtol, atol, h0, max_steps, t_eval, y_eval, y_end)
    return entry


@njit(**_JIT)
def dp5_kernel(model, kin, ins, t0, t1, y0, rtol, atol, h0, max_steps, t_eval, y_eval, y_end):
    """Integrate ``model`` from t0 to t1 (t1 > t0).

    Parameters: ``y0`` (n,) initial state; ``rtol`` scalar; ``atol`` (n,) absolute
    tolerances; ``h0`` initial step (s); ``t_eval`` (m,) increasing times in [t0, t1]
    at which the dense output is written into ``y_eval`` (m, n); ``y_end`` (n,)
    receives y(t1). Returns (status, nfev, n_accepted, n_rejected), status per
    :data:`STATUS_MESSAGES`.

    Switches: each step is computed with the signs of the model's switching functions
    frozen at the step's start, so the stages see a smooth right-hand side and the
    embedded error estimate is valid. After an accepted step, every switching
    function whose sign changed is located by a cubic fit through four points of the
    step and the state is corrected for the jump of the derivative from the switching
    time to the step's end (trapezoidal in the jump; exact to second order in the time
    left in the step), in the dense output as well. Without this, each of the ~200
    small jumps per wingbeat costs an error the embedded estimate cannot see.

    The loop is :func:`dp5_step` (one step), :func:`locate_switches` (the sign changes
    inside an accepted step), the jump corrections (:func:`flapgym.sim.models.jumps`,
    :func:`flapgym.sim.models.jump_correction`) and :func:`dense_output`; what differs
    between models is in their hooks (:mod:`flapgym.sim.models`), chosen when the kernel
    is compiled for a model. The variational model (``MODEL_VARIATIONAL``, states 6..41
    the fundamental matrix Psi) adds the saltation of Psi at each switch
    (:func:`flapgym.sim.models.switch_saltation`, :func:`flapgym.sim.models.end_saltation`;
    the jump of Psi caused by the perturbation of the switching time, plus the change of
    A there), at the step's end and in the dense output.
    """
    literally(model)  # one compiled version per model (its hooks chosen at compile time)
    n = y0.shape[0]
    K = np.empty((7, n))
    y = y0.copy()
    ynew = np.empty(n)
    tmp = np.empty(n)
    ns = n_switch(model, ins)
    aux = np.zeros(1 + ns)
    aux[0] = 1.0
    aux_chk = np.zeros(1 + ns)
    aux_chk[0] = 1.0
    cap = 3 * ns + 1
    flips = np.empty(cap, dtype=np.int64)
    sfrom = np.empty(cap)
    sto = np.empty(cap)
    sstar = np.empty(cap)
    sother = np.empty(cap)
    jwk = np.empty((9, 4 * cap))
    jmap = np.empty((4, 2, 4, n))
    cwk = np.empty((4, 6))
    Dn = np.empty((cap, 4, n))
    y13 = np.empty(n)
    y23 = np.empty(n)
    roots = np.empty(3)
    sv = np.empty((4, ns))
    corr = np.zeros(n)
    cerr = np.zeros(n)
    Ajac = np.zeros((6, 6))
    tjac = -np.inf
    jac_age = jacobian_max_age(model, kin)
    tmp2 = np.empty(n)
    dtmp = np.empty(n)
    variational = is_variational(model)
    nsz = cap if variational else 1
    Zs = np.zeros((nsz, 3, 6))
    dAs = np.zeros((nsz, 3, 3))
    ystar = np.empty(n)
    m_eval = t_eval.shape[0]
    j = 0
    model_dense(model, y)  # a state handed in with its chart coordinate set: on the group first
    while j < m_eval and t_eval[j] <= t0:
        for i in range(n):
            y_eval[j, i] = y[i]
        j += 1
    t = t0
    classify_state(model, t, y, kin, ins, aux)
    model_rhs(model, t, y, kin, ins, aux, K[0])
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
        if t + 1.01 * h > t1:
            h = t1 - t
        tn, err, finite = dp5_step(model, t, t1, h, y, K, kin, ins, aux, atol, rtol, tmp, ynew)
        nfev += 6
        if not finite:
            if h > 1e-6 * (t1 - t0):
                h *= 0.25
                rejected = True
                nrej += 1
                continue
            y_end[:] = y
            return -2, nfev, nacc, nrej
        if err >= 1.0:
            h *= max(MIN_FACTOR, SAFETY * err ** -0.2)
            rejected = True
            nrej += 1
            continue
        # ---- accepted: locate the switches inside the step -------------------------
        nf, nq, nodes = locate_switches(model, t, tn, h, y, ynew, K, kin, ins, aux, ns, y13, y23, sv, roots,
                                        flips, sfrom, sto, sstar)
        if nf > 0:
            for i in range(n):
                corr[i] = 0.0
                cerr[i] = 0.0
            if tn - tjac > jac_age:
                nfev += jacobian(model, tn, ynew, kin, ins, aux, K[6], Ajac, tmp2, dtmp)
                tjac = tn
            for f in range(nf):
                # the partner's sign at this switch: its start sign, updated by its own
                # earlier switches in this step
                qp = partner(model, ins, flips[f])
                so = aux[1 + qp]
                tbest = -1.0
                for g in range(nf):
                    if flips[g] == qp and sstar[g] < sstar[f] and sstar[g] > tbest:
                        tbest = sstar[g]
                        so = sto[g]
                sother[f] = so
            jumps(model, kin, ins, nodes, (y, y13, y23, ynew), flips, sfrom, sto, sother, nf, jwk, jmap, Dn)
            for f in range(nf):
                jump_correction(model, Dn[f], sstar[f], 1.0, h, Ajac, corr, cerr, cwk)
                if variational:
                    # the model's own effect of the switch (the variational model: saltation of Psi)
                    _dense(y, K, h, sstar[f], ystar)
                    switch_saltation(model, kin, ins, t + sstar[f] * h, ystar, _dense_accel(K, sstar[f]), flips[f],
                                     sfrom[f], sto[f], sother[f], mirror_symmetric(model, y, kin), Zs[f], dAs[f], Ajac,
                                     (1.0 - sstar[f]) * h, ynew, corr)
            # the switch corrections' neglected terms count as step error
            e2 = 0.0
            for i in range(n):
                sc = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
                e2 += (cerr[i] / sc) ** 2
            e2 = np.sqrt(e2 / n)
            if e2 >= 1.0 and h > 1e-4 * (t1 - t0):
                h *= max(MIN_FACTOR, SAFETY * e2 ** -(1.0 / 3.0))
                rejected = True
                nrej += 1
                continue
            err = max(err, e2)
        j = dense_output(model, t, tn, h, y, K, t_eval, y_eval, j, nf, Dn, sstar, Ajac, Zs, dAs, tmp, tmp2, ystar, cwk)
        if err == 0.0:
            factor = MAX_FACTOR
        else:
            factor = min(MAX_FACTOR, SAFETY * err ** -0.2)
        if rejected:
            factor = min(1.0, factor)
        t = tn
        if nf > 0:
            for i in range(n):
                y[i] = ynew[i] + corr[i]
            model_accept(model, y, K[0])
            # new signs: the flips' final signs; the derivative there follows from the
            # end-of-step derivative, the jumps at the end node and A times the
            # velocity correction (first order in the correction, which is ~1e-5).
            for f in range(nf):
                aux[1 + flips[f]] = sto[f]
            classify_state(model, t, y, kin, ins, aux_chk)
            same = True
            for q in range(nq):
                if aux_chk[1 + q] != aux[1 + q]:
                    same = False
                    break
            if same and derivative_after_switches(model, y, K[6], Dn, nf, Ajac, corr, K[0]):
                for q in range(ns):
                    aux[1 + q] = aux_chk[1 + q]
            else:
                if variational:
                    # signs that changed without a located crossing (the crossing fell at
                    # the step's very end): the model's effect applies at the step's end
                    end_saltation(model, kin, ins, t, y, K[6], nq, aux, aux_chk, Zs[0], dAs[0], Ajac)
                for q in range(ns):
                    aux[1 + q] = aux_chk[1 + q]
                model_rhs(model, t, y, kin, ins, aux, K[0])
                nfev += 1
        else:
            for i in range(n):
                y[i] = ynew[i]
                K[0, i] = K[6, i]
            model_accept(model, y, K[0])
        h *= factor
        rejected = False
        nacc += 1
    while j < m_eval:
        for i in range(n):
            y_eval[j, i] = y[i]
        j += 1
    y_end[:] = y
    return 0, nfev, nacc, nrej


def _dp5_compiled(code):
    """The entry for model ``code``: the ahead-of-time one where the install compiled it
    (:func:`flapgym.sim._aot.entry`), else the just-in-time one."""
    aot = _aot.entry("dp5", code)
    return _dp5_entry(code) if aot is None else aot


#: compiled entries with the model code fixed (see :func:`dp5`)
_DP5_ENTRY = {code: _dp5_compiled(code) for code in MODEL_STATE_SIZE}
