"""A free thorax: its attitude R and angular velocity W become state (docs/model.md, Free thorax).

The wings' and the abdomen's attitudes relative to the thorax keep the gait's laws (eqs 4-8);
the thorax is unactuated. In the relative coordinates of eq 16 a joint torque does virtual
work only on its own joint's rotation, so the joint torques enter the W_i rows of eq 17
alone, and the x and W rows hold only the aerodynamic and gravitational generalized forces.
Written as Newton-Euler sums over the four bodies (the same rows), with ``a_b = R^T xddot``
(body frame), ``S = sum_i m_i p_i`` (``p_i = mu_i + Q_i nu_i``, i in R, L, A):

    x row:  m a_b - S x Wdot                   = R^T (F_a + m g e3 - sum_i m_i c_i)
    W row:  S x a_b + J_tot Wdot               = M_a + S x (R^T g e3) + M_ext - h

(``thorax_row``: the paper's f_a gives ``M_a = sum_wings mu_i x Q_i F_i``; virtual work adds the
wings' root moments ``Q_i M_i``, see below)

with ``c_i`` the part's centre-of-mass acceleration relative to x at Wdot = 0 (inertial),
``J_tot = J_B + sum_i (Q_i Jc_i Q_i^T - m_i hat(p_i)^2)`` the inertia of the four bodies about
x (body frame; ``Jc_i = J_i + m_i hat(nu_i)^2`` about the part's centre of mass),
``M_a = sum_wings (mu_i x Q_i F_i + Q_i M_i)`` the aerodynamic moment about x by virtual work
(``thorax_row="virtual-work"``; ``"paper"`` leaves out ``Q_i M_i``, as the paper's f_a prints the
W row) and ``h`` the
moment terms free of the unknowns (``W x J_B W``, the parts' gyroscopic and prescribed-rate
terms, ``sum m_i p_i x R^T c_i``). Eliminating ``a_b`` leaves the inertia about the system's
centre of mass, ``J_eff = J_tot + hat(S)^2 / m`` (symmetric positive definite):
``J_eff Wdot = rhs_W - S x rhs_x / m``, ``a_b = (rhs_x + S x Wdot) / m``.

State layout (21 numbers): x (0:3, m, inertial), xdot (3:6, m/s, inertial), R (6:15, thorax
to inertial, row-major), W (15:18, rad/s, thorax frame), theta (18:21, rad): the integrator's
chart coordinate, the attitude being ``R exp(hat(theta))``. theta is zero in every state
handed in or out; inside a step it is the Munthe-Kaas coordinate (``theta' = dexp^-1_theta(W)``),
and after each accepted step it is folded into R (:func:`fold`), so R stays on SO(3).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from flapgym.physics.dynamics import _m3, _v3, accel, outputs_from, wing_forces, wing_forces_sym
from flapgym.physics.kinematics import frames, mirrored_wings
from flapgym.physics.layout import (
    I_G, I_JA, I_JB, I_JL, I_JR, I_M, I_MA, I_ML, I_MR, I_MUA, I_MUL, I_MUR, I_NUA, I_NUL, I_NUR,
    FREE_HELD, FREE_ROOT_MOMENTS, I_FREE_FLAGS, O_LEN, O_TAUB,
)
from flapgym.physics.so3 import add, cross, dot, mm, mtm, mtv, mv, scale, sub

__all__ = [
    "FREE_X", "FREE_V", "FREE_R", "FREE_W", "FREE_TH", "FREE_SIZE", "exp_so3", "dexpinv", "fold",
    "free_frames", "mass_terms", "solve_rows", "free_accel", "rhs_free", "sample_outputs_free",
    "free_jump_map", "symmetric",
]

_JIT = dict(cache=True, nogil=True, error_model="numpy")

#: state offsets (see the module docstring)
FREE_X, FREE_V, FREE_R, FREE_W, FREE_TH, FREE_SIZE = 0, 3, 6, 15, 18, 21


@njit(**_JIT, inline="always")
def exp_so3(a):
    """exp(hat(a)) (9-tuple, row-major) by Rodrigues' formula, series below |a| = 1e-4 rad."""
    t2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
    if t2 < 1e-8:
        s = 1.0 - t2 / 6.0 + t2 * t2 / 120.0
        c = 0.5 - t2 / 24.0 + t2 * t2 / 720.0
    else:
        t = np.sqrt(t2)
        s = np.sin(t) / t
        c = (1.0 - np.cos(t)) / t2
    x, y, z = a
    return (
        1.0 - c * (y * y + z * z), c * x * y - s * z, c * x * z + s * y,
        c * x * y + s * z, 1.0 - c * (x * x + z * z), c * y * z - s * x,
        c * x * z - s * y, c * y * z + s * x, 1.0 - c * (x * x + y * y),
    )


