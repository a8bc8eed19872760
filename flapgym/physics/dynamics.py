"""Position dynamics, joint torques, energy and power (paper eqs 17-20, docs/model.md, Dynamics, energy and objective).

With the attitudes prescribed, eq 18 is Newton's law for the whole insect's centre of
mass: ``m xddot = R (Q_R F_R + Q_L F_L) + m g e3 - sum_i m_i d^2/dt^2 (R p_i)`` with
``p_i = mu_i + Q_i nu_i``. The joint torques are the Euler-Lagrange W_i rows of eq 17,
computed here part by part as Newton-Euler about each joint (the same numbers):
``f_tau,i = J_i dw_i/dt + w_i x J_i w_i + m_i nu_i x ((R Q_i)^T (a_joint - g e3)) - M_i``,
``w_i = Q_i^T W + W_i``, reported as ``tau_i = Q_i f_tau,i`` in the body frame.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from flapgym.physics.aero import classify_wing, wing_force, wing_velocity_terms
from flapgym.physics.kinematics import frames, mirrored_wings
from flapgym.physics.layout import (
    I_G, I_JA, I_JB, I_JL, I_JR, I_M, I_MA, I_MB, I_ML, I_MR, I_MUA, I_MUL, I_MUR, I_NUA,
    I_NST, I_NUL, I_NUR, I_ST, O_E, O_FL, O_FR, O_KE, O_ML, O_MR, O_PA,
    O_PAERO, O_PL, O_PR, O_TAUA, O_TAUB, O_TAUL, O_TAUR, O_XDD,
)
from flapgym.physics.so3 import add, cross, dot, mm, mtv, mv, scale, sub

__all__ = [
    "wing_forces", "wing_forces_sym", "accel", "rhs_prescribed", "sample_outputs", "sample_outputs_into", "part_accel", "switch_basis",
    "switch_values", "classify", "position_rhs", "outputs_from",
]

_JIT = dict(cache=True, nogil=True, error_model="numpy")


@njit(**_JIT)
def live_aux(ins):
    """The ``aux`` of true-sign evaluation (``aux[0] == 0``; the integrator's layout, the sign
    slots unused). A new writable array, of the same type as the integrator's own ``aux``:
    a module-level constant would be a read-only array to numba and compile a second copy
    of every force kernel it reaches."""
    aux = np.zeros(1 + 4 * int(ins[I_NST]))
    return aux


# A kernel called from another with a constant integer argument is compiled once per value
# (numba types the constant as a literal); the offsets and packed-array readers below are
# therefore a typed constant (np.int64, which numba does not treat as a literal) and tiny
# functions inlined into their callers.
_RIGHT = np.int64(0)  # the right wing's offset in aux (the left wing's is 2 n)


@njit(**_JIT, inline="always")
def _v3(a, i):
    return (a[i], a[i + 1], a[i + 2])


@njit(**_JIT, inline="always")
def _m3(a, i):
    return (a[i], a[i + 1], a[i + 2], a[i + 3], a[i + 4], a[i + 5], a[i + 6], a[i + 7], a[i + 8])


@njit(**_JIT)
def part_accel(R, W, Wd, Q, Wi, Wdi, mu, nu):
    """d^2/dt^2 (R p) with p = mu + Q nu, inertial frame (m/s^2)."""
    p = add(mu, mv(Q, nu))
    Wn = cross(Wi, nu)
    pd = mv(Q, Wn)
    pdd = mv(Q, add(cross(Wi, Wn), cross(Wdi, nu)))
    inner = add(add(cross(W, cross(W, p)), cross(Wd, p)), add(scale(2.0, cross(W, pd)), pdd))
    return mv(R, inner)


@njit(**_JIT)
def wing_forces(ins, fr, v, aux):
    """Aerodynamic forces and root moments of both wings (wing frames).

    Returns (F_R, M_R, F_L, M_L) as 3-tuples. ``aux`` selects true or frozen signs
    (see :func:`flapgym.physics.aero.wing_force`). With zero lateral velocity the
    symmetric kinematics make the left wing's airflow the mirror image of the
    right's (U_L(r) = U_R(r)), so only one wing is evaluated (the thorax pitching only,
    as the prescribed thorax does; :func:`wing_forces_sym` for a free one); a gait with wing
    differences has no such symmetry (:func:`flapgym.physics.kinematics.mirrored_wings`).
    """
    return wing_forces_sym(ins, fr, v, aux, v[1] == 0.0 and mirrored_wings(fr))


@njit(**_JIT, inline="always")
def wing_forces_sym(ins, fr, v, aux, sym):
    """:func:`wing_forces` with the mirror symmetry of the flight given: ``sym`` when the left
    wing's airflow is the right's mirror image (zero lateral velocity, the thorax pitching only)."""
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    n = int(ins[I_NST])
    a1, a3, b1, b3 = wing_velocity_terms(ins, R, W, QR, WR, _v3(ins, I_MUR), v)
    F1, F3, M1, M3 = wing_force(ins, a1, a3, b1, b3, 1.0, aux, _RIGHT)
    FR = (F1, 0.0, F3)
    MR = (M1, 0.0, M3)
    if sym:
        return FR, MR, FR, (-M1, 0.0, -M3)
    c1, c3, d1, d3 = wing_velocity_terms(ins, R, W, QL, WL, _v3(ins, I_MUL), v)
    G1, G3, N1, N3 = wing_force(ins, c1, c3, d1, d3, -1.0, aux, 2 * n)
    return FR, MR, (G1, 0.0, G3), (N1, 0.0, N3)


@njit(**_JIT)
def switch_basis(ins, fr, v):
    """(a1, a3, b1, b3) of the right wing and (c1, c3, d1, d3) of the left: station k's
    airflow is U1 = a1 + r_k b1, U3 = a3 + r_k b3 (right), U1 = c1 - r_k d1, ... (left)."""
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    a1, a3, b1, b3 = wing_velocity_terms(ins, R, W, QR, WR, _v3(ins, I_MUR), v)
    c1, c3, d1, d3 = wing_velocity_terms(ins, R, W, QL, WL, _v3(ins, I_MUL), v)
    return (a1, a3, b1, b3, c1, c3, d1, d3)


@njit(**_JIT)
def switch_values(ins, basis, nq, out):
    """Switching functions 0..nq-1 into ``out``: index j = (2 wing + component) n + station,
    wing 0 right, 1 left; component 0 is U1, 1 is U3; U = a + r_k b on the right wing and
    a - r_k b on the left (the basis of :func:`switch_basis`). Runs at four nodes of every step."""
    n = int(ins[I_NST])
    q = 0
    for wing in range(2):
        o = 4 * wing
        sgn = 1.0 if wing == 0 else -1.0
        for comp in range(2):
            a = basis[o + comp]
            b = sgn * basis[o + 2 + comp]
            for k in range(n):
                if q >= nq:
                    return
                out[q] = a + ins[I_ST + k] * b
                q += 1


@njit(**_JIT)
def classify(ins, fr, v, aux):
    """Store the true signs of every station's U1, U3 (both wings) in ``aux[1:]``."""
    n = int(ins[I_NST])
    b = switch_basis(ins, fr, v)
    classify_wing(ins, b[0], b[1], b[2], b[3], 1.0, aux, _RIGHT)
    classify_wing(ins, b[4], b[5], b[6], b[7], -1.0, aux, 2 * n)


