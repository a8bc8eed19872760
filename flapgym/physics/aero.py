"""Quasi-steady blade-element aerodynamics (paper eqs 9-15, docs/model.md, Aerodynamics).

For the right wing, station r has air velocity (wing frame)
``U(r) = P Q_R^T (R^T xdot + W x mu_R) + r (Q W + W_R) x e2`` with ``P = I - e2 e2^T``
and ``Q = Q_R`` as eq 14 prints it (``body_rate_frame = paper``) or ``Q_R^T``
(``consistent``). The left wing uses ``-r`` in the second term. Since both terms have
no e2 component, U = (U1, 0, U3). Lift ``dL = 1/2 rho C_L sgn(U1 U3) (e2 x U)|U| c dr``,
drag ``dD = -1/2 rho C_D |U| U c dr``; stations and weights ``c_k dr`` come from ``ins``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numba import njit

from flapgym.errors import FlapgymValueError

from flapgym.physics.layout import (
    AERO_MONARCH, AERO_SINUSOIDAL, I_AERO, I_BODYRATE, I_CD0, I_CDPI2, I_CT, I_NST, I_RHO, I_ST,
)
from flapgym.physics.so3 import add, cross, mtv, mv

__all__ = [
    "wing_velocity_terms", "wing_force", "station_force", "station_force_changes", "classify_wing",
    "coefficients", "coefficient_slopes", "station_jacobian", "atan2_series",
    "AeroKind", "AERO_KINDS", "aero_kind", "aero_kind_names",
]

_JIT = dict(cache=True, nogil=True, error_model="numpy")
# the station loop: reassociation lets LLVM vectorise the sums over stations
_JIT_LOOP = dict(cache=True, nogil=True, error_model="numpy", fastmath={"reassoc", "contract", "nsz", "arcp"})
DEG = np.pi / 180.0

# ---- the monarch's coefficients (paper eqs 9-10), their one home ---------------------
# C_L = CL_MEAN + CL_AMP sin(CL_FREQ alpha - CL_PHASE_DEG deg),
# C_D = CD_MEAN - CD_AMP cos(CD_FREQ alpha - CD_PHASE_DEG deg). The frequencies are
# written as 2 + a remainder (2.0 + 0.13 is the double nearest 2.13): the compiled
# coefficients split 2.13 alpha = 2 alpha + 0.13 alpha.
CL_MEAN, CL_AMP, CL_FREQ_REM, CL_PHASE_DEG = 0.225, 1.58, 0.13, 7.2
CD_MEAN, CD_AMP, CD_FREQ_REM, CD_PHASE_DEG = 1.92, 1.55, 0.04, 9.82
CL_FREQ = 2.0 + CL_FREQ_REM
CD_FREQ = 2.0 + CD_FREQ_REM


_TAN_PI8 = 0.41421356237309503


@njit(**_JIT_LOOP, inline="always")
def atan2_series(y, x):
    """atan2(y, x) to within 5e-16 rad, in plain arithmetic (no libm call).

    Octant reduction to t = min/max in [0, 1], then to |z| <= tan(pi/8) with
    atan(t) = pi/4 + atan((t - 1)/(t + 1)), then the alternating series to z^41
    (remainder below 1e-17). 1.5x faster than np.arctan2 inside the station loop.
    """
    ax = abs(x)
    ay = abs(y)
    mx = max(ax, ay)
    mn = min(ax, ay)
    t = mn / mx if mx > 0.0 else 0.0
    big = t > _TAN_PI8
    z = (t - 1.0) / (t + 1.0) if big else t
    w = z * z
    # the series in w by Estrin's scheme (independent pairs, then powers of w): the
    # vectorised station loop is latency-bound, and Horner's 21 dependent steps are its
    # longest chain
    w2 = w * w
    w4 = w2 * w2
    w8 = w4 * w4
    q0 = 1.0 - w * (1.0 / 3)
    q1 = 1.0 / 5 - w * (1.0 / 7)
    q2 = 1.0 / 9 - w * (1.0 / 11)
    q3 = 1.0 / 13 - w * (1.0 / 15)
    q4 = 1.0 / 17 - w * (1.0 / 19)
    q5 = 1.0 / 21 - w * (1.0 / 23)
    q6 = 1.0 / 25 - w * (1.0 / 27)
    q7 = 1.0 / 29 - w * (1.0 / 31)
    q8 = 1.0 / 33 - w * (1.0 / 35)
    q9 = 1.0 / 37 - w * (1.0 / 39)
    r0 = q0 + w2 * q1
    r1 = q2 + w2 * q3
    r2 = q4 + w2 * q5
    r3 = q6 + w2 * q7
    r4 = q8 + w2 * (q9 + w2 * (1.0 / 41))
    p = (r0 + w4 * r1) + w8 * ((r2 + w4 * r3) + w8 * r4)
    a = z * p + (0.25 * np.pi if big else 0.0)
    a = 0.5 * np.pi - a if ay > ax else a
    a = np.pi - a if x < 0.0 else a
    return -a if y < 0.0 else a


@njit(**_JIT_LOOP, inline="always")
def _sincos_small(x):
    """(sin x, cos x) by Taylor series; exact to rounding for |x| < 0.6."""
    x2 = x * x
    x4 = x2 * x2
    x8 = x4 * x4
    # Estrin's scheme, as in atan2_series
    s0 = 1.0 - x2 * (1.0 / 6)
    s1 = 1.0 / 120 - x2 * (1.0 / 5040)
    s2 = 1.0 / 362880 - x2 * (1.0 / 39916800)
    s3 = 1.0 / 6227020800 - x2 * (1.0 / 1307674368000)
    sn = x * ((s0 + x4 * s1) + x8 * (s2 + x4 * s3))
    c0 = 1.0 - x2 * 0.5
    c1 = 1.0 / 24 - x2 * (1.0 / 720)
    c2 = 1.0 / 40320 - x2 * (1.0 / 3628800)
    c3 = 1.0 / 479001600 - x2 * (1.0 / 87178291200)
    cs = (c0 + x4 * c1) + x8 * ((c2 + x4 * c3) + x8 * (1.0 / 20922789888000))
    return sn, cs


@njit(**_JIT_LOOP, inline="always")
def _coefficients(monarch, CT, CD0, CDP, cu, su):
    """(C_L, C_D) for the model chosen by ``monarch`` (else C_T, C_D(0), C_D(pi/2) of the
    sinusoidal model); see :func:`coefficients`. Scalars rather than ``ins``, so that the
    station loop can decide the model once, outside the loop."""
    if monarch:
        # eq 9-10 with alpha in degrees: C_L = 0.225 + 1.58 sin(2.13 alpha - 7.2 deg),
        # C_D = 1.92 - 1.55 cos(2.04 alpha - 9.82 deg). Split 2.13 alpha = 2 alpha + 0.13 alpha:
        # sin/cos of 2 alpha are exact polynomials of (cu, su), and the small remainders
        # (|x| < 0.5 rad) go through Taylor series that are exact to rounding.
        a = atan2_series(su, cu)
        s2 = 2.0 * su * cu
        c2 = cu * cu - su * su
        sx, cx = _sincos_small(CL_FREQ_REM * a - CL_PHASE_DEG * DEG)
        sz, cz = _sincos_small(CD_FREQ_REM * a - CD_PHASE_DEG * DEG)
        return CL_MEAN + CL_AMP * (s2 * cx + c2 * sx), CD_MEAN - CD_AMP * (c2 * cz - s2 * sz)
    return CT * 2.0 * su * cu, CD0 * cu * cu + CDP * su * su


@njit(**_JIT_LOOP, inline="always")
def coefficients(ins, cu, su):
    """(C_L, C_D) at the angle of attack with cos(alpha) = cu, sin(alpha) = su.

    alpha = atan2(su, cu): in [0, pi/2] for the true signs (it equals eq 15's
    acos(|U1|/|U|)); with frozen signs (see :func:`wing_force`) it continues smoothly
    past 0 and pi/2.
    """
    return _coefficients(ins[I_AERO] == AERO_MONARCH, ins[I_CT], ins[I_CD0], ins[I_CDPI2], cu, su)


@njit(**_JIT)
def coefficient_slopes(ins, cu, su):
    """(dC_L/dalpha, dC_D/dalpha) (per radian) at cos(alpha) = cu, sin(alpha) = su: the
    derivatives of :func:`coefficients`, for the linearisation (paper eq 24)."""
    if ins[I_AERO] == AERO_MONARCH:
        a = np.arctan2(su, cu)
        dCL = CL_AMP * CL_FREQ * np.cos(CL_FREQ * a - CL_PHASE_DEG * np.pi / 180.0)
        dCD = CD_AMP * CD_FREQ * np.sin(CD_FREQ * a - CD_PHASE_DEG * np.pi / 180.0)
        return dCL, dCD
    # C_L = C_T sin 2a, C_D = C_D0 cos^2 a + C_Dpi2 sin^2 a
    dCL = 2.0 * ins[I_CT] * (cu * cu - su * su)
    dCD = (ins[I_CDPI2] - ins[I_CD0]) * 2.0 * su * cu
    return dCL, dCD


@njit(**_JIT)
def station_jacobian(ins, U1, U3, s1, s3, w):
    """Derivative of one blade element's force (dF1, dF3) (:func:`station_force`) with
    respect to (U1, U3) at the signs (s1, s3): returns (G11, G13, G31, G33),
    G_ij = d dF_i / d U_j.

    With |U| = sqrt(U1^2 + U3^2), alpha = atan2(s3 U3, s1 U1) (so dalpha/dU1 =
    -s1 s3 U3 / |U|^2, dalpha/dU3 = s1 s3 U1 / |U|^2) and k = rho w / 2:
    dF1 = k |U| (C_L s U3 - C_D U1), dF3 = k |U| (-C_L s U1 - C_D U3), s = s1 s3.
    """
    UU2 = U1 * U1 + U3 * U3
    if UU2 == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    UU = np.sqrt(UU2)
    iu = 1.0 / UU
    cu = s1 * U1 * iu
    su = s3 * U3 * iu
    CL, CD = coefficients(ins, cu, su)
    dCL, dCD = coefficient_slopes(ins, cu, su)
    sg = s1 * s3
    k = 0.5 * ins[I_RHO] * w
    da1 = -sg * U3 / UU2
    da3 = sg * U1 / UU2
    f1 = CL * sg * U3 - CD * U1
    f3 = -CL * sg * U1 - CD * U3
    G11 = k * (U1 * iu * f1 + UU * (dCL * da1 * sg * U3 - dCD * da1 * U1 - CD))
    G13 = k * (U3 * iu * f1 + UU * (dCL * da3 * sg * U3 + CL * sg - dCD * da3 * U1))
    G31 = k * (U1 * iu * f3 + UU * (-dCL * da1 * sg * U1 - CL * sg - dCD * da1 * U3))
    G33 = k * (U3 * iu * f3 + UU * (-dCL * da3 * sg * U1 - dCD * da3 * U3 - CD))
    return G11, G13, G31, G33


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


@njit(**_JIT_LOOP, inline="always")
def _station_force(monarch, CT, CD0, CDP, half_rho, U1, U3, s1, s3, w):
    """:func:`station_force` with the model's constants as scalars (for the station loop)."""
    UU = np.sqrt(U1 * U1 + U3 * U3)
    iu = 1.0 / UU if UU > 0.0 else 0.0
    CL, CD = _coefficients(monarch, CT, CD0, CDP, s1 * U1 * iu, s3 * U3 * iu)
    k0 = half_rho * UU * w
    sg = s1 * s3
    # e2 x U = (U3, 0, -U1)
    return k0 * (CL * sg * U3 - CD * U1), k0 * (-CL * sg * U1 - CD * U3)


