"""Quasi-steady blade-element aerodynamics (paper eqs 9-15, SPEC 5).

For the right wing, station r has air velocity (wing frame)
``U(r) = P Q_R^T (R^T xdot + W x mu_R) + r (Q W + W_R) x e2`` with ``P = I - e2 e2^T``
and ``Q = Q_R`` as eq 14 prints it (``body_rate_frame = paper``) or ``Q_R^T``
(``consistent``). The left wing uses ``-r`` in the second term. Since both terms have
no e2 component, U = (U1, 0, U3). Lift ``dL = 1/2 rho C_L sgn(U1 U3) (e2 x U)|U| c dr``,
drag ``dD = -1/2 rho C_D |U| U c dr``; stations and weights ``c_k dr`` come from ``ins``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from flapgym.physics.layout import (
    AERO_MONARCH, I_AERO, I_BODYRATE, I_CD0, I_CDPI2, I_CT, I_NST, I_RHO, I_ST,
)
from flapgym.physics.so3 import add, cross, mtv, mv

__all__ = ["wing_velocity_terms", "wing_force", "coefficients"]

_JIT = dict(cache=True, nogil=True)
DEG = np.pi / 180.0


@njit(**_JIT)
def coefficients(ins, cu, su):
    """(C_L, C_D) for cos(alpha) = cu, sin(alpha) = su, alpha in [0, pi/2]."""
    if ins[I_AERO] == AERO_MONARCH:
        a = np.arccos(min(cu, 1.0)) / DEG
        CL = 0.225 + 1.58 * np.sin((2.13 * a - 7.2) * DEG)
        CD = 1.92 - 1.55 * np.cos((2.04 * a - 9.82) * DEG)
        return CL, CD
    CL = ins[I_CT] * 2.0 * su * cu
    CD = ins[I_CD0] * cu * cu + ins[I_CDPI2] * su * su
    return CL, CD


@njit(**_JIT)
def wing_velocity_terms(ins, R, W, Q, Wi, mu, v):
    """Station velocity U(r) = a + r b (wing frame); returns (a1, a3, b1, b3).

    ``b`` is for the right wing; the left wing passes its own attitude and uses -b.
    """
    a = mtv(Q, add(mtv(R, v), cross(W, mu)))
    if ins[I_BODYRATE] == 0:
        om = add(mv(Q, W), Wi)
    else:
        om = add(mtv(Q, W), Wi)
    # (om x e2) = (-om3, 0, om1)
    return a[0], a[2], -om[2], om[0]


@njit(**_JIT)
def wing_force(ins, a1, a3, b1, b3, sign):
    """Aerodynamic force and moment about the root of one wing, wing frame.

    ``sign`` is +1 for the right wing and -1 for the left (mirrored r axis: U uses
    ``a + sign r b`` and the moment ``sign * sum r e2 x dF``).
    Returns (F1, F3, M1, M3); the e2 components vanish identically.
    """
    n = int(ins[I_NST])
    half_rho = 0.5 * ins[I_RHO]
    F1 = 0.0
    F3 = 0.0
    M1 = 0.0
    M3 = 0.0
    for k in range(n):
        r = ins[I_ST + k]
        w = ins[I_ST + n + k]  # c_k dr
        U1 = a1 + sign * r * b1
        U3 = a3 + sign * r * b3
        UU = np.sqrt(U1 * U1 + U3 * U3)
        if UU == 0.0:
            continue
        cu = abs(U1) / UU
        su = abs(U3) / UU
        CL, CD = coefficients(ins, cu, su)
        sg = 0.0
        p = U1 * U3
        if p > 0.0:
            sg = 1.0
        elif p < 0.0:
            sg = -1.0
        k0 = half_rho * UU * w
        # e2 x U = (U3, 0, -U1)
        dF1 = k0 * (CL * sg * U3 - CD * U1)
        dF3 = k0 * (-CL * sg * U1 - CD * U3)
        F1 += dF1
        F3 += dF3
        # r e2 x dF = r (dF3, 0, -dF1)
        M1 += r * dF3
        M3 -= r * dF1
    return F1, F3, sign * M1, sign * M3