@njit(**_JIT)
def accel(ins, fr, FR, FL):
    """xddot (inertial, m/s^2) from Newton's law for the whole insect (eq 18)."""
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    m = ins[I_M]
    Fa = mv(R, add(mv(QR, FR), mv(QL, FL)))
    aR = part_accel(R, W, Wd, QR, WR, WdR, _v3(ins, I_MUR), _v3(ins, I_NUR))
    aL = part_accel(R, W, Wd, QL, WL, WdL, _v3(ins, I_MUL), _v3(ins, I_NUL))
    aA = part_accel(R, W, Wd, QA, WA, WdA, _v3(ins, I_MUA), _v3(ins, I_NUA))
    inert = add(add(scale(ins[I_MR], aR), scale(ins[I_ML], aL)), scale(ins[I_MA], aA))
    s = sub(Fa, inert)
    return (s[0] / m, s[1] / m, s[2] / m + ins[I_G])


@njit(**_JIT)
def position_rhs(ins, fr, y, aux, dy):
    """dy[0:6] of the position ODE (eq 18) with the frames ``fr`` already evaluated."""
    v = (y[3], y[4], y[5])
    FR, MR, FL, ML = wing_forces(ins, fr, v, aux)
    a = accel(ins, fr, FR, FL)
    dy[0] = y[3]
    dy[1] = y[4]
    dy[2] = y[5]
    dy[3] = a[0]
    dy[4] = a[1]
    dy[5] = a[2]