@njit(**_JIT_LOOP, inline="always")
def station_force(ins, U1, U3, s1, s3, w):
    """Force (dF1, dF3) of one blade element with weight ``w = c dr`` (wing frame).

    ``s1``, ``s3`` are the signs used for U1 and U3: the true signs reproduce eqs 11-12
    (|U1| = s1 U1, sgn(U1 U3) = s1 s3); frozen signs give the smooth continuation of
    one side of a sign change, which the integrator uses within a step. A still element
    (U = 0) gives zero.
    """
    return _station_force(ins[I_AERO] == AERO_MONARCH, ins[I_CT], ins[I_CD0], ins[I_CDPI2],
                          0.5 * ins[I_RHO], U1, U3, s1, s3, w)


@njit(**_JIT_LOOP, inline="always")
def _force_changes(monarch, ins, U1, U3, s1a, s3a, s1b, s3b, w, m, dF1, dF3):
    half_rho = 0.5 * ins[I_RHO]
    CT, CD0, CDP = ins[I_CT], ins[I_CD0], ins[I_CDPI2]
    for i in range(m):
        a1, a3 = _station_force(monarch, CT, CD0, CDP, half_rho, U1[i], U3[i], s1a[i], s3a[i], w[i])
        b1, b3 = _station_force(monarch, CT, CD0, CDP, half_rho, U1[i], U3[i], s1b[i], s3b[i], w[i])
        dF1[i] = a1 - b1
        dF3[i] = a3 - b3


