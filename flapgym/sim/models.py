"""Right-hand sides the integrator knows, selected by an integer model code.

``MODEL_PRESCRIBED`` (0): 6 states (x, xdot), all attitudes prescribed (paper eq 18).
Further models (variational equations, passive abdomen) add a code here and a branch
in each function below; the integrator itself does not change.

The models are *switched* systems: the blade-element lift flips direction where a
station's airflow component U1 or U3 changes sign (SPEC 8), so the right-hand side
jumps there. The integrator therefore evaluates each step with the signs frozen at
the step's start (a smooth right-hand side, on which the error estimate is valid),
finds the stations whose signs changed by the step's end, locates each switching time
and corrects the state for the jump (see :func:`flapgym.sim.integrate.dp5`). The
functions here supply the switching functions and the jumps.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from flapgym.physics.dynamics import classify, jump_accel, rhs_prescribed, switch_basis
from flapgym.physics.kinematics import frames
from flapgym.physics.layout import I_NST

__all__ = [
    "rhs", "n_switch", "classify_state", "node_at", "jump_at", "partner", "jacobian_max_age", "derivative_after_switches", "jump_correction", "jacobian",
    "n_active_switch",
    "MODEL_PRESCRIBED", "MODEL_STATE_SIZE",
]

MODEL_PRESCRIBED = 0
MODEL_STATE_SIZE = {MODEL_PRESCRIBED: 6}
_JIT = dict(cache=True, nogil=True)


@njit(**_JIT)
def rhs(model, t, y, kin, ins, aux, dy):
    """dy/dt for ``model`` at (t, y) with the sign mode/frozen signs in ``aux``; writes ``dy``."""
    if model == MODEL_PRESCRIBED:
        rhs_prescribed(t, y, kin, ins, aux, dy)
    else:
        raise ValueError("unknown model code")


@njit(**_JIT)
def n_switch(model, ins):
    """Number of switching functions (U1 and U3 of every station of both wings)."""
    return 4 * int(ins[I_NST])


@njit(**_JIT)
def n_active_switch(model, ns, y):
    """Switching functions to watch: with zero lateral velocity the left wing mirrors the
    right exactly, so only the right wing's (the first half) are watched."""
    if y[4] == 0.0:
        return ns // 2
    return ns


@njit(**_JIT)
def classify_state(model, t, y, kin, ins, aux):
    """Write the true signs of all switching functions at (t, y) into ``aux[1:]``."""
    classify(ins, frames(kin, t), (y[3], y[4], y[5]), aux)


@njit(**_JIT)
def node_at(model, t, y, kin, ins):
    """(frames, switching basis) at (t, y): what :func:`switch_value` and :func:`jump_at` read."""
    fr = frames(kin, t)
    return fr, switch_basis(ins, fr, (y[3], y[4], y[5]))