@njit(**_JIT, inline="always")
def dexpinv(a, w):
    """theta' for R exp(hat(theta)) turning at body rate w: the inverse right Jacobian,
    ``w + 1/2 a x w + k(|a|) a x (a x w)``, ``k = 1/|a|^2 - (1 + cos|a|) / (2 |a| sin|a|)``."""
    t2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
    if t2 < 1e-6:
        k = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    else:
        t = np.sqrt(t2)
        k = 1.0 / t2 - (1.0 + np.cos(t)) / (2.0 * t * np.sin(t))
    aw = cross(a, w)
    aaw = cross(a, aw)
    return (w[0] + 0.5 * aw[0] + k * aaw[0], w[1] + 0.5 * aw[1] + k * aaw[1], w[2] + 0.5 * aw[2] + k * aaw[2])


@njit(**_JIT, inline="always")
def _attitude(y):
    R0 = (y[6], y[7], y[8], y[9], y[10], y[11], y[12], y[13], y[14])
    th = (y[18], y[19], y[20])
    if th[0] == 0.0 and th[1] == 0.0 and th[2] == 0.0:
        return R0
    return mm(R0, exp_so3(th))


@njit(**_JIT)
def fold(y):
    """Fold the chart coordinate into the attitude: R <- R exp(hat(theta)), theta <- 0 (in place).

    The product of two rotations is a rotation, but its rounding is not: over 10^5 steps the
    products drift off SO(3) (1e-13 after 400 wingbeats). One step of the polar projection,
    ``R (3 I - R^T R) / 2``, takes the rounding's drift back (second order in it), so R stays
    orthogonal to a few ulp; it keeps the exact zeros of a pitch-only attitude."""
    R = _attitude(y)
    RtR = mtm(R, R)
    C = (1.5 - 0.5 * RtR[0], -0.5 * RtR[1], -0.5 * RtR[2], -0.5 * RtR[3], 1.5 - 0.5 * RtR[4], -0.5 * RtR[5],
         -0.5 * RtR[6], -0.5 * RtR[7], 1.5 - 0.5 * RtR[8])
    R = mm(R, C)
    for i in range(9):
        y[6 + i] = R[i]
    y[18] = 0.0
    y[19] = 0.0
    y[20] = 0.0


@njit(**_JIT, inline="always")
def symmetric(y):
    """Whether the free state is mirror-symmetric (the flight stays in the x-z plane, and the
    left wing's airflow is the right's mirror image): zero lateral velocity, roll and yaw
    rates, and an attitude that only pitches."""
    return (y[4] == 0.0 and y[15] == 0.0 and y[17] == 0.0 and y[7] == 0.0 and y[9] == 0.0
            and y[11] == 0.0 and y[13] == 0.0 and y[18] == 0.0 and y[20] == 0.0)


