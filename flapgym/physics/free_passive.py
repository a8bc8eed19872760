"""A free thorax with a passive abdomen: the abdomen's relative pitch theta_A joins the free state.

The free thorax (:mod:`flapgym.physics.free`) with the abdomen's pitch relative to the thorax
a degree of freedom under the spring-damper of :mod:`flapgym.physics.passive` (paper section
3.2, ``tau_A2 = -k theta_A - c theta_A' + tau_0``, the law carried in ``kin``); the wings keep
the gait's laws (eqs 4-8). Virtual work (docs/model.md, Free thorax): in the relative
coordinates of eq 16 the joint torque ``tau_A2 e2`` does work only on delta theta_A, so it
enters the theta_A row alone; the x and W rows keep only f_a and f_g (its reaction on the
thorax is internal). The abdomen's rotation ``Q_A = exp(theta_A e2^)`` adds one unknown,
theta_A'', and one row, the e2 component of the abdomen's Newton-Euler balance about its joint:

    x row:        m a_b - S x Wdot + m_A d theta_A''                  = rhs_x
    W row:        S x a_b + J_tot Wdot + b theta_A''                  = rhs_W
    theta_A row:  m_A d . a_b + b . Wdot + J_A22 theta_A''            = tau_A2 - n_A

with ``d = Q_A (e2 x nu_A)`` (body frame: the abdomen centre of mass's motion per unit
theta_A''), ``b = m_A mu_A x d + Q_A J_A e2`` (the abdomen's angular momentum about x per unit
theta_A'', J_A about the joint), rhs_x, rhs_W those of the free thorax with the abdomen's
rates from the state (its centre-of-mass acceleration at theta_A'' = 0), and n_A the
theta_A row's terms free of the unknowns. The 7x7 matrix is symmetric (the coupling columns of
the x and W rows are the theta_A row's), as a Lagrangian's mass matrix is. It is solved by
superposition: the free thorax's solution at theta_A'' = 0 (:func:`flapgym.physics.free.free_accel`)
less theta_A'' times the x and W rows' response to the column (m_A d, b), theta_A'' from the
theta_A row's Schur complement.

State layout (23 numbers): the free thorax's 21 (x, xdot, R, W, theta; :mod:`flapgym.physics.free`),
then theta_A (21, rad) and theta_A' (22, rad/s).
"""

from __future__ import annotations

from numba import njit

from flapgym.physics.dynamics import _joint_torque, _m3, _v3, outputs_from, wing_forces_sym
from flapgym.physics.free import (
    free_accel, free_frames, free_jump_map, mass_terms, one_wing, solve_rows, write_free_rates,
)
from flapgym.physics.layout import I_JA, I_MA, I_MUA, I_NUA
from flapgym.physics.passive import spring_torque
from flapgym.physics.so3 import add, cross, dot, mtv, mv, rot_y, scale, sub

__all__ = ["FREE_TA", "FREE_TAD", "FREE_PASSIVE_SIZE", "free_passive_frames", "abdomen_column",
           "free_passive_accel", "rhs_free_passive", "sample_outputs_free_passive", "free_passive_jump_map"]

_JIT = dict(cache=True, nogil=True, error_model="numpy")

#: state offsets of the abdomen's relative pitch and its rate, and the state size
FREE_TA, FREE_TAD, FREE_PASSIVE_SIZE = 21, 22, 23


@njit(**_JIT)
def free_passive_frames(kin, t, y):
    """:func:`flapgym.physics.free.free_frames` with the abdomen's attitude and rate from the
    state (``Q_A = exp(theta_A e2^)``, ``W_A = theta_A' e2``) and theta_A'' = 0 (an unknown)."""
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = free_frames(kin, t, y)
    return R, W, Wd, QR, WR, WdR, QL, WL, WdL, rot_y(y[FREE_TA]), (0.0, y[FREE_TAD], 0.0), (0.0, 0.0, 0.0)


@njit(**_JIT)
def abdomen_column(ins, fr, S, Jinv):
    """(d, b, xdd1, Wd1, den): the theta_A'' column of the x and W rows, ``d`` (its x part over
    m_A, body frame) and ``b`` (its W part, body frame, kg m^2), their response
    (xdd1 inertial, Wd1 body) per unit theta_A'' through the 6x6 solve, and the theta_A row's
    Schur complement ``den = J_A22 - m_A d . R^T xdd1 - b . Wd1`` (kg m^2, > 0)."""
    R, QA = fr[0], fr[9]
    mA = ins[I_MA]
    JA = _m3(ins, I_JA)
    nu = _v3(ins, I_NUA)
    d = mv(QA, (nu[2], 0.0, -nu[0]))  # e2 x nu
    b = add(scale(mA, cross(_v3(ins, I_MUA), d)), mv(QA, (JA[1], JA[4], JA[7])))
    xdd1, Wd1 = solve_rows(ins, R, S, Jinv, mv(R, scale(mA, d)), b)
    den = JA[4] - mA * dot(d, mtv(R, xdd1)) - dot(b, Wd1)
    return d, b, xdd1, Wd1, den


