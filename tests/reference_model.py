"""A slow, plain NumPy reference of the model, written independently of flapgym's
compiled path and used only by the tests to check it.

It follows SPEC 1-6 literally: rotation matrices from explicit exponentials, the
angle of attack as eq 15 prints it (acos), vectorised stations, and the position
dynamics from the kinetic energy by differentiation (no hand-derived part
accelerations). Functions accept a complex time so that derivatives can be taken by
the complex step, which is exact to rounding.
"""

from __future__ import annotations

import numpy as np

from flapgym.model.insect import Insect

E1, E2, E3 = np.eye(3)


def hat(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]], dtype=a.dtype)


def expm_axis(axis: int, ang):
    c, s = np.cos(ang), np.sin(ang)
    R = np.eye(3, dtype=np.result_type(ang, float))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R[i, i] = c
    R[j, j] = c
    R[i, j] = -s
    R[j, i] = s
    return R


def angles(g, t):
    """(phi, theta, psi, theta_B, theta_A) at t (complex t allowed), eqs 4-8."""
    w = 2 * np.pi * g.f
    phi = g.phi_m / np.arcsin(g.phi_K) * np.arcsin(g.phi_K * np.cos(w * t)) + g.phi_0
    theta = g.theta_m / np.tanh(g.theta_C) * np.tanh(g.theta_C * np.sin(w * t + g.theta_a)) + g.theta_0
    psi = g.psi_m * np.cos(g.psi_N * w * t + g.psi_a) + g.psi_0
    thb = g.theta_Bm * np.cos(w * t + g.theta_Ba) + g.theta_B0
    tha = g.theta_Am * np.cos(w * t + g.theta_Aa) + g.theta_A0
    return phi, theta, psi, thb, tha


def angle_rates(g, t):
    """Time derivatives of :func:`angles` by the chain rule (complex t allowed)."""
    w = 2 * np.pi * g.f
    K = g.phi_K
    u = K * np.cos(w * t)
    p1 = g.phi_m / np.arcsin(K) * (-K * w * np.sin(w * t)) / np.sqrt(1 - u * u)
    C = g.theta_C
    th = np.tanh(C * np.sin(w * t + g.theta_a))
    t1 = g.theta_m / np.tanh(C) * (1 - th * th) * C * w * np.cos(w * t + g.theta_a)
    s1 = -g.psi_m * g.psi_N * w * np.sin(g.psi_N * w * t + g.psi_a)
    b1 = -g.theta_Bm * w * np.sin(w * t + g.theta_Ba)
    a1 = -g.theta_Am * w * np.sin(w * t + g.theta_Aa)
    return p1, t1, s1, b1, a1


def attitudes(g, t):
    """R, Q_R, Q_L, Q_A (eqs 2-3, 7-8)."""
    phi, theta, psi, thb, tha = angles(g, t)
    Sb = expm_axis(1, g.beta)
    QR = Sb @ expm_axis(0, phi) @ expm_axis(2, -psi) @ expm_axis(1, theta)
    QL = Sb @ expm_axis(0, -phi) @ expm_axis(2, psi) @ expm_axis(1, theta)
    return expm_axis(1, thb), QR, QL, expm_axis(1, tha)


def d_dt(fun, t, h=1e-20):
    """Complex-step derivative of a real-analytic function of time."""
    return np.imag(fun(t + 1j * h)) / h


def angular_velocities(g, t):
    """W (body), W_R, W_L, W_A (own frames) from Q^T dQ/dt by the complex step (real t)."""
    out = []
    for i in range(4):
        Q = np.real(attitudes(g, t)[i])
        dQ = d_dt(lambda s: attitudes(g, s)[i], t)
        A = Q.T @ dQ
        out.append(np.array([A[2, 1], A[0, 2], A[1, 0]]))
    return out