@njit(**_JIT)
def partner(model, ins, j):
    """The switching function of the same station's other airflow component."""
    n = int(ins[I_NST])
    if (j // n) % 2 == 0:
        return j + n
    return j - n


@njit(**_JIT)
def jump_at(model, ins, node, y, j, s_old, s_new, s_other, out):
    """Jump of dy/dt at a node (see :func:`node_at`) when switching function j goes from
    s_old to s_new, its partner (the same station's other airflow component) having
    the sign s_other; writes ``out``."""
    d = jump_accel(ins, node[0], node[1], y[4] == 0.0, j, s_old, s_new, s_other)
    for i in range(out.shape[0]):
        out[i] = 0.0
    out[3] = d[0]
    out[4] = d[1]
    out[5] = d[2]


@njit(**_JIT)
def derivative_after_switches(model, y, K6, Dn, nf, A, corr, out):
    """dy/dt at the corrected end of a step with switches, without a new evaluation.

    From the end-of-step derivative K6 (old signs): add the jumps at the end node
    (new signs) and A times the velocity correction; positions' derivative is the
    corrected velocity itself. First order in the correction (~1e-5 m/s)."""
    for i in range(6):
        acc = K6[i]
        for f in range(nf):
            acc += Dn[f, 3, i]
        out[i] = acc
    for i in range(3):
        out[i] = y[3 + i]
        out[3 + i] += A[i, 0] * corr[3] + A[i, 1] * corr[4] + A[i, 2] * corr[5]


@njit(**_JIT)
def jacobian_max_age(model, kin):
    """How long a velocity Jacobian may be reused for switch corrections (s): T/32.

    It enters only the second-order terms of the corrections, and varies on the
    wingbeat's time scale."""
    return 1.0 / (32.0 * kin[1])


@njit(**_JIT)
def jacobian(model, t, y, kin, ins, aux, f0, A, tmp, dy):
    """A = d(xddot)/d(xdot) (3x3) at (t, y) with the signs in ``aux`` (forward differences
    about ``f0`` = dy/dt there). With zero lateral velocity the lateral column and row
    vanish by symmetry and are not evaluated. Returns the number of evaluations."""
    sym = y[4] == 0.0
    for c in range(3):
        if sym and c == 1:
            for r in range(3):
                A[r, c] = 0.0
            continue
        for i in range(y.shape[0]):
            tmp[i] = y[i]
        eps = 1e-7 * max(1.0, abs(y[3 + c]))
        tmp[3 + c] += eps
        rhs(model, t, tmp, kin, ins, aux, dy)
        for r in range(3):
            A[r, c] = (dy[3 + r] - f0[3 + r]) / eps
    if sym:
        A[1, 0] = 0.0
        A[1, 2] = 0.0
        return 2
    return 3


# 4-point Gauss-Legendre on [0, 1]
_GL_X = np.array([0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263])
_GL_W = np.array([0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269])
_VN = np.array([[1.0, sv, sv * sv, sv**3] for sv in (0.0, 1 / 3, 2 / 3, 1.0)])
_VNINV = np.linalg.inv(_VN)


@njit(**_JIT)
def jump_correction(model, Dn, s0, sp, h, A, out, err):
    """Add to ``out`` the state change at step fraction ``sp`` caused by a switch at ``s0``.

    ``Dn`` (4, n) holds the jump of dy/dt (new minus old signs) at the step's nodes
    s = 0, 1/3, 2/3, 1; between them it is the cubic through those values. The change
    obeys delta' = Delta(t) + A delta, delta(t*) = 0 (A = d xddot / d xdot):
    velocities take ``I1 + A I2 + A^2 I3`` with ``I_k`` the k-fold time integrals of
    Delta from the switch (Gauss-Legendre, exact for the cubic), positions
    ``I2 + A I3``. ``err`` gains a bound on what is neglected (the A^2 term and an
    |A| tau fraction of I1); the integrator holds it to the tolerance.
    """
    if sp <= s0:
        return
    L = sp - s0
    tau = L * h
    I1 = np.zeros(3)
    I2 = np.zeros(3)
    I3 = np.zeros(3)
    for g in range(4):
        s = s0 + L * _GL_X[g]
        wgt = _GL_W[g] * tau
        rem = (sp - s) * h
        b0 = _VNINV[0, 0] + s * (_VNINV[1, 0] + s * (_VNINV[2, 0] + s * _VNINV[3, 0]))
        b1 = _VNINV[0, 1] + s * (_VNINV[1, 1] + s * (_VNINV[2, 1] + s * _VNINV[3, 1]))
        b2 = _VNINV[0, 2] + s * (_VNINV[1, 2] + s * (_VNINV[2, 2] + s * _VNINV[3, 2]))
        b3 = _VNINV[0, 3] + s * (_VNINV[1, 3] + s * (_VNINV[2, 3] + s * _VNINV[3, 3]))
        for i in range(3):
            D = b0 * Dn[0, 3 + i] + b1 * Dn[1, 3 + i] + b2 * Dn[2, 3 + i] + b3 * Dn[3, 3 + i]
            I1[i] += wgt * D
            I2[i] += wgt * rem * D
            I3[i] += wgt * 0.5 * rem * rem * D
    an = 0.0
    AI3 = np.empty(3)
    for i in range(3):
        an = max(an, abs(A[i, 0]) + abs(A[i, 1]) + abs(A[i, 2]))
        AI3[i] = A[i, 0] * I3[0] + A[i, 1] * I3[1] + A[i, 2] * I3[2]
    for i in range(3):
        AI2 = A[i, 0] * I2[0] + A[i, 1] * I2[1] + A[i, 2] * I2[2]
        A2I3 = A[i, 0] * AI3[0] + A[i, 1] * AI3[1] + A[i, 2] * AI3[2]
        out[3 + i] += I1[i] + AI2 + A2I3
        out[i] += I2[i] + AI3[i]
        err[3 + i] += abs(A2I3) + 0.1 * an * tau * abs(I1[i])