@njit(**_JIT_LOOP)
def station_force_changes(ins, U1, U3, s1a, s3a, s1b, s3b, w, m, dF1, dF3):
    """:func:`station_force` at the signs (s1a, s3a) minus at (s1b, s3b), elementwise over
    the first ``m`` entries of the arrays, into ``dF1``, ``dF3``: the force jumps of many
    sign flips at once (branch-free, so the loop vectorises like the station sum)."""
    if ins[I_AERO] == AERO_MONARCH:
        _force_changes(True, ins, U1, U3, s1a, s3a, s1b, s3b, w, m, dF1, dF3)
    else:
        _force_changes(False, ins, U1, U3, s1a, s3a, s1b, s3b, w, m, dF1, dF3)


@njit(**_JIT_LOOP, inline="always")
def _station_loop(monarch, live, ins, a1, a3, b1, b3, sign, s1a, s3a):
    n = int(ins[I_NST])
    half_rho = 0.5 * ins[I_RHO]
    CT, CD0, CDP = ins[I_CT], ins[I_CD0], ins[I_CDPI2]
    F1 = 0.0
    F3 = 0.0
    M1 = 0.0
    M3 = 0.0
    for k in range(n):
        r = ins[I_ST + k]
        w = ins[I_ST + n + k]
        U1 = a1 + sign * r * b1
        U3 = a3 + sign * r * b3
        if live:
            s1 = np.float64(U1 > 0.0) - np.float64(U1 < 0.0)
            s3 = np.float64(U3 > 0.0) - np.float64(U3 < 0.0)
        else:
            s1 = s1a[k]
            s3 = s3a[k]
        dF1, dF3 = _station_force(monarch, CT, CD0, CDP, half_rho, U1, U3, s1, s3, w)
        F1 += dF1
        F3 += dF3
        M1 += r * dF3
        M3 -= r * dF1
    return F1, F3, sign * M1, sign * M3