@njit(**_JIT)
def rhs_prescribed(t, y, kin, ins, aux, dy):
    """Right-hand side of the 6-state position ODE (x, xdot): writes dy.

    ``aux`` carries the sign mode and frozen signs of the blade elements.
    """
    position_rhs(ins, frames(kin, t), y, aux, dy)


@njit(**_JIT)
def _joint_torque(ins, R, W, Wd, Q, Wi, Wdi, J, nu, mu, m, Maero, xdd):
    """Generalized joint force f_tau (part frame) that holds a part on its prescribed motion."""
    g = ins[I_G]
    QtW = mtv(Q, W)
    w = add(QtW, Wi)
    wd = add(add(scale(-1.0, cross(Wi, QtW)), mtv(Q, Wd)), Wdi)
    aO = add(xdd, mv(R, add(cross(W, cross(W, mu)), cross(Wd, mu))))
    RQ = mm(R, Q)
    gl = mtv(RQ, (aO[0], aO[1], aO[2] - g))
    Jw = mv(J, w)
    f = add(add(mv(J, wd), cross(w, Jw)), scale(m, cross(nu, gl)))
    return sub(f, Maero), w


@njit(**_JIT)
def _part_ke(ins, R, W, v, Q, Wi, J, nu, mu, m):
    p = add(mu, mv(Q, nu))
    vc = add(v, mv(R, add(cross(W, p), mv(Q, cross(Wi, nu)))))
    w = add(mtv(Q, W), Wi)
    Jw = mv(J, w)
    # (J + m hat(nu)^2) w = J w + m nu x (nu x w)
    Jc = add(Jw, scale(m, cross(nu, cross(nu, w))))
    return 0.5 * m * dot(vc, vc) + 0.5 * dot(w, Jc), mv(R, p)


@njit(**_JIT)
def sample_outputs(t, x, v, kin, ins, out):
    """All sampled quantities at (t, x, v) (true signs): fills ``out`` per the ``O_*`` layout."""
    sample_outputs_into(t, x, v, kin, ins, live_aux(ins), out)


@njit(**_JIT)
def sample_outputs_into(t, x, v, kin, ins, aux, out):
    """:func:`sample_outputs` with the true-sign ``aux`` (:func:`live_aux`) given: the
    simulator's sampling loop makes one for all its grid points (a new one at each point
    cost about 5 % of the objective's time)."""
    fr = frames(kin, t)
    FR, MR, FL, ML = wing_forces(ins, fr, v, aux)
    xdd = accel(ins, fr, FR, FL)
    outputs_from(ins, fr, x, v, xdd, FR, MR, FL, ML, out)