@njit(**_JIT)
def free_frames(kin, t, y):
    """:func:`flapgym.physics.kinematics.frames` with the thorax's R and W from the state and
    Wdot = 0 (the unknown; :func:`free_accel` solves for it)."""
    fr = frames(kin, t)
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    return (_attitude(y), (y[15], y[16], y[17]), (0.0, 0.0, 0.0), QR, WR, WdR, QL, WL, WdL, QA, WA, WdA)


@njit(**_JIT, inline="always")
def _outer_sym(s, p):
    """s (p p^T - |p|^2 I) = s hat(p)^2 (9-tuple)."""
    pp = p[0] * p[0] + p[1] * p[1] + p[2] * p[2]
    return (
        s * (p[0] * p[0] - pp), s * p[0] * p[1], s * p[0] * p[2],
        s * p[1] * p[0], s * (p[1] * p[1] - pp), s * p[1] * p[2],
        s * p[2] * p[0], s * p[2] * p[1], s * (p[2] * p[2] - pp),
    )


@njit(**_JIT, inline="always")
def _madd(A, B):
    return (A[0] + B[0], A[1] + B[1], A[2] + B[2], A[3] + B[3], A[4] + B[4], A[5] + B[5],
            A[6] + B[6], A[7] + B[7], A[8] + B[8])


@njit(**_JIT, inline="always")
def _msub(A, B):
    return (A[0] - B[0], A[1] - B[1], A[2] - B[2], A[3] - B[3], A[4] - B[4], A[5] - B[5],
            A[6] - B[6], A[7] - B[7], A[8] - B[8])


@njit(**_JIT, inline="always")
def _qjq(Q, J):
    """Q J Q^T."""
    QJ = mm(Q, J)
    return (
        QJ[0] * Q[0] + QJ[1] * Q[1] + QJ[2] * Q[2], QJ[0] * Q[3] + QJ[1] * Q[4] + QJ[2] * Q[5],
        QJ[0] * Q[6] + QJ[1] * Q[7] + QJ[2] * Q[8],
        QJ[3] * Q[0] + QJ[4] * Q[1] + QJ[5] * Q[2], QJ[3] * Q[3] + QJ[4] * Q[4] + QJ[5] * Q[5],
        QJ[3] * Q[6] + QJ[4] * Q[7] + QJ[5] * Q[8],
        QJ[6] * Q[0] + QJ[7] * Q[1] + QJ[8] * Q[2], QJ[6] * Q[3] + QJ[7] * Q[4] + QJ[8] * Q[5],
        QJ[6] * Q[6] + QJ[7] * Q[7] + QJ[8] * Q[8],
    )


@njit(**_JIT, inline="always")
def _part_inertia(Q, J, m, mu, nu):
    """(p, Q Jc Q^T - m hat(p)^2) of one part (body frame, about x)."""
    q = mv(Q, nu)
    p = add(mu, q)
    Jc = _madd(_qjq(Q, J), _outer_sym(m, q))
    return p, _msub(Jc, _outer_sym(m, p))


@njit(**_JIT)
def mass_terms(ins, fr):
    """(S, J_eff^-1) at frames ``fr``: S = sum_i m_i p_i (kg m, body frame) and the inverse of the
    inertia about the system's centre of mass (9-tuple, 1/(kg m^2), body frame). The wings are
    summed as a pair first, so that mirror-image wings cancel exactly in roll and yaw."""
    QR, QL, QA = fr[3], fr[6], fr[9]
    m = ins[I_M]
    pR, JR = _part_inertia(QR, _m3(ins, I_JR), ins[I_MR], _v3(ins, I_MUR), _v3(ins, I_NUR))
    pL, JL = _part_inertia(QL, _m3(ins, I_JL), ins[I_ML], _v3(ins, I_MUL), _v3(ins, I_NUL))
    pA, JA = _part_inertia(QA, _m3(ins, I_JA), ins[I_MA], _v3(ins, I_MUA), _v3(ins, I_NUA))
    S = add(add(scale(ins[I_MR], pR), scale(ins[I_ML], pL)), scale(ins[I_MA], pA))
    Jt = _madd(_madd(_m3(ins, I_JB), _madd(JR, JL)), JA)
    Je = _madd(Jt, _outer_sym(1.0 / m, S))
    # inverse by the adjugate (keeps the exact zeros of a symmetric flight)
    a, b, c, d, e, f, g, h, k = Je
    A0 = e * k - f * h
    A1 = c * h - b * k
    A2 = b * f - c * e
    A3 = f * g - d * k
    A4 = a * k - c * g
    A5 = c * d - a * f
    A6 = d * h - e * g
    A7 = b * g - a * h
    A8 = a * e - b * d
    det = a * A0 + b * A3 + c * A6
    iv = 1.0 / det
    return S, (A0 * iv, A1 * iv, A2 * iv, A3 * iv, A4 * iv, A5 * iv, A6 * iv, A7 * iv, A8 * iv)


