"""Wing, body and abdomen kinematics (paper eqs 2-8) with exact first and second derivatives.

One interface serves both kinds of kinematics: :func:`angles` evaluates the parametric
waveforms of eqs 4-8 or a Fourier series (the live-monarch fit, section 2.4), chosen
by ``kin[K_KIND]``; :func:`frames` turns the angles into attitudes and angular
velocities. Everything downstream (aerodynamics, dynamics, integrator) sees only
``frames``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from flapgym.physics.layout import (
    K_DPHI_0, K_DPHI_M, K_DPSI_0, K_DTHETA_0, FOURIER_BASE, FOURIER_STRIDE, K_BETA, K_F, K_KIND, K_PHI_0, K_PHI_K, K_PHI_M, K_PSI_0,
    K_PSI_A, K_PSI_M, K_PSI_N, K_THA_0, K_THA_A, K_THA_M, K_THB_0, K_THB_A, K_THB_M,
    K_THETA_0, K_THETA_A, K_THETA_C, K_THETA_M, KIND_PARAMETRIC,
)
from flapgym.physics.kernel_io import kernel_input
from flapgym.physics.so3 import mirror_y, mm, rot_x, rot_y, rot_z

__all__ = ["angles", "angles_of", "angle_series_of", "abdomen_angle", "frames", "frames_of", "wing_rates",
           "lr_symmetric", "mirrored_wings", "stroke_half_difference"]

_JIT = dict(cache=True, nogil=True, error_model="numpy")
TWO_PI = 2.0 * np.pi
# the Fourier series' indices as typed constants: a literal integer argument would compile
# _fourier once per index (see flapgym/physics/dynamics.py)
_PHI, _THETA, _PSI, _THB, _THA = (np.int64(j) for j in range(5))


@njit(**_JIT)
def _fourier(kin, j, t, f):
    b = FOURIER_BASE + FOURIER_STRIDE * j
    w = TWO_PI * kin[b] * f
    nh = int(kin[b + 1])
    a0 = kin[b + 2]
    a1 = 0.0
    a2 = 0.0
    for q in range(1, nh + 1):
        an = kin[b + 2 + q]
        bn = kin[b + 7 + q]
        wq = q * w
        c = np.cos(wq * t)
        s = np.sin(wq * t)
        a0 += an * c + bn * s
        a1 += wq * (-an * s + bn * c)
        a2 += -wq * wq * (an * c + bn * s)
    return a0, a1, a2


@njit(**_JIT, inline="always")
def _stroke_wave(K, w, t):
    """u = K cos(w t) of eq 4, its two derivatives, q = 1 - u^2 and sqrt(q)."""
    c = np.cos(w * t)
    s = np.sin(w * t)
    u = K * c
    u1 = -K * w * s
    u2 = -K * w * w * c
    q = 1.0 - u * u
    return u, u1, u2, q, np.sqrt(q)


@njit(**_JIT)
def angles(kin, t):
    """Kinematic angles and their derivatives at time t (s).

    Returns a 15-tuple: (phi, phi', phi'', theta, theta', theta'', psi, psi', psi'',
    theta_B, theta_B', theta_B'', theta_A, theta_A', theta_A''), rad, rad/s, rad/s^2.
    """
    f = kin[K_F]
    if kin[K_KIND] == KIND_PARAMETRIC:
        w = TWO_PI * f
        # flapping, eq 4
        K = kin[K_PHI_K]
        am = kin[K_PHI_M] / np.arcsin(K)
        u, u1, u2, q, sq = _stroke_wave(K, w, t)
        phi = am * np.arcsin(u) + kin[K_PHI_0]
        phi1 = am * u1 / sq
        phi2 = am * (u2 / sq + u * u1 * u1 / (q * sq))
        # pitch, eq 5
        C = kin[K_THETA_C]
        bm = kin[K_THETA_M] / np.tanh(C)
        arg = w * t + kin[K_THETA_A]
        sn = np.sin(arg)
        cs = np.cos(arg)
        g = np.tanh(C * sn)
        sech2 = 1.0 - g * g
        g1 = C * w * cs * sech2
        g2 = -C * w * w * sn * sech2 - 2.0 * g * g1 * C * w * cs
        theta = bm * g + kin[K_THETA_0]
        theta1 = bm * g1
        theta2 = bm * g2
        # deviation, eq 6
        wp = w * kin[K_PSI_N]
        argp = wp * t + kin[K_PSI_A]
        psi = kin[K_PSI_M] * np.cos(argp) + kin[K_PSI_0]
        psi1 = -kin[K_PSI_M] * wp * np.sin(argp)
        psi2 = -kin[K_PSI_M] * wp * wp * np.cos(argp)
        # body and abdomen pitch, eqs 7-8
        argb = w * t + kin[K_THB_A]
        thb = kin[K_THB_M] * np.cos(argb) + kin[K_THB_0]
        thb1 = -kin[K_THB_M] * w * np.sin(argb)
        thb2 = -kin[K_THB_M] * w * w * np.cos(argb)
        arga = w * t + kin[K_THA_A]
        tha = kin[K_THA_M] * np.cos(arga) + kin[K_THA_0]
        tha1 = -kin[K_THA_M] * w * np.sin(arga)
        tha2 = -kin[K_THA_M] * w * w * np.cos(arga)
        return (phi, phi1, phi2, theta, theta1, theta2, psi, psi1, psi2,
                thb, thb1, thb2, tha, tha1, tha2)
    p0, p1, p2 = _fourier(kin, _PHI, t, f)
    t0, t1, t2 = _fourier(kin, _THETA, t, f)
    s0, s1, s2 = _fourier(kin, _PSI, t, f)
    b0, b1, b2 = _fourier(kin, _THB, t, f)
    a0, a1, a2 = _fourier(kin, _THA, t, f)
    return (p0, p1, p2, t0, t1, t2, s0, s1, s2, b0, b1, b2, a0, a1, a2)


@njit(**_JIT)
def wing_rates(phi, phi1, phi2, theta, theta1, theta2, psi, psi1, psi2):
    """Right-wing angular velocity and acceleration in the wing frame (docs/model.md, Frames).

    W_R = [cpsi ctheta phi' + stheta psi', spsi phi' + theta', cpsi stheta phi' - ctheta psi'],
    and its exact time derivative. The left wing's are (-W1, W2, -W3).
    """
    cp, sp = np.cos(psi), np.sin(psi)
    ct, st = np.cos(theta), np.sin(theta)
    W = (cp * ct * phi1 + st * psi1, sp * phi1 + theta1, cp * st * phi1 - ct * psi1)
    Wd = (
        -sp * psi1 * ct * phi1 - cp * st * theta1 * phi1 + cp * ct * phi2 + ct * theta1 * psi1 + st * psi2,
        cp * psi1 * phi1 + sp * phi2 + theta2,
        -sp * psi1 * st * phi1 + cp * ct * theta1 * phi1 + cp * st * phi2 + st * theta1 * psi1 - ct * psi2,
    )
    return W, Wd


@njit(**_JIT, inline="always")
def lr_symmetric(kin):
    """Whether the gait is left-right symmetric: all four wing differences (dphi_m, dphi_0,
    dtheta_0, dpsi_0) zero, so that the left wing's motion is the right's mirror image."""
    return (kin[K_DPHI_M] == 0.0 and kin[K_DPHI_0] == 0.0 and kin[K_DTHETA_0] == 0.0
            and kin[K_DPSI_0] == 0.0)


@njit(**_JIT, inline="always")
def mirrored_wings(fr):
    """Whether the frames' left wing is exactly the right's mirror image (attitude and rate):
    true at every instant of a symmetric gait (:func:`frames` builds it so), false in general
    for a gait with wing differences."""
    QR, WR, QL, WL = fr[3], fr[4], fr[6], fr[7]
    return (QL[0] == QR[0] and QL[1] == -QR[1] and QL[2] == QR[2] and QL[3] == -QR[3]
            and QL[4] == QR[4] and QL[5] == -QR[5] and QL[6] == QR[6] and QL[7] == -QR[7]
            and QL[8] == QR[8] and WL[0] == -WR[0] and WL[1] == WR[1] and WL[2] == -WR[2])


@njit(**_JIT)
def stroke_half_difference(kin, t):
    """Half the right-minus-left flapping angle of a parametric gait and its two derivatives
    (rad, rad/s, rad/s^2): from eq 4, ``(dphi_m asin(phi_K cos wt) / asin(phi_K) + dphi_0) / 2``."""
    K = kin[K_PHI_K]
    am = 0.5 * kin[K_DPHI_M] / np.arcsin(K)
    u, u1, u2, q, sq = _stroke_wave(K, TWO_PI * kin[K_F], t)
    return (am * np.arcsin(u) + 0.5 * kin[K_DPHI_0], am * u1 / sq,
            am * (u2 / sq + u * u1 * u1 / (q * sq)))


@njit(**_JIT, inline="always")
def _wing(beta, phi, phi1, phi2, th, th1, th2, psi, psi1, psi2):
    """A right-wing-convention attitude relative to the body (eq 2) and its rates."""
    Q = mm(mm(rot_y(beta), rot_x(phi)), mm(rot_z(-psi), rot_y(th)))
    W, Wd = wing_rates(phi, phi1, phi2, th, th1, th2, psi, psi1, psi2)
    return Q, W, Wd


@njit(**_JIT)
def frames(kin, t):
    """Attitudes and angular velocities of all parts at time t.

    Returns (R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA): R the body attitude
    (inertial <- body), Q_i the part attitude relative to the body, W (body frame) and
    W_i (part frame) angular velocities, Wd their time derivatives. The left wing is the
    right's mirror image (``Q_L = M Q_R M``, M = diag(1, -1, 1)), of its own angles when the
    gait has wing differences (:func:`lr_symmetric`).
    """
    (phi, phi1, phi2, th, th1, th2, psi, psi1, psi2,
     thb, thb1, thb2, tha, tha1, tha2) = angles(kin, t)
    R = rot_y(thb)
    W = (0.0, thb1, 0.0)
    Wd = (0.0, thb2, 0.0)
    if lr_symmetric(kin):
        QR = mm(mm(rot_y(kin[K_BETA]), rot_x(phi)), mm(rot_z(-psi), rot_y(th)))
        WR, WdR = wing_rates(phi, phi1, phi2, th, th1, th2, psi, psi1, psi2)
        QL = mirror_y(QR)
        WL = (-WR[0], WR[1], -WR[2])
        WdL = (-WdR[0], WdR[1], -WdR[2])
    else:
        # wing differences: the right wing at value + d/2, the left (in its mirrored
        # convention) at value - d/2 (parametric gaits only)
        e, e1, e2 = stroke_half_difference(kin, t)
        dth = 0.5 * kin[K_DTHETA_0]
        dps = 0.5 * kin[K_DPSI_0]
        QR, WR, WdR = _wing(kin[K_BETA], phi + e, phi1 + e1, phi2 + e2, th + dth, th1, th2, psi + dps, psi1, psi2)
        Ql, Wl, Wdl = _wing(kin[K_BETA], phi - e, phi1 - e1, phi2 - e2, th - dth, th1, th2, psi - dps, psi1, psi2)
        QL = mirror_y(Ql)
        WL = (-Wl[0], Wl[1], -Wl[2])
        WdL = (-Wdl[0], Wdl[1], -Wdl[2])
    QA = rot_y(tha)
    WA = (0.0, tha1, 0.0)
    WdA = (0.0, tha2, 0.0)
    return R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA


@njit(**_JIT)
def angle_series(kin, t):
    """All 15 angle values/derivatives of :func:`angles` at each time in t: (m, 15)."""
    out = np.empty((t.shape[0], 15))
    for k in range(t.shape[0]):
        a = angles(kin, t[k])
        for j in range(15):
            out[k, j] = a[j]
    return out


def abdomen_angle(kin, t):
    """theta_A(t) and theta_A'(t) (rad, rad/s) at the times t."""
    a = angle_series_of(kin, t)
    return a[:, 12].copy(), a[:, 13].copy()


def angle_series_of(kin, t) -> np.ndarray:
    """:func:`angle_series` called from Python (see :func:`angles_of`)."""
    return angle_series(kernel_input(kin), kernel_input(t))


def angles_of(kin, t: float) -> tuple:
    """:func:`angles` called from Python: ``kin`` passed as the read-only array the simulator
    passes (:func:`flapgym.physics.kernel_io.kernel_input`), so no second version compiles."""
    return angles(kernel_input(kin), float(t))


def frames_of(kin, t: float) -> tuple:
    """:func:`frames` called from Python (see :func:`angles_of`)."""
    return frames(kernel_input(kin), float(t))