@njit(**_JIT_LOOP)
def _station_sum(ins, a1, a3, b1, b3, sign, s1a, s3a, live):
    """The blade-element sum, written branch-free so that LLVM vectorises it: at the true
    signs (``live``) or at the signs ``s1a``, ``s3a``. One loop per aerodynamic model and
    sign mode, each with its choice fixed at compile time (a vectorised loop computes both
    sides of a branch left inside it: the sinusoidal model would pay for the monarch's
    angle of attack). The true-sign loop computes the signs in the loop (fused): writing
    them first and running the frozen-sign loop on them compiled one loop fewer (about
    3 s less of a cold start) but made the objective's sample grid, which evaluates at
    the true signs, 10-15 % slower on an AMD EPYC (README, Numerics and speed)."""
    if ins[I_AERO] == AERO_MONARCH:
        if live:
            return _station_loop(True, True, ins, a1, a3, b1, b3, sign, s1a, s3a)
        return _station_loop(True, False, ins, a1, a3, b1, b3, sign, s1a, s3a)
    if live:
        return _station_loop(False, True, ins, a1, a3, b1, b3, sign, s1a, s3a)
    return _station_loop(False, False, ins, a1, a3, b1, b3, sign, s1a, s3a)


@njit(**_JIT)
def wing_force(ins, a1, a3, b1, b3, sign, aux, off):
    """Aerodynamic force and moment about the root of one wing, wing frame.

    ``sign`` is +1 for the right wing and -1 for the left (mirrored r axis: U uses
    ``a + sign r b`` and the moment ``sign * sum r e2 x dF``). ``aux[0] == 0``: the
    true signs of U1, U3 (eqs 11-15 exactly; the rest of ``aux`` is not read);
    otherwise the frozen signs ``aux[1 + off + k]`` (U1) and ``aux[1 + off + n + k]``
    (U3) of station k. Returns (F1, F3, M1, M3); the e2 components vanish identically.
    """
    if aux[0] == 0.0:
        return _station_sum(ins, a1, a3, b1, b3, sign, aux, aux, True)
    n = int(ins[I_NST])
    return _station_sum(ins, a1, a3, b1, b3, sign, aux[1 + off : 1 + off + n], aux[1 + off + n : 1 + off + 2 * n],
                        False)