@njit(**_JIT, inline="always")
def solve_rows(ins, R, S, Jinv, fx, mw):
    """(xddot inertial, Wdot body) from the x and W rows' right-hand sides ``fx`` (inertial, N)
    and ``mw`` (body frame, N m): the 6x6 solve by its Schur complement on Wdot."""
    m = ins[I_M]
    bx = mtv(R, fx)
    Wd = mv(Jinv, sub(mw, scale(1.0 / m, cross(S, bx))))
    ab = scale(1.0 / m, add(bx, cross(S, Wd)))
    return mv(R, ab), Wd


@njit(**_JIT, inline="always")
def _part_terms(W, Q, Wi, Wdi, J, m, mu, nu):
    """One part's contributions free of the unknowns: m_i c_i in the body frame (c_i at
    Wdot = 0, relative to x) and the part's moment terms about x (body frame)."""
    q = mv(Q, nu)
    p = add(mu, q)
    Wn = cross(Wi, nu)
    pd = mv(Q, Wn)
    pdd = mv(Q, add(cross(Wi, Wn), cross(Wdi, nu)))
    c = add(add(cross(W, cross(W, p)), scale(2.0, cross(W, pd))), pdd)
    mc = scale(m, c)
    QtW = mtv(Q, W)
    w = add(QtW, Wi)
    wd0 = add(scale(-1.0, cross(Wi, QtW)), Wdi)
    Jcw = add(mv(J, w), scale(m, cross(nu, cross(nu, w))))
    Jcwd = add(mv(J, wd0), scale(m, cross(nu, cross(nu, wd0))))
    hm = add(cross(p, mc), mv(Q, add(Jcwd, cross(w, Jcw))))
    return mc, hm


@njit(**_JIT)
def free_accel(ins, fr, FR, MR, FL, ML, Mext):
    """(xddot inertial m/s^2, Wdot body rad/s^2) of the free thorax at frames ``fr`` (W from the
    state, Wdot unused) with the wing forces and root moments (wing frames) and an external
    thorax moment ``Mext`` (body frame, N m; zero in free flight)."""
    R, W = fr[0], fr[1]
    QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr[3], fr[4], fr[5], fr[6], fr[7], fr[8], fr[9], fr[10], fr[11]
    g = ins[I_G]
    mcR, hR = _part_terms(W, QR, WR, WdR, _m3(ins, I_JR), ins[I_MR], _v3(ins, I_MUR), _v3(ins, I_NUR))
    mcL, hL = _part_terms(W, QL, WL, WdL, _m3(ins, I_JL), ins[I_ML], _v3(ins, I_MUL), _v3(ins, I_NUL))
    mcA, hA = _part_terms(W, QA, WA, WdA, _m3(ins, I_JA), ins[I_MA], _v3(ins, I_MUA), _v3(ins, I_NUA))
    S, Jinv = mass_terms(ins, fr)
    QFR = mv(QR, FR)
    QFL = mv(QL, FL)
    Fa = mv(R, add(QFR, QFL))
    mc = mv(R, add(add(mcR, mcL), mcA))
    fx = sub(Fa, mc)
    fx = (fx[0], fx[1], fx[2] + ins[I_M] * g)
    JB = _m3(ins, I_JB)
    Ma = add(cross(_v3(ins, I_MUR), QFR), cross(_v3(ins, I_MUL), QFL))
    if _root_moments(ins):
        Ma = add(Ma, add(mv(QR, MR), mv(QL, ML)))
    Mg = cross(S, mtv(R, (0.0, 0.0, g)))
    h = add(cross(W, mv(JB, W)), add(add(hR, hL), hA))
    mw = sub(add(add(Ma, Mg), Mext), h)
    return solve_rows(ins, R, S, Jinv, fx, mw)