@njit(**_JIT)
def free_passive_accel(ins, fr, FR, MR, FL, ML, tau):
    """(xddot inertial m/s^2, Wdot body rad/s^2, theta_A'' rad/s^2) at frames ``fr`` (from
    :func:`free_passive_frames`) with the wing forces and root moments (wing frames) and the
    abdomen joint's pitch torque ``tau`` (N m; the spring-damper's in flight)."""
    R, W = fr[0], fr[1]
    QA, WA = fr[9], fr[10]
    xdd0, Wd0 = free_accel(ins, fr, FR, MR, FL, ML, (0.0, 0.0, 0.0))
    S, Jinv = mass_terms(ins, fr)
    d, b, xdd1, Wd1, den = abdomen_column(ins, fr, S, Jinv)
    # the theta_A row at theta_A'' = 0: the abdomen's Newton-Euler pitch torque about its joint
    f0, _ = _joint_torque(ins, R, W, Wd0, QA, WA, (0.0, 0.0, 0.0), _m3(ins, I_JA), _v3(ins, I_NUA),
                          _v3(ins, I_MUA), ins[I_MA], (0.0, 0.0, 0.0), xdd0)
    s = (tau - f0[1]) / den
    return sub(xdd0, scale(s, xdd1)), sub(Wd0, scale(s, Wd1)), s


@njit(**_JIT)
def rhs_free_passive(t, y, kin, ins, aux, dy):
    """dy/dt of the 23-number free-thorax-and-passive-abdomen state (module docstring), the
    spring-damper law in ``kin``, the signs in ``aux``."""
    fr = free_passive_frames(kin, t, y)
    v = (y[3], y[4], y[5])
    FR, MR, FL, ML = wing_forces_sym(ins, fr, v, aux, one_wing(y, fr))
    xdd, Wd, thA2 = free_passive_accel(ins, fr, FR, MR, FL, ML, spring_torque(kin, y[FREE_TA], y[FREE_TAD]))
    write_free_rates(y, fr, xdd, Wd, dy)
    dy[FREE_TA] = y[FREE_TAD]
    dy[FREE_TAD] = thA2


@njit(**_JIT)
def sample_outputs_free_passive(t, x, v, y, kin, ins, aux, out):
    """The sampled quantities of :func:`flapgym.physics.dynamics.outputs_from` on a free state
    with the passive abdomen (true signs in ``aux``): the joint torques from the W_i rows (the
    abdomen's pitch component is the spring-damper's torque, to rounding), energy, powers."""
    fr0 = free_passive_frames(kin, t, y)
    FR, MR, FL, ML = wing_forces_sym(ins, fr0, v, aux, one_wing(y, fr0))
    xdd, Wd, thA2 = free_passive_accel(ins, fr0, FR, MR, FL, ML, spring_torque(kin, y[FREE_TA], y[FREE_TAD]))
    fr = (fr0[0], fr0[1], Wd, fr0[3], fr0[4], fr0[5], fr0[6], fr0[7], fr0[8], fr0[9], fr0[10], (0.0, thA2, 0.0))
    outputs_from(ins, fr, x, v, xdd, FR, MR, FL, ML, out)


@njit(**_JIT)
def free_passive_jump_map(model, ins, fr, sym, M):
    """:func:`flapgym.physics.free.free_jump_map` with the passive abdomen: a station force's
    jump moves the x and W rows as there, and theta_A'' (state 22) by the theta_A row (the spring
    torque, a function of the state, does not jump): ``dthA'' = -(m_A d . R^T dxdd + b . dWd) / den``,
    after which xddot and Wdot take the theta_A'' column's share."""
    free_jump_map(model, ins, fr, sym, M)
    S, Jinv = mass_terms(ins, fr)
    d, b, xdd1, Wd1, den = abdomen_column(ins, fr, S, Jinv)
    R = fr[0]
    mA = ins[I_MA]
    for w in range(2):
        for c in range(4):
            a = (M[w, c, 3], M[w, c, 4], M[w, c, 5])
            wd = (M[w, c, 15], M[w, c, 16], M[w, c, 17])
            s = -(mA * dot(d, mtv(R, a)) + dot(b, wd)) / den
            for k in range(3):
                M[w, c, 3 + k] = a[k] - s * xdd1[k]
                M[w, c, 15 + k] = wd[k] - s * Wd1[k]
            M[w, c, FREE_TAD] = s