@njit(**_JIT)
def classify_wing(ins, a1, a3, b1, b3, sign, aux, off):
    """Write the true signs of U1, U3 at every station into ``aux`` (layout of :func:`wing_force`)."""
    n = int(ins[I_NST])
    for k in range(n):
        r = ins[I_ST + k]
        U1 = a1 + sign * r * b1
        U3 = a3 + sign * r * b3
        # the sign (0 at 0), branch-free so the loop vectorises
        aux[1 + off + k] = np.float64(U1 > 0.0) - np.float64(U1 < 0.0)
        aux[1 + off + n + k] = np.float64(U3 > 0.0) - np.float64(U3 < 0.0)


# ---- the registry of aerodynamic models ---------------------------------------------
def _monarch_np(alpha: np.ndarray, C_T: float = 0.0, C_D0: float = 0.0, C_Dpi2: float = 0.0):
    a = np.degrees(alpha)
    CL = CL_MEAN + CL_AMP * np.sin(np.radians(CL_FREQ * a - CL_PHASE_DEG))
    CD = CD_MEAN - CD_AMP * np.cos(np.radians(CD_FREQ * a - CD_PHASE_DEG))
    return CL, CD


def _sinusoidal_np(alpha: np.ndarray, C_T: float = 0.0, C_D0: float = 0.0, C_Dpi2: float = 0.0):
    return C_T * np.sin(2 * alpha), C_D0 * np.cos(alpha) ** 2 + C_Dpi2 * np.sin(alpha) ** 2


@dataclass(frozen=True)
class AeroKind:
    """One aerodynamic model: its name in insect files (``aero: {kind: NAME, ...}``), its code in
    the packed insect (``ins[I_AERO]``), the parameters it reads (packed into ``ins[I_CT]``,
    ``ins[I_CD0]``, ``ins[I_CDPI2]`` in this order), and its (C_L, C_D) in NumPy
    (``coefficients(alpha, **params)``, alpha in rad). The compiled force and its
    derivatives are :func:`coefficients` / :func:`coefficient_slopes` above, side by side."""

    name: str
    code: int
    params: tuple[str, ...]
    coefficients: Callable[..., tuple[np.ndarray, np.ndarray]]
    description: str


#: The aerodynamic models by name.
AERO_KINDS: dict[str, AeroKind] = {
    "monarch": AeroKind("monarch", AERO_MONARCH, (), _monarch_np,
                        "the monarch's fitted coefficients (paper eqs 9-10)"),
    "sinusoidal": AeroKind("sinusoidal", AERO_SINUSOIDAL, ("C_T", "C_D0", "C_Dpi2"), _sinusoidal_np,
                           "C_L = C_T sin 2 alpha, C_D = C_D0 cos^2 alpha + C_Dpi2 sin^2 alpha (paper section 4.6)"),
}


def aero_kind_names() -> tuple[str, ...]:
    return tuple(AERO_KINDS)


def aero_kind(name: str) -> AeroKind:
    """The registered model ``name`` (FlapgymValueError naming the allowed ones otherwise)."""
    try:
        return AERO_KINDS[name]
    except (KeyError, TypeError):
        raise FlapgymValueError(
            f"aero.kind must be one of {', '.join(repr(k) for k in AERO_KINDS)}, got {name!r}") from None