@njit(**_JIT, inline="always")
def _root_moments(ins):
    """Whether the W row carries the wings' root moments (``thorax_row="virtual-work"``)."""
    return (int(ins[I_FREE_FLAGS]) & FREE_ROOT_MOMENTS) != 0


@njit(**_JIT, inline="always")
def _held(ins):
    return (int(ins[I_FREE_FLAGS]) & FREE_HELD) != 0


@njit(**_JIT)
def _holding_moment(t, y, kin, ins, aux):
    """The external thorax moment (body frame) that keeps the free thorax on the gait's thorax
    law at (t, xdot) (test-facing): the prescribed model's body-holding torque (its thorax's
    Newton-Euler balance), less the wings' root moments when the W row leaves them out."""
    fr = frames(kin, t)
    v = (y[3], y[4], y[5])
    FR, MR, FL, ML = wing_forces(ins, fr, v, aux)
    xdd = accel(ins, fr, FR, FL)
    out = np.empty(O_LEN)
    outputs_from(ins, fr, (y[0], y[1], y[2]), v, xdd, FR, MR, FL, ML, out)
    tB = (out[O_TAUB], out[O_TAUB + 1], out[O_TAUB + 2])
    if _root_moments(ins):
        return tB
    return add(tB, add(mv(fr[3], MR), mv(fr[6], ML)))


@njit(**_JIT)
def _mext(t, y, kin, ins, aux):
    """The external thorax moment (body frame, N m): none in free flight; the holding moment
    with the test-facing flag FREE_HELD."""
    if not _held(ins):
        return (0.0, 0.0, 0.0)
    return _holding_moment(t, y, kin, ins, aux)


@njit(**_JIT)
def one_wing(y, fr):
    """Whether one wing's forces give the other's by mirroring: the state only pitching
    (:func:`symmetric`) and the frames' wings mirror images (no left-right differences)."""
    return symmetric(y) and mirrored_wings(fr)


@njit(**_JIT)
def write_free_rates(y, fr, xdd, Wd, dy):
    """The free thorax's rows of dy/dt (0..20): position, velocity ``xdd``, R (zero: the group
    step moves it), angular velocity ``Wd`` and the chart coordinate's dexp^-1 equation."""
    th = dexpinv((y[18], y[19], y[20]), fr[1])
    for i in range(3):
        dy[i] = y[3 + i]
        dy[3 + i] = xdd[i]
        dy[15 + i] = Wd[i]
        dy[18 + i] = th[i]
    for i in range(6, 15):
        dy[i] = 0.0


@njit(**_JIT)
def rhs_free(t, y, kin, ins, aux, dy):
    """dy/dt of the 21-number free-thorax state (module docstring) with the signs in ``aux``."""
    fr = free_frames(kin, t, y)
    v = (y[3], y[4], y[5])
    FR, MR, FL, ML = wing_forces_sym(ins, fr, v, aux, one_wing(y, fr))
    xdd, Wd = free_accel(ins, fr, FR, MR, FL, ML, _mext(t, y, kin, ins, aux))
    write_free_rates(y, fr, xdd, Wd, dy)