class Reference:
    """The reference model for one insect (paper options: eq 14 as printed, halved centroid)."""

    def __init__(self, insect: Insect, n_stations: int = 50, body_rate_frame: str = "paper"):
        self.I = insect
        self.m = insect.m
        self.parts = {
            "R": (insect.m_R, insect.J_R, insect.nu_R("paper"), insect.mu_R),
            "L": (insect.m_L, insect.J_L, insect.nu_L("paper"), insect.mu_L),
            "A": (insect.m_A, insect.J_A, insect.nu_A, insect.mu_A),
        }
        self.r = np.linspace(0, insect.l, n_stations)
        self.c = insect.chord(self.r)
        self.dr = insect.l / (n_stations - 1)
        self.consistent = body_rate_frame == "consistent"

    # -- aerodynamics (eqs 9-15) ------------------------------------------------------
    def coeffs(self, alpha):
        return self.I.aero.coefficients(alpha)

    def wing(self, g, t, v, side):
        R, QR, QL, QA = [np.real(M) for M in attitudes(g, t)]
        W, WR, WL, WA = angular_velocities(g, t)
        Q, Wi, mu, s = (QR, WR, self.I.mu_R, 1.0) if side == "R" else (QL, WL, self.I.mu_L, -1.0)
        P = np.eye(3) - np.outer(E2, E2)
        om = (Q.T @ W if self.consistent else Q @ W) + Wi
        U = (P @ Q.T @ (R.T @ v + np.cross(W, mu)))[None, :] + s * self.r[:, None] * np.cross(om, E2)[None, :]
        nU = np.linalg.norm(U, axis=1)
        ok = nU > 0
        alpha = np.zeros_like(nU)
        alpha[ok] = np.arccos(np.clip(np.abs(U[ok, 0]) / nU[ok], 0, 1))
        CL, CD = self.coeffs(alpha)
        sg = np.sign(U[:, 0] * U[:, 2])
        e2xU = np.cross(E2[None, :], U)
        dL = 0.5 * 1.225 * (CL * sg * nU * self.c * self.dr)[:, None] * e2xU
        dD = -0.5 * 1.225 * (CD * nU * self.c * self.dr)[:, None] * U
        dF = dL + dD
        F = dF.sum(0)
        M = s * np.cross(E2[None, :], dF * self.r[:, None]).sum(0)
        return F, M

    # -- energy (SPEC 6) -------------------------------------------------------------
    def kinetic(self, g, t, v):
        """Kinetic energy; t may be complex (angular velocities then by the analytic SPEC 1 formulas)."""
        R, QR, QL, QA = attitudes(g, t)
        W, WR, WL, WA = self._rates(g, t)
        Qs = {"R": (QR, WR), "L": (QL, WL), "A": (QA, WA)}
        T = 0.5 * self.I.m_B * v @ v + 0.5 * W @ self.I.J_B @ W
        for k, (m, J, nu, mu) in self.parts.items():
            Q, Wi = Qs[k]
            p = mu + Q @ nu
            vc = v + R @ (np.cross(W, p) + Q @ np.cross(Wi, nu))
            w = Q.T @ W + Wi
            T = T + 0.5 * m * vc @ vc + 0.5 * w @ (J + m * hat(nu) @ hat(nu)) @ w
        return T

    def _rates(self, g, t):
        """SPEC 1's closed forms with analytic angle rates (complex-t capable)."""
        phi, theta, psi, thb, tha = angles(g, t)
        p1, t1, s1, b1, a1 = angle_rates(g, t)
        cp, sp, ct, st = np.cos(psi), np.sin(psi), np.cos(theta), np.sin(theta)
        WR = np.array([cp * ct * p1 + st * s1, sp * p1 + t1, cp * st * p1 - ct * s1])
        WL = np.array([-WR[0], WR[1], -WR[2]])
        z = 0 * b1
        return np.array([z, b1, z]), WR, WL, np.array([z, a1, z])

    def momentum_offset(self, g, t):
        """c(t) = dT/dv - m v, from the kinetic energy by polarisation (T is quadratic in v)."""
        out = []
        eps = 1.0
        for i in range(3):
            e = np.zeros(3)
            e[i] = eps
            out.append((self.kinetic(g, t, e) - self.kinetic(g, t, -e)) / (2 * eps))
        return np.array(out)

    def accel_lagrange(self, g, t, v):
        """xddot from the Euler-Lagrange x-row: d/dt (m v + c(t)) = f_x + m g e3."""
        R, QR, QL, QA = [np.real(M) for M in attitudes(g, t)]
        FR, _ = self.wing(g, t, v, "R")
        FL, _ = self.wing(g, t, v, "L")
        fx = R @ (QR @ FR + QL @ FL)
        cdot = d_dt(lambda s: self.momentum_offset(g, s), t)
        return (fx + self.m * 9.81 * E3 - cdot) / self.m
