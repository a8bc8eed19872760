"""A passive abdomen: theta_A is a degree of freedom driven by a torsional spring-damper.

The wings and the body pitch stay prescribed; the abdomen pitch obeys its own
Euler-Lagrange equation (the theta_A row of eq 17) with the joint torque
``tau_A2 = -k theta_A - c theta_A' + tau_0`` (paper section 3.2). With the position
equation (eq 18) this couples xddot and theta_A'' through a symmetric mass matrix:

    [ m I        m_A c_A ] [ xddot     ]   [ n ]
    [ m_A c_A^T  J_A22   ] [ theta_A'' ] = [ a ]

where ``c_A = R Q_A (e2 x nu_A)`` is the inertial direction in which theta_A'' moves the
abdomen's centre of mass, ``n`` is eq 18's right-hand side without the abdomen's
theta_A'' term, and ``a`` is the spring-damper torque minus the abdomen's
pitch-torque terms that do not involve the unknowns (Newton-Euler about the joint,
as in :mod:`flapgym.physics.dynamics`). The state is (x, xdot, theta_A, theta_A').
"""

from __future__ import annotations

from numba import njit

from flapgym.physics.dynamics import _v3, outputs_from, part_accel, wing_forces
from flapgym.physics.kinematics import frames
from flapgym.physics.layout import (
    I_G, I_JA, I_M, I_MA, I_ML, I_MR, I_MUA, I_MUR, I_NUA, I_NUL, I_NUR, K_SPRING_C, I_MUL,
    K_SPRING_K, K_SPRING_T0,
)
from flapgym.physics.so3 import add, cross, dot, mv, rot_y, scale, sub

__all__ = [
    "passive_frames", "passive_accel", "abdomen_pitch_torque", "rhs_passive", "spring_torque",
    "sample_outputs_passive", "passive_jump",
]

_JIT = dict(cache=True, nogil=True, error_model="numpy")


@njit(**_JIT)
def passive_frames(kin, t, thA, thA1):
    """:func:`frames` with the abdomen attitude and rate taken from the state (theta_A'' = 0)."""
    fr = frames(kin, t)
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    return R, W, Wd, QR, WR, WdR, QL, WL, WdL, rot_y(thA), (0.0, thA1, 0.0), (0.0, 0.0, 0.0)


@njit(**_JIT)
def _abdomen_terms(ins, fr):
    """c_A, the abdomen's centre-of-mass acceleration at theta_A'' = 0 (inertial, relative
    to x), and the joint-point acceleration (relative to x)."""
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    nu = _v3(ins, I_NUA)
    mu = _v3(ins, I_MUA)
    cA = mv(R, mv(QA, cross((0.0, 1.0, 0.0), nu)))
    aA0 = part_accel(R, W, Wd, QA, WA, WdA, mu, nu)
    bO = mv(R, add(cross(W, cross(W, mu)), cross(Wd, mu)))
    return cA, aA0, bO


@njit(**_JIT)
def abdomen_pitch_torque(ins, fr, xdd, thA2):
    """tau_A2 (N m) the joint must apply for abdomen pitch acceleration thA2 with body
    acceleration xdd: J_A22 (theta_B'' + theta_A'') + m_A c_A . (a_joint - g e3)."""
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    cA, aA0, bO = _abdomen_terms(ins, fr)
    J22 = ins[I_JA + 4]
    aO = add(xdd, bO)
    return J22 * (Wd[1] + thA2) + ins[I_MA] * dot(cA, (aO[0], aO[1], aO[2] - ins[I_G]))


@njit(**_JIT)
def passive_accel(ins, fr, FR, FL, tau):
    """(xddot, theta_A'') for joint pitch torque ``tau`` on the abdomen, solving the 4x4 system."""
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    m = ins[I_M]
    mA = ins[I_MA]
    J22 = ins[I_JA + 4]
    cA, aA0, bO = _abdomen_terms(ins, fr)
    Fa = mv(R, add(mv(QR, FR), mv(QL, FL)))
    aR = part_accel(R, W, Wd, QR, WR, WdR, _v3(ins, I_MUR), _v3(ins, I_NUR))
    aL = part_accel(R, W, Wd, QL, WL, WdL, _v3(ins, I_MUL), _v3(ins, I_NUL))
    nvec = sub(Fa, add(add(scale(ins[I_MR], aR), scale(ins[I_ML], aL)), scale(mA, aA0)))
    nvec = (nvec[0], nvec[1], nvec[2] + m * ins[I_G])
    a = tau - J22 * Wd[1] - mA * dot(cA, (bO[0], bO[1], bO[2] - ins[I_G]))
    # Schur complement on theta_A''
    den = J22 - mA * mA * dot(cA, cA) / m
    thA2 = (a - mA * dot(cA, nvec) / m) / den
    xdd = scale(1.0 / m, sub(nvec, scale(mA * thA2, cA)))
    return xdd, thA2


@njit(**_JIT)
def rhs_passive(t, y, kin, ins, aux, dy):
    """8-state right-hand side (x, xdot, theta_A, theta_A'), spring-damper in ``kin``."""
    fr = passive_frames(kin, t, y[6], y[7])
    v = (y[3], y[4], y[5])
    FR, MR, FL, ML = wing_forces(ins, fr, v, aux)
    xdd, thA2 = passive_accel(ins, fr, FR, FL, spring_torque(kin, y[6], y[7]))
    dy[0] = y[3]
    dy[1] = y[4]
    dy[2] = y[5]
    dy[3] = xdd[0]
    dy[4] = xdd[1]
    dy[5] = xdd[2]
    dy[6] = y[7]
    dy[7] = thA2


@njit(**_JIT)
def spring_torque(kin, thA, thA1):
    """tau_A2 = -k theta_A - c theta_A' + tau_0 (N m)."""
    return -kin[K_SPRING_K] * thA - kin[K_SPRING_C] * thA1 + kin[K_SPRING_T0]


@njit(**_JIT)
def sample_outputs_passive(t, x, v, thA, thA1, kin, ins, aux, out):
    """:func:`flapgym.physics.dynamics.sample_outputs_into` for the passive abdomen: the same
    quantities, with the abdomen on its own (state) motion; tau_A2 is the spring-damper's."""
    fr0 = passive_frames(kin, t, thA, thA1)
    FR, MR, FL, ML = wing_forces(ins, fr0, v, aux)
    xdd, thA2 = passive_accel(ins, fr0, FR, FL, spring_torque(kin, thA, thA1))
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr0
    fr = (R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, (0.0, thA2, 0.0))
    outputs_from(ins, fr, x, v, xdd, FR, MR, FL, ML, out)


@njit(**_JIT)
def passive_jump(ins, fr, da):
    """Jump of (xddot, theta_A'') caused by a jump ``da`` = dF/m of the aerodynamic
    acceleration (inertial), through the passive model's mass matrix."""
    m = ins[I_M]
    mA = ins[I_MA]
    J22 = ins[I_JA + 4]
    cA, aA0, bO = _abdomen_terms(ins, fr)
    den = J22 - mA * mA * dot(cA, cA) / m
    dth = -mA * dot(cA, da) / den
    dx = sub(da, scale(mA * dth / m, cA))
    return dx, dth