@njit(**_JIT)
def sample_outputs_free(t, x, v, y, kin, ins, aux, out):
    """The sampled quantities of :func:`flapgym.physics.dynamics.outputs_from` on a free-thorax
    state ``y`` (true signs in ``aux``): joint torques from the W_i rows, energy, powers;
    ``tau_B`` is the thorax's Newton-Euler imbalance: zero to rounding with the virtual-work W row,
    ``-(Q_R M_R + Q_L M_L)`` with the paper's."""
    fr0 = free_frames(kin, t, y)
    FR, MR, FL, ML = wing_forces_sym(ins, fr0, v, aux, one_wing(y, fr0))
    xdd, Wd = free_accel(ins, fr0, FR, MR, FL, ML, _mext(t, y, kin, ins, aux))
    fr = (fr0[0], fr0[1], Wd, fr0[3], fr0[4], fr0[5], fr0[6], fr0[7], fr0[8], fr0[9], fr0[10], fr0[11])
    outputs_from(ins, fr, x, v, xdd, FR, MR, FL, ML, out)


@njit(**_JIT)
def free_jump_map(model, ins, fr, sym, M):
    """The jump of dy/dt per unit change of one station's force (free thorax), at frames ``fr``:
    ``M[w, c]`` for the force part and ``M[w, 2 + c]`` per metre of station radius (the root
    moment ``r e2 x dF``, sign -1 on the left wing), c = 0 for dF1 and 1 for dF3 (wing frame).
    A change enters the x row as ``R Q dF`` and the W row as ``mu x Q dF + Q (+-r e2 x dF)``;
    both go through the 6x6 solve (the root-moment part only with ``thorax_row="virtual-work"``;
    held by the test-facing moment, Wdot does not jump). With ``sym`` a right-wing station stands for its mirror image too (M[1] zero)."""
    R, QR, QL = fr[0], fr[3], fr[6]
    S, Jinv = mass_terms(ins, fr)
    muR = _v3(ins, I_MUR)
    muL = _v3(ins, I_MUL)
    for w in range(2):
        for c in range(4):
            for i in range(M.shape[2]):
                M[w, c, i] = 0.0
        if sym and w == 1:
            continue
        for c in range(2):
            col = 2 * c
            # e2 x e1 = -e3, e2 x e3 = e1
            rc = 2 if c == 0 else 0
            rs = -1.0 if c == 0 else 1.0
            if w == 0:
                q = (QR[col], QR[3 + col], QR[6 + col])
                mf = cross(muR, q)
                mr = scale(rs, (QR[rc], QR[3 + rc], QR[6 + rc]))
                if sym:
                    qL = (QL[col], QL[3 + col], QL[6 + col])
                    mf = add(mf, cross(muL, qL))
                    mr = sub(mr, scale(rs, (QL[rc], QL[3 + rc], QL[6 + rc])))
                    q = add(q, qL)
            else:
                q = (QL[col], QL[3 + col], QL[6 + col])
                mf = cross(muL, q)
                mr = scale(-rs, (QL[rc], QL[3 + rc], QL[6 + rc]))
            if _held(ins):
                # held on the thorax law: the holding moment takes up the W row's jump, Wdot
                # does not jump and xddot jumps as in eq 18
                a = scale(1.0 / ins[I_M], mv(R, q))
                wd = (0.0, 0.0, 0.0)
                ar = wd
                wdr = wd
            else:
                a, wd = solve_rows(ins, R, S, Jinv, mv(R, q), mf)
                if not _root_moments(ins):
                    mr = (0.0, 0.0, 0.0)  # the paper's W row: no root moments
                ar, wdr = solve_rows(ins, R, S, Jinv, (0.0, 0.0, 0.0), mr)
            for k in range(3):
                M[w, c, 3 + k] = a[k]
                M[w, c, 15 + k] = wd[k]
                M[w, 2 + c, 3 + k] = ar[k]
                M[w, 2 + c, 15 + k] = wdr[k]