@njit(**_JIT)
def outputs_from(ins, fr, x, v, xdd, FR, MR, FL, ML, out):
    """The sampled quantities given the frames (with the abdomen's actual motion), the
    body acceleration and the aerodynamic forces: torques, energy, powers."""
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    zero = (0.0, 0.0, 0.0)
    fR, wR = _joint_torque(ins, R, W, Wd, QR, WR, WdR, _m3(ins, I_JR), _v3(ins, I_NUR), _v3(ins, I_MUR), ins[I_MR], MR, xdd)
    fL, wL = _joint_torque(ins, R, W, Wd, QL, WL, WdL, _m3(ins, I_JL), _v3(ins, I_NUL), _v3(ins, I_MUL), ins[I_ML], ML, xdd)
    fA, wA = _joint_torque(ins, R, W, Wd, QA, WA, WdA, _m3(ins, I_JA), _v3(ins, I_NUA), _v3(ins, I_MUA), ins[I_MA], zero, xdd)
    tR = mv(QR, fR)
    tL = mv(QL, fL)
    tA = mv(QA, fA)
    # energy (eq 20)
    JB = _m3(ins, I_JB)
    ke = 0.5 * ins[I_MB] * dot(v, v) + 0.5 * dot(W, mv(JB, W))
    keR, RpR = _part_ke(ins, R, W, v, QR, WR, _m3(ins, I_JR), _v3(ins, I_NUR), _v3(ins, I_MUR), ins[I_MR])
    keL, RpL = _part_ke(ins, R, W, v, QL, WL, _m3(ins, I_JL), _v3(ins, I_NUL), _v3(ins, I_MUL), ins[I_ML])
    keA, RpA = _part_ke(ins, R, W, v, QA, WA, _m3(ins, I_JA), _v3(ins, I_NUA), _v3(ins, I_MUA), ins[I_MA])
    ke += keR + keL + keA
    g = ins[I_G]
    pot = -g * (ins[I_M] * x[2] + ins[I_MR] * RpR[2] + ins[I_ML] * RpL[2] + ins[I_MA] * RpA[2])
    # body-holding torque (body frame), Newton-Euler of the body about its centre of mass
    gz = (0.0, 0.0, g)
    tB = add(mv(JB, Wd), cross(W, mv(JB, W)))
    for_parts = (
        (QR, WR, WdR, I_MUR, I_NUR, I_MR, FR, tR),
        (QL, WL, WdL, I_MUL, I_NUL, I_ML, FL, tL),
        (QA, WA, WdA, I_MUA, I_NUA, I_MA, zero, tA),
    )
    paero = 0.0
    for Q, Wi, Wdi, imu, inu, im, F, ti in for_parts:
        mu = _v3(ins, imu)
        ac = add(xdd, part_accel(R, W, Wd, Q, Wi, Wdi, mu, _v3(ins, inu)))
        RQF = mv(R, mv(Q, F))
        fi = sub(sub(scale(ins[im], ac), scale(ins[im], gz)), RQF)
        tB = add(tB, add(ti, cross(mu, mtv(R, fi))))
        vO = add(v, mv(R, cross(W, mu)))
        paero += dot(RQF, vO)
    paero += dot(MR, wR) + dot(ML, wL)
    for k in range(3):
        out[O_XDD + k] = xdd[k]
        out[O_TAUR + k] = tR[k]
        out[O_TAUL + k] = tL[k]
        out[O_TAUA + k] = tA[k]
        out[O_FR + k] = FR[k]
        out[O_FL + k] = FL[k]
        out[O_MR + k] = MR[k]
        out[O_ML + k] = ML[k]
        out[O_TAUB + k] = tB[k]
    out[O_E] = ke + pot
    out[O_KE] = ke
    out[O_PR] = dot(tR, mv(QR, WR))
    out[O_PL] = dot(tL, mv(QL, WL))
    out[O_PA] = dot(tA, mv(QA, WA))
    out[O_PAERO] = paero
