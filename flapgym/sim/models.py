"""Right-hand sides the integrator knows, selected by an integer model code.

``MODEL_PRESCRIBED`` (0): 6 states (x, xdot), all attitudes prescribed (paper eq 18);
``MODEL_VARIATIONAL`` (1, 2): plus the fundamental matrix (Floquet); ``MODEL_PASSIVE`` (3):
plus the free abdomen pitch; ``MODEL_FREE`` (4): the free thorax (attitude and angular
velocity as state, integrated on SO(3); :mod:`flapgym.physics.free`); ``MODEL_FREE_PASSIVE`` (5):
the free thorax with the passive abdomen's pitch as state (:mod:`flapgym.physics.free_passive`). What differs between models are the hooks at the end of this
file (``model_rhs``, ``model_frames``, ``model_jump_accel``, ``jacobian``,
``saltation_terms``, ``sample_outputs_at``): each is a table from model code to a compiled
function, and the choice is made when a kernel is compiled for one model (the code is a
compile-time constant, ``numba.literally``), so a kernel compiles only its model's code.
A new model adds a code and its entries in these tables; the integrator does not change.

The models are *switched* systems: the blade-element lift flips direction where a
station's airflow component U1 or U3 changes sign (docs/model.md, Floquet conventions), so the right-hand side
jumps there. The integrator therefore evaluates each step with the signs frozen at
the step's start (a smooth right-hand side, on which the error estimate is valid),
finds the stations whose signs changed by the step's end, locates each switching time
and corrects the state for the jump (see :func:`flapgym.sim.integrate.dp5`). The
functions here supply the switching functions and the jumps.
"""

from __future__ import annotations

import numpy as np
from numba import literally, njit, types
from numba.extending import overload

from flapgym.physics.aero import station_force, station_force_changes, station_jacobian, wing_velocity_terms
from flapgym.physics.dynamics import classify, position_rhs, rhs_prescribed, sample_outputs_into, switch_basis
from flapgym.physics.kinematics import frames, lr_symmetric, mirrored_wings
from flapgym.physics.passive import passive_frames, passive_jump, rhs_passive, sample_outputs_passive
from flapgym.physics.free import fold, free_frames, free_jump_map, rhs_free, sample_outputs_free, symmetric
from flapgym.physics.free_passive import (
    free_passive_frames, free_passive_jump_map, rhs_free_passive, sample_outputs_free_passive,
)
from flapgym.physics.layout import (
    I_BODYRATE, I_M, I_MUL, I_MUR, I_NST, I_RHO, I_ST,
)
from flapgym.physics.so3 import add, cross, mm, mtv, mv

__all__ = [
    "rhs", "n_switch", "classify_state", "node_at", "jumps", "partner", "jacobian_max_age", "derivative_after_switches", "jump_correction", "jacobian",
    "n_active_switch", "velocity_jacobian", "station_jacobian", "saltation_terms", "saltation_apply", "switch_saltation", "end_saltation",
    "is_variational", "MODEL_FREE", "MODEL_FREE_PASSIVE", "N_VEL_MAX", "is_free", "model_accept", "model_dense", "jump_map", "jump_combine", "model_rhs", "model_frames", "model_jump_accel", "sample_outputs_at", "MODEL_PASSIVE", "n_vel", "vel_index", "pos_index", "MODEL_PRESCRIBED", "MODEL_VARIATIONAL", "MODEL_VARIATIONAL_PLAIN", "MODEL_STATE_SIZE",
]

MODEL_PRESCRIBED = 0
#: 6 + 36 states: (x, xdot) and the fundamental matrix Psi (6x6, row-major) of the
#: linearised position dynamics (paper eqs 22-25), dPsi/dt = [[0, I], [0, A(t)]] Psi with
#: A = d xddot / d xdot from the analytic blade-element linearisation (eq 24).
MODEL_VARIATIONAL = 1
#: The same variational equation without the saltation at the switches (the "plain"
#: variational equation; kept to show what the saltation is worth, not for use).
MODEL_VARIATIONAL_PLAIN = 2
#: 8 states: (x, xdot, theta_A, theta_A'), the abdomen pitch free under a spring-damper
#: (``flapgym.physics.passive``); wings and body prescribed.
MODEL_PASSIVE = 3
#: 21 states: (x, xdot, R (9), W, theta), the thorax free (``flapgym.physics.free``: layout
#: there; theta the integrator's chart coordinate, folded into R after every step)
MODEL_FREE = 4
#: 23 states: the free thorax's 21, then theta_A, theta_A' (the abdomen's relative pitch free
#: under the spring-damper in ``kin``; :mod:`flapgym.physics.free_passive`)
MODEL_FREE_PASSIVE = 5
MODEL_STATE_SIZE = {MODEL_PRESCRIBED: 6, MODEL_VARIATIONAL: 42, MODEL_VARIATIONAL_PLAIN: 42, MODEL_PASSIVE: 8,
                    MODEL_FREE: 21, MODEL_FREE_PASSIVE: 23}
#: the most velocity-like states of any model (:func:`n_vel`): the integrator's work arrays
N_VEL_MAX = 7
_JIT = dict(cache=True, nogil=True, error_model="numpy")


def _by_model(name, nargs, table, default=None, pass_model=False):
    """A compiled function ``name(model, a0, ..., a{nargs-1})`` that calls
    ``table[model](a0, ...)`` (``default`` for codes not in the table), the choice made
    when the caller is compiled: ``model`` must be a compile-time constant (the entry
    kernels take it with ``numba.literally``), so a kernel compiled for one model
    contains, and compiles, only that model's code. ``pass_model`` passes ``model`` on
    as the first argument. (Generated with explicit arguments: numba's overloads need the
    typing and implementation signatures equal, and do not bind ``fn(model, *args)``.)"""
    names = ", ".join(f"a{i}" for i in range(nargs))
    ns = {"literally": literally, "NotImplementedError": NotImplementedError}
    exec(f"def {name}(model, {names}):\n    raise NotImplementedError({name!r})\n", ns)
    stub = ns[name]
    stub.__module__ = __name__
    ns["stub"] = stub
    exec(f"def force(model, {names}):\n    return stub(literally(model), {names})\n", ns)
    force = ns["force"]
    impls = {}

    def select(model, *args):
        if not isinstance(model, types.IntegerLiteral):
            return force  # the caller recompiles with its model argument literal
        fn = table.get(model.literal_value, default)
        if fn is None:
            raise ValueError(f"{name}: unknown model code {model.literal_value}")
        if fn not in impls:
            call = f"fn(model, {names})" if pass_model else f"fn({names})"
            d = {"fn": fn}
            exec(f"def impl(model, {names}):\n    return {call}\n", d)
            impls[fn] = d["impl"]
        return impls[fn]

    ns["select"] = select
    exec(f"def typing(model, {names}):\n    return select(model, {names})\n", ns)
    # inline="always": the one-line dispatch body goes into the caller, which then calls the
    # model's function directly; as a separate compiled layer, every hook call (7 right-hand
    # sides per step) paid a call with its arrays' reference counts (2-3 % of a wingbeat)
    overload(stub, prefer_literal=True, inline="always", jit_options=dict(nogil=True, error_model="numpy"))(ns["typing"])
    return stub


@njit(**_JIT)
def is_variational(model):
    """Whether ``model`` carries the fundamental matrix in states 6..41."""
    return model == MODEL_VARIATIONAL or model == MODEL_VARIATIONAL_PLAIN


@njit(**_JIT)
def is_free(model):
    """Whether ``model`` flies the free thorax (states 6..20 its attitude, rate and chart coordinate)."""
    return model == MODEL_FREE or model == MODEL_FREE_PASSIVE


@njit(**_JIT)
def n_vel(model):
    """Number of velocity-like states (their derivatives jump at a switch)."""
    if model == MODEL_FREE_PASSIVE:
        return 7
    if model == MODEL_FREE:
        return 6
    return 4 if model == MODEL_PASSIVE else 3


@njit(**_JIT)
def vel_index(model, i):
    """State index of velocity-like state i: xdot_1..3 (3, 4, 5), theta_A' (7; 22 with the free
    thorax), W_1..3 (15..17)."""
    if i < 3:
        return 3 + i
    if is_free(model):
        return 12 + i if i < 6 else 22
    return 7


@njit(**_JIT)
def pos_index(model, i):
    """State index of the position-like state whose derivative is velocity-like state i (the
    free thorax's chart coordinate theta, whose derivative is W to first order in theta)."""
    if i < 3:
        return i
    if is_free(model):
        return 15 + i if i < 6 else 21
    return 6


@njit(**_JIT)
def _lateral(model, i):
    """Whether velocity-like state i is lateral (odd under the mirror y -> -y): xdot_2, W_1, W_3."""
    return i == 1 or (is_free(model) and (i == 3 or i == 5))


def rhs(model, t, y, kin, ins, aux, dy):
    """dy/dt for ``model`` at (t, y) with the sign mode/frozen signs in ``aux``; writes ``dy``
    (from Python; compiled code calls :data:`model_rhs`). ``aux`` has room for every
    station's two signs, ``1 + 4 n`` entries (:func:`flapgym.physics.dynamics.live_aux`
    makes one for the true signs; with ``aux[0] == 0`` the sign slots are not read)."""
    need = 1 + 4 * int(ins[I_NST])
    if aux.shape[0] < need:
        raise ValueError(f"aux must have 1 + 4 x stations = {need} entries, got {aux.shape[0]}")
    _RHS_ENTRY[int(model)](t, y, kin, ins, aux, dy)


def _rhs_entry(code):
    @njit(**_JIT)
    def entry(t, y, kin, ins, aux, dy):
        model_rhs(code, t, y, kin, ins, aux, dy)
    return entry


@njit(**_JIT)
def n_switch(model, ins):
    """Number of switching functions (U1 and U3 of every station of both wings)."""
    return 4 * int(ins[I_NST])


@njit(**_JIT, inline="always")
def mirror_symmetric(model, y, kin):
    """Whether the flight from state ``y`` is mirror-symmetric (the left wing's airflow the
    right's mirror image): a left-right symmetric gait (no wing differences,
    :func:`flapgym.physics.kinematics.lr_symmetric`) and zero lateral velocity; the free
    thorax also only pitching (:func:`flapgym.physics.free.symmetric`)."""
    if not lr_symmetric(kin):
        return False
    if is_free(model):
        return symmetric(y)
    return y[4] == 0.0


@njit(**_JIT)
def n_active_switch(model, ns, y, kin):
    """Switching functions to watch: in a mirror-symmetric flight the left wing mirrors the
    right exactly, so only the right wing's (the first half) are watched."""
    if mirror_symmetric(model, y, kin):
        return ns // 2
    return ns


@njit(**_JIT)
def classify_state(model, t, y, kin, ins, aux):
    """Write the true signs of all switching functions at (t, y) into ``aux[1:]``."""
    classify(ins, model_frames(model, kin, t, y), (y[3], y[4], y[5]), aux)


@njit(**_JIT)
def node_at(model, t, y, kin, ins):
    """(frames, switching basis) at (t, y): what :func:`flapgym.physics.dynamics.switch_values` and :func:`jumps` read."""
    fr = model_frames(model, kin, t, y)
    return fr, switch_basis(ins, fr, (y[3], y[4], y[5]))


@njit(**_JIT)
def partner(model, ins, j):
    """The switching function of the same station's other airflow component."""
    n = int(ins[I_NST])
    if (j // n) % 2 == 0:
        return j + n
    return j - n


@njit(**_JIT)
def _jump_map(model, ins, fr, sym, M):
    """The jump of dy/dt per unit change of one station's force, at frames ``fr``:
    ``M[w, c]`` (n,) for a station of the right (w = 0) or left (w = 1) wing and a change
    of its force component c (0: dF1, 1: dF3, wing frame). The force enters through
    xddot (eq 18: R Q dF / m), and for the passive model through its mass matrix
    (:func:`flapgym.physics.passive.passive_jump`, linear in the force). With ``sym``
    (zero lateral velocity) a right-wing station stands for its mirror image on the left
    wing too, and M[1] is zero (the left wing's switches are not watched)."""
    R = fr[0]
    QR = fr[3]
    QL = fr[6]
    im = 1.0 / ins[I_M]
    for w in range(2):
        for c in range(2):
            for i in range(M.shape[2]):
                M[w, c, i] = 0.0
            if sym and w == 1:
                continue
            col = 2 * c
            if w == 0:
                q = (QR[col], QR[3 + col], QR[6 + col])
                if sym:
                    q = (q[0] + QL[col], q[1] + QL[3 + col], q[2] + QL[6 + col])
            else:
                q = (QL[col], QL[3 + col], QL[6 + col])
            g = mv(R, q)
            da = (g[0] * im, g[1] * im, g[2] * im)
            model_jump_accel(model, ins, fr, da, M[w, c])


@njit(**_JIT)
def jumps(model, kin, ins, nodes, ys, flips, s_old, s_new, s_other, nf, wk, M, Dn):
    """Jumps of dy/dt at the step's four nodes for the sign flips ``0..nf-1``: ``Dn[f, p]``
    (n,) at node p (``nodes[p]`` from :func:`node_at` at state ``ys[p]``) when switching
    function ``flips[f]`` goes from ``s_old[f]`` to ``s_new[f]``, the same station's other
    airflow component having the sign ``s_other[f]`` (its sign at the switching time, so
    that two switches of one station in one step compose exactly).

    Only the flipping station's force changes (its lift reverses, its alpha reflects).
    The force changes of all flips at all nodes go through one vectorised loop
    (:func:`flapgym.physics.aero.station_force_changes`); each node's frames map them to
    dy/dt once (:data:`jump_map`). ``wk`` (9, >= 4 nf) and ``M`` (4, 2, 4, n) are work arrays.
    """
    n = int(ins[I_NST])
    nst = Dn.shape[2]
    m = 4 * nf
    for p in range(4):
        jump_map(model, ins, nodes[p][0], mirror_symmetric(model, ys[p], kin), M[p])
    for f in range(nf):
        j = flips[f]
        wing = j // (2 * n)
        comp = (j // n) % 2
        k = j % n
        sign = 1.0 if wing == 0 else -1.0
        o = 4 * wing
        r = ins[I_ST + k]
        w = ins[I_ST + n + k]
        for p in range(4):
            b = nodes[p][1]
            i = p * nf + f
            wk[0, i] = b[o] + sign * r * b[o + 2]
            wk[1, i] = b[o + 1] + sign * r * b[o + 3]
            if comp == 0:
                wk[2, i] = s_new[f]
                wk[3, i] = s_other[f]
                wk[4, i] = s_old[f]
                wk[5, i] = s_other[f]
            else:
                wk[2, i] = s_other[f]
                wk[3, i] = s_new[f]
                wk[4, i] = s_other[f]
                wk[5, i] = s_old[f]
            wk[6, i] = w
    station_force_changes(ins, wk[0], wk[1], wk[2], wk[3], wk[4], wk[5], wk[6], m, wk[7], wk[8])
    for f in range(nf):
        wing = flips[f] // (2 * n)
        r = ins[I_ST + flips[f] % n]
        for p in range(4):
            d1 = wk[7, p * nf + f]
            d3 = wk[8, p * nf + f]
            jump_combine(model, M[p, wing], d1, d3, r, Dn[f, p])


@njit(**_JIT)
def derivative_after_switches(model, y, K6, Dn, nf, A, corr, out):
    """dy/dt at the corrected end of a step with switches, without a new evaluation.

    From the end-of-step derivative K6 (old signs): add the jumps at the end node
    (new signs) and A times the velocity-like correction; positions' derivative is the
    corrected velocity itself. First order in the correction (~1e-5 m/s). Returns False
    (nothing written) for models where a fresh evaluation is needed instead.

    The free thorax (``y`` folded: theta = 0, so theta' = W) also leaves out the change of
    dy/dt with the attitude's correction (the I2 of the W rows, one order of tau below the
    rate's); R's entries have zero derivative. The free thorax with the passive abdomen takes a
    fresh evaluation (its rows were not part of this measurement: docs/performance.md)."""
    if model == MODEL_PASSIVE or model == MODEL_FREE_PASSIVE or is_variational(model):
        return False
    for i in range(y.shape[0]):
        acc = K6[i]
        for f in range(nf):
            acc += Dn[f, 3, i]
        out[i] = acc
    nv = n_vel(model)
    for i in range(nv):
        iv = vel_index(model, i)
        out[pos_index(model, i)] = y[iv]
        acc = A[i, 0] * corr[vel_index(model, 0)]
        for c in range(1, nv):
            acc += A[i, c] * corr[vel_index(model, c)]
        out[iv] += acc
    return True


@njit(**_JIT)
def jacobian_max_age(model, kin):
    """How long a velocity Jacobian may be reused for switch corrections (s): T/32.

    It enters only the second-order terms of the corrections, and varies on the
    wingbeat's time scale."""
    return 1.0 / (32.0 * kin[1])


@njit(**_JIT)
def _jacobian_analytic(model, t, y, kin, ins, aux, f0, A, tmp, dy):
    """:func:`jacobian` of the variational models: the analytic A (:func:`velocity_jacobian`)."""
    Av = velocity_jacobian(ins, frames(kin, t), (y[3], y[4], y[5]), aux)
    for r in range(3):
        for c in range(3):
            A[r, c] = Av[3 * r + c]
    return 1


@njit(**_JIT)
def _jacobian_fd(model, t, y, kin, ins, aux, f0, A, tmp, dy):
    """A = d(xddot)/d(xdot) (3x3) at (t, y) with the signs in ``aux`` (forward differences
    about ``f0`` = dy/dt there). With zero lateral velocity the lateral column and row
    vanish by symmetry and are not evaluated. Returns the number of evaluations."""
    sym = mirror_symmetric(model, y, kin)
    nv = n_vel(model)
    nlat = 0
    for c in range(nv):
        if sym and _lateral(model, c):
            nlat += 1
            for r in range(nv):
                A[r, c] = 0.0
            continue
        for i in range(y.shape[0]):
            tmp[i] = y[i]
        ic = vel_index(model, c)
        eps = 1e-7 * max(1.0, abs(y[ic]))
        tmp[ic] += eps
        model_rhs(model, t, tmp, kin, ins, aux, dy)
        for r in range(nv):
            ir = vel_index(model, r)
            A[r, c] = (dy[ir] - f0[ir]) / eps
    if sym:
        for r in range(nv):
            if _lateral(model, r):
                for c in range(nv):
                    A[r, c] = 0.0
        return nv - nlat
    return nv


#: The free thorax's share of the A term ``A I2`` that a switch correction counts as error
#: (:func:`jump_correction`): A is reused for up to T/32 (:func:`jacobian_max_age`) and varies
#: on the wingbeat's time scale, by about 2 pi / 32 = 0.2 of its size in that time; 0.3 holds
#: the free flight's default accuracy where it was with the unit-mixing norm (measured on
#: 80 free wingbeats against rel-1e-10 solutions, docs/performance.md).
FREE_A_DRIFT = 0.3

# 4-point Gauss-Legendre on [0, 1]
_GL_X = np.array([0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263])
_GL_W = np.array([0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269])
_VN = np.array([[1.0, sv, sv * sv, sv**3] for sv in (0.0, 1 / 3, 2 / 3, 1.0)])
_VNINV = np.linalg.inv(_VN)


@njit(**_JIT)
def jump_correction(model, Dn, s0, sp, h, A, out, err, wk):
    """Add to ``out`` the state change at step fraction ``sp`` caused by a switch at ``s0``.

    ``Dn`` (4, n) holds the jump of dy/dt (new minus old signs) at the step's nodes
    s = 0, 1/3, 2/3, 1; between them it is the cubic through those values. The change
    obeys delta' = Delta(t) + A delta, delta(t*) = 0 (A = d xddot / d xdot):
    velocities take ``I1 + A I2 + A^2 I3`` with ``I_k`` the k-fold time integrals of
    Delta from the switch (Gauss-Legendre, exact for the cubic), positions
    ``I2 + A I3``. ``err`` gains a bound on what is neglected (the A^2 term and an
    |A| tau fraction of I1); the integrator holds it to the tolerance. ``wk`` (>= 4, 4) is
    work space (this runs ~10^3 times per wingbeat: no allocation here).

    The free thorax's A couples quantities of two units (m/s and rad/s: d Wdot / d xdot is
    about 1400 rad/(m s) on the hover gait, 50 times the velocity block), so the norm
    ``|A|`` of that fraction would mix them and charge every row with the pitch row's
    coupling. Its rows take their own coupling instead, ``sum_j |A_ij| |I1_j| tau``, at
    :data:`FREE_A_DRIFT` (same units as the row; the other models keep the norm).
    """
    if sp <= s0:
        return
    nv = n_vel(model)
    L = sp - s0
    tau = L * h
    I1 = wk[0]
    I2 = wk[1]
    I3 = wk[2]
    AI3 = wk[3]
    for i in range(nv):
        I1[i] = 0.0
        I2[i] = 0.0
        I3[i] = 0.0
    for g in range(4):
        s = s0 + L * _GL_X[g]
        wgt = _GL_W[g] * tau
        rem = (sp - s) * h
        b0 = _VNINV[0, 0] + s * (_VNINV[1, 0] + s * (_VNINV[2, 0] + s * _VNINV[3, 0]))
        b1 = _VNINV[0, 1] + s * (_VNINV[1, 1] + s * (_VNINV[2, 1] + s * _VNINV[3, 1]))
        b2 = _VNINV[0, 2] + s * (_VNINV[1, 2] + s * (_VNINV[2, 2] + s * _VNINV[3, 2]))
        b3 = _VNINV[0, 3] + s * (_VNINV[1, 3] + s * (_VNINV[2, 3] + s * _VNINV[3, 3]))
        for i in range(nv):
            iv = vel_index(model, i)
            D = b0 * Dn[0, iv] + b1 * Dn[1, iv] + b2 * Dn[2, iv] + b3 * Dn[3, iv]
            I1[i] += wgt * D
            I2[i] += wgt * rem * D
            I3[i] += wgt * 0.5 * rem * rem * D
    an = 0.0
    for i in range(nv):
        sa = abs(A[i, 0])
        acc = A[i, 0] * I3[0]
        for j in range(1, nv):
            sa += abs(A[i, j])
            acc += A[i, j] * I3[j]
        an = max(an, sa)
        AI3[i] = acc
    for i in range(nv):
        AI2 = A[i, 0] * I2[0]
        A2I3 = A[i, 0] * AI3[0]
        for j in range(1, nv):
            AI2 += A[i, j] * I2[j]
            A2I3 += A[i, j] * AI3[j]
        iv = vel_index(model, i)
        out[iv] += I1[i] + AI2 + A2I3
        out[pos_index(model, i)] += I2[i] + AI3[i]
        if model == MODEL_FREE:
            cpl = 0.0
            for j in range(nv):
                cpl += abs(A[i, j]) * abs(I1[j])
            err[iv] += abs(A2I3) + FREE_A_DRIFT * tau * cpl
        else:
            err[iv] += abs(A2I3) + 0.1 * an * tau * abs(I1[i])


# ---- variational model (MODEL_VARIATIONAL) -------------------------------------------
# The linearisation of eq 18 in the velocity (eqs 22-24). Only the aerodynamic force
# depends on xdot: station k of a wing sees U = (U1, U3) with dU/dxdot = rows 1 and 3 of
# (R Q)^T, so d xddot / d xdot = 1/m sum_wings (R Q) E G E^T (R Q)^T, where G is the
# sum over stations of the 2x2 derivative of the station force (dF1, dF3) with respect
# to (U1, U3) at frozen signs, and E embeds (1, 3) components in R^3.


@njit(**_JIT)
def _wing_G(ins, a1, a3, b1, b3, sign, aux, off):
    """Sum over the stations of one wing of :func:`station_jacobian` (signs as in wing_force)."""
    n = int(ins[I_NST])
    live = aux[0] == 0.0
    G11 = 0.0
    G13 = 0.0
    G31 = 0.0
    G33 = 0.0
    for k in range(n):
        r = ins[I_ST + k]
        U1 = a1 + sign * r * b1
        U3 = a3 + sign * r * b3
        if live:
            s1 = 1.0 if U1 > 0.0 else (-1.0 if U1 < 0.0 else 0.0)
            s3 = 1.0 if U3 > 0.0 else (-1.0 if U3 < 0.0 else 0.0)
        else:
            s1 = aux[1 + off + k]
            s3 = aux[1 + off + n + k]
        g11, g13, g31, g33 = station_jacobian(ins, U1, U3, s1, s3, ins[I_ST + n + k])
        G11 += g11
        G13 += g13
        G31 += g31
        G33 += g33
    return G11, G13, G31, G33


@njit(**_JIT)
def _add_wing_block(A, RQ, G11, G13, G31, G33, im):
    """A += im * (R Q) E G E^T (R Q)^T (9-tuples): c0, c2 the first and third columns of R Q."""
    c0 = (RQ[0], RQ[3], RQ[6])
    c2 = (RQ[2], RQ[5], RQ[8])
    out = (
        A[0] + im * (G11 * c0[0] * c0[0] + G13 * c0[0] * c2[0] + G31 * c2[0] * c0[0] + G33 * c2[0] * c2[0]),
        A[1] + im * (G11 * c0[0] * c0[1] + G13 * c0[0] * c2[1] + G31 * c2[0] * c0[1] + G33 * c2[0] * c2[1]),
        A[2] + im * (G11 * c0[0] * c0[2] + G13 * c0[0] * c2[2] + G31 * c2[0] * c0[2] + G33 * c2[0] * c2[2]),
        A[3] + im * (G11 * c0[1] * c0[0] + G13 * c0[1] * c2[0] + G31 * c2[1] * c0[0] + G33 * c2[1] * c2[0]),
        A[4] + im * (G11 * c0[1] * c0[1] + G13 * c0[1] * c2[1] + G31 * c2[1] * c0[1] + G33 * c2[1] * c2[1]),
        A[5] + im * (G11 * c0[1] * c0[2] + G13 * c0[1] * c2[2] + G31 * c2[1] * c0[2] + G33 * c2[1] * c2[2]),
        A[6] + im * (G11 * c0[2] * c0[0] + G13 * c0[2] * c2[0] + G31 * c2[2] * c0[0] + G33 * c2[2] * c2[0]),
        A[7] + im * (G11 * c0[2] * c0[1] + G13 * c0[2] * c2[1] + G31 * c2[2] * c0[1] + G33 * c2[2] * c2[1]),
        A[8] + im * (G11 * c0[2] * c0[2] + G13 * c0[2] * c2[2] + G31 * c2[2] * c0[2] + G33 * c2[2] * c2[2]),
    )
    return out


@njit(**_JIT)
def velocity_jacobian(ins, fr, v, aux):
    """A = d xddot / d xdot (9-tuple, row-major, 1/s) at frames ``fr`` and velocity ``v``
    with the signs selected by ``aux`` (true or frozen, as in ``wing_forces``).

    With zero lateral velocity and mirror-image wings (a symmetric gait) the left wing's
    stations see the right wing's airflow (mirror symmetry), so the right wing's G serves
    both; their (R Q) differ, so the lateral row and column are not lost.
    """
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    n = int(ins[I_NST])
    im = 1.0 / ins[I_M]
    muR = (ins[I_MUR], ins[I_MUR + 1], ins[I_MUR + 2])
    muL = (ins[I_MUL], ins[I_MUL + 1], ins[I_MUL + 2])
    a1, a3, b1, b3 = wing_velocity_terms(ins, R, W, QR, WR, muR, v)
    G11, G13, G31, G33 = _wing_G(ins, a1, a3, b1, b3, 1.0, aux, 0)
    A = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    A = _add_wing_block(A, mm(R, QR), G11, G13, G31, G33, im)
    if v[1] != 0.0 or not mirrored_wings(fr):
        c1, c3, d1, d3 = wing_velocity_terms(ins, R, W, QL, WL, muL, v)
        G11, G13, G31, G33 = _wing_G(ins, c1, c3, d1, d3, -1.0, aux, 2 * n)
    A = _add_wing_block(A, mm(R, QL), G11, G13, G31, G33, im)
    return A


@njit(**_JIT)
def rhs_variational(t, y, kin, ins, aux, dy):
    """(x, xdot) as :func:`rhs_prescribed`, plus dPsi/dt = [[0, I], [0, A]] Psi."""
    fr = frames(kin, t)
    position_rhs(ins, fr, y, aux, dy)
    A = velocity_jacobian(ins, fr, (y[3], y[4], y[5]), aux)
    for c in range(6):
        p3 = y[6 + 18 + c]
        p4 = y[6 + 24 + c]
        p5 = y[6 + 30 + c]
        dy[6 + c] = p3
        dy[6 + 6 + c] = p4
        dy[6 + 12 + c] = p5
        dy[6 + 18 + c] = A[0] * p3 + A[1] * p4 + A[2] * p5
        dy[6 + 24 + c] = A[3] * p3 + A[4] * p4 + A[5] * p5
        dy[6 + 30 + c] = A[6] * p3 + A[7] * p4 + A[8] * p5


@njit(**_JIT, inline="always")
def _no_saltation(model, kin, ins, ts, ys, acc, j, s_old, s_new, s_other, sym, Z, dA):
    """:func:`saltation_terms` of the models without saltation: Z = 0, dA = 0."""
    for r in range(3):
        for c in range(6):
            Z[r, c] = 0.0
        for c in range(3):
            dA[r, c] = 0.0


@njit(**_JIT)
def _saltation_terms(model, kin, ins, ts, ys, acc, j, s_old, s_new, s_other, sym, Z, dA):
    """The effect of switch ``j`` (at time ``ts``) on the variations.

    At a switch the state is continuous but xddot jumps by Delta a, so a perturbation
    that moves the switching time moves the trajectory: the fundamental matrix jumps by
    the saltation ``Psi+ = (I + [0; Delta a] n^T / gdot) Psi-``, n = d g / d(x, xdot) the
    switching function's gradient (g = U1 or U3 of one station, which depends on xdot
    only: n = (0, (R Q) e1 or (R Q) e3)) and gdot its exact time derivative along the
    incoming trajectory (xddot = ``acc`` there). The Jacobian A also changes there by dA
    (the station's G at the new minus the old signs).

    ``ys`` is the state (42) at the switch time ``ts``. Writes ``Z`` (3, 6) = Delta a n^T Psi_v / gdot
    (the jump of the velocity rows of Psi) and ``dA`` (3, 3). With ``sym`` (zero lateral
    velocity) a right-wing switch stands for its mirror-image left-wing switch too.
    """
    for r in range(3):
        for c in range(6):
            Z[r, c] = 0.0
        for c in range(3):
            dA[r, c] = 0.0
    n = int(ins[I_NST])
    wing = j // (2 * n)
    comp = (j // n) % 2
    k = j % n
    if sym and wing == 1:
        return
    fr = frames(kin, ts)
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = fr
    v = (ys[3], ys[4], ys[5])
    if wing == 0:
        mu = (ins[I_MUR], ins[I_MUR + 1], ins[I_MUR + 2])
        Q, Wi, Wdi = QR, WR, WdR
        sign = 1.0
    else:
        mu = (ins[I_MUL], ins[I_MUL + 1], ins[I_MUL + 2])
        Q, Wi, Wdi = QL, WL, WdL
        sign = -1.0
    a1, a3, b1, b3 = wing_velocity_terms(ins, R, W, Q, Wi, mu, v)
    # gdot: exact time derivative of U = Q^T (R^T v + W x mu) + sign r (om x e2) along the
    # incoming trajectory (vdot = ``acc``), dR/dt = R hat(W), dQ/dt = Q hat(Wi)
    Rv = mtv(R, v)
    sb = add(Rv, cross(W, mu))
    dsb = add(add(cross(Rv, W), mtv(R, acc)), cross(Wd, mu))
    qa = mtv(Q, sb)
    da = add(cross(qa, Wi), mtv(Q, dsb))
    if ins[I_BODYRATE] == 0:
        dom = add(add(mv(Q, cross(Wi, W)), mv(Q, Wd)), Wdi)
    else:
        dom = add(add(cross(mtv(Q, W), Wi), mtv(Q, Wd)), Wdi)
    r = ins[I_ST + k]
    if comp == 0:
        gdot = da[0] - sign * r * dom[2]
    else:
        gdot = da[2] + sign * r * dom[0]
    umax = abs(a1) + abs(a3) + r * (abs(b1) + abs(b3))
    if not abs(gdot) > 1e-9 * umax * kin[1]:
        return
    w = ins[I_ST + n + k]
    im = 1.0 / ins[I_M]
    U1 = a1 + sign * r * b1
    U3 = a3 + sign * r * b3
    if comp == 0:
        f1a, f3a = station_force(ins, U1, U3, s_new, s_other, w)
        f1b, f3b = station_force(ins, U1, U3, s_old, s_other, w)
        ga = station_jacobian(ins, U1, U3, s_new, s_other, w)
        gb = station_jacobian(ins, U1, U3, s_old, s_other, w)
    else:
        f1a, f3a = station_force(ins, U1, U3, s_other, s_new, w)
        f1b, f3b = station_force(ins, U1, U3, s_other, s_old, w)
        ga = station_jacobian(ins, U1, U3, s_other, s_new, w)
        gb = station_jacobian(ins, U1, U3, s_other, s_old, w)
    dF = (f1a - f1b, 0.0, f3a - f3b)
    nw = 2 if sym else 1
    dAt = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for iw in range(nw):
        if (wing == 0 and iw == 0):
            RQ = mm(R, QR)
        else:
            RQ = mm(R, QL)
        da = mv(RQ, dF)
        col = 2 * comp
        ng = (RQ[col], RQ[3 + col], RQ[6 + col])
        for c in range(6):
            npsi = ng[0] * ys[6 + 18 + c] + ng[1] * ys[6 + 24 + c] + ng[2] * ys[6 + 30 + c]
            for q in range(3):
                Z[q, c] += im * da[q] * npsi / gdot
        dAt = _add_wing_block(dAt, RQ, ga[0] - gb[0], ga[1] - gb[1], ga[2] - gb[2], ga[3] - gb[3], im)
    for q in range(3):
        for c in range(3):
            dA[q, c] = dAt[3 * q + c]


@njit(**_JIT)
def saltation_apply(model, Z, dA, A, tau, yp, out):
    """Add to ``out[6:]`` the change of Psi, a time ``tau`` after a switch, caused by it.

    The computed Psi followed the old signs; the true one jumped by Z (velocity rows)
    and then followed A + dA. To first order in tau: velocity rows
    ``Z + tau (A Z + dA Psi_v)``, position rows ``tau Z + tau^2/2 dA Psi_v``, with
    ``Psi_v`` the velocity rows of ``yp`` (the state at the evaluation point).
    """
    if not is_variational(model) or tau < 0.0:
        return
    for c in range(6):
        for q in range(3):
            dAP = dA[q, 0] * yp[6 + 18 + c] + dA[q, 1] * yp[6 + 24 + c] + dA[q, 2] * yp[6 + 30 + c]
            AZ = A[q, 0] * Z[0, c] + A[q, 1] * Z[1, c] + A[q, 2] * Z[2, c]
            out[6 + 18 + 6 * q + c] += Z[q, c] + tau * (AZ + dAP)
            out[6 + 6 * q + c] += tau * Z[q, c] + 0.5 * tau * tau * dAP


@njit(**_JIT)
def switch_saltation(model, kin, ins, ts, ys, acc, j, s_old, s_new, s_other, sym, Z, dA, A, tau, yp, out):
    """The variational model's effect of a located switch ``j`` at time ``ts`` (state ``ys``,
    acceleration ``acc`` there): its saltation terms Z, dA (:func:`saltation_terms`) and
    their change of Psi a time ``tau`` later added to ``out`` (:func:`saltation_apply`)."""
    saltation_terms(model, kin, ins, ts, ys, acc, j, s_old, s_new, s_other, sym, Z, dA)
    saltation_apply(model, Z, dA, A, tau, yp, out)


@njit(**_JIT)
def end_saltation(model, kin, ins, t, y, K6, nq, aux, aux_chk, Z, dA, A):
    """The variational model's effect of the sign changes found at the end of a step
    without a located crossing (``aux`` the integrated signs, ``aux_chk`` the true ones
    at (t, y)): each one's saltation applied to ``y`` at once."""
    acc = (K6[3], K6[4], K6[5])
    for q in range(nq):
        if aux_chk[1 + q] != aux[1 + q] and aux[1 + q] != 0.0 and aux_chk[1 + q] != 0.0:
            qp = partner(model, ins, q)
            saltation_terms(model, kin, ins, t, y, acc, q, aux[1 + q], aux_chk[1 + q],
                            aux_chk[1 + qp], mirror_symmetric(model, y, kin), Z, dA)
            saltation_apply(model, Z, dA, A, 0.0, y, y)


# ---- the model hooks: one implementation per model, chosen at compile time ------------


# inlined, as the samplers below: one-line hooks the integrator calls at every stage of
# every step (frames) or at every sign change (the others); as compiled layers of their
# own each call paid a call with its arrays' reference counts and a copy of the 12
# returned frames
@njit(**_JIT, inline="always")
def _frames_plain(kin, t, y):
    return frames(kin, t)


@njit(**_JIT, inline="always")
def _frames_passive(kin, t, y):
    return passive_frames(kin, t, y[6], y[7])


@njit(**_JIT, inline="always")
def _frames_free(kin, t, y):
    return free_frames(kin, t, y)


@njit(**_JIT, inline="always")
def _frames_free_passive(kin, t, y):
    return free_passive_frames(kin, t, y)


@njit(**_JIT, inline="always")
def _jump_accel_plain(ins, fr, da, row):
    row[3] = da[0]
    row[4] = da[1]
    row[5] = da[2]


@njit(**_JIT)
def _jump_accel_passive(ins, fr, da, row):
    dx, dth = passive_jump(ins, fr, da)
    row[3] = dx[0]
    row[4] = dx[1]
    row[5] = dx[2]
    row[7] = dth


# inlined: the objective calls them at every grid point (1001 per wingbeat), and as compiled
# layers of their own (a call with four arrays' reference counts each) they made the
# objective path 4-8 % slower than before the per-model hooks (bench_inprocess.py)
@njit(**_JIT, inline="always")
def _sample_plain(t, x, v, y, kin, ins, aux, out):
    sample_outputs_into(t, x, v, kin, ins, aux, out)


@njit(**_JIT, inline="always")
def _sample_free(t, x, v, y, kin, ins, aux, out):
    sample_outputs_free(t, x, v, y, kin, ins, aux, out)


@njit(**_JIT, inline="always")
def _sample_free_passive(t, x, v, y, kin, ins, aux, out):
    sample_outputs_free_passive(t, x, v, y, kin, ins, aux, out)


@njit(**_JIT, inline="always")
def _combine_plain(Mw, d1, d3, r, row):
    for i in range(row.shape[0]):
        row[i] = Mw[0, i] * d1 + Mw[1, i] * d3


@njit(**_JIT, inline="always")
def _combine_free(Mw, d1, d3, r, row):
    for i in range(row.shape[0]):
        row[i] = Mw[0, i] * d1 + Mw[1, i] * d3 + r * (Mw[2, i] * d1 + Mw[3, i] * d3)


@njit(**_JIT, inline="always")
def _no_accept(y, k0):
    pass


@njit(**_JIT, inline="always")
def _no_dense(y):
    pass


@njit(**_JIT, inline="always")
def _accept_free(y, k0):
    fold(y)
    for i in range(3):
        k0[18 + i] = y[15 + i]  # theta' = dexp^-1_0(W) = W


@njit(**_JIT, inline="always")
def _dense_free(y):
    fold(y)


@njit(**_JIT, inline="always")
def _sample_passive(t, x, v, y, kin, ins, aux, out):
    sample_outputs_passive(t, x, v, y[6], y[7], kin, ins, aux, out)


#: dy/dt of ``model`` (``model_rhs(model, t, y, kin, ins, aux, dy)``).
model_rhs = _by_model("model_rhs", 6, {
    MODEL_PRESCRIBED: rhs_prescribed, MODEL_VARIATIONAL: rhs_variational,
    MODEL_VARIATIONAL_PLAIN: rhs_variational, MODEL_PASSIVE: rhs_passive, MODEL_FREE: rhs_free,
    MODEL_FREE_PASSIVE: rhs_free_passive,
})
#: The frames (attitudes and rates) at (t, y): the passive model takes the abdomen's from the state.
model_frames = _by_model("model_frames", 3, {MODEL_PASSIVE: _frames_passive, MODEL_FREE: _frames_free,
                                             MODEL_FREE_PASSIVE: _frames_free_passive},
                         default=_frames_plain)
#: Write the jump of the velocity-like derivatives for a jump ``da`` of the aerodynamic
#: acceleration into ``row`` (n,) (the passive model through its mass matrix).
model_jump_accel = _by_model("model_jump_accel", 4, {MODEL_PASSIVE: _jump_accel_passive}, default=_jump_accel_plain)
#: The sampled outputs at one grid point ``y`` (the passive model's abdomen from the state;
#: ``aux`` the true-sign aux of :func:`flapgym.physics.dynamics.live_aux`).
sample_outputs_at = _by_model("sample_outputs_at", 8, {MODEL_PASSIVE: _sample_passive, MODEL_FREE: _sample_free,
                                                       MODEL_FREE_PASSIVE: _sample_free_passive},
                              default=_sample_plain)
#: The jump map of :func:`jumps` at one node (``jump_map(model, ins, fr, sym, M)``, M (2, 4, n)):
#: the free thorax's station forces also move its W row through their root moments.
jump_map = _by_model("jump_map", 4, {MODEL_FREE: free_jump_map, MODEL_FREE_PASSIVE: free_passive_jump_map},
                     default=_jump_map, pass_model=True)
#: One jump row from the map: ``jump_combine(model, M[wing], d1, d3, r, row)`` (r the station radius).
jump_combine = _by_model("jump_combine", 5, {MODEL_FREE: _combine_free, MODEL_FREE_PASSIVE: _combine_free},
                         default=_combine_plain)
#: After an accepted step, in place on the new state ``y`` and its derivative ``k0`` (the free
#: thorax folds its chart coordinate into R: the attitude stays on SO(3)); nothing for the others.
model_accept = _by_model("model_accept", 2, {MODEL_FREE: _accept_free, MODEL_FREE_PASSIVE: _accept_free},
                         default=_no_accept)
#: On a dense-output row in place (the free thorax folds its chart coordinate into R).
model_dense = _by_model("model_dense", 1, {MODEL_FREE: _dense_free, MODEL_FREE_PASSIVE: _dense_free},
                        default=_no_dense)
jacobian = _by_model("jacobian", 9, {
    MODEL_VARIATIONAL: _jacobian_analytic, MODEL_VARIATIONAL_PLAIN: _jacobian_analytic,
}, default=_jacobian_fd, pass_model=True)
jacobian.__doc__ = _jacobian_fd.__doc__ + "\n    The variational models have the analytic A (:func:`velocity_jacobian`)."
saltation_terms = _by_model("saltation_terms", 12, {MODEL_VARIATIONAL: _saltation_terms}, default=_no_saltation, pass_model=True)
saltation_terms.__doc__ = _saltation_terms.__doc__

#: compiled entries with the model code fixed (a Python call of a kernel that takes the
#: code as a compile-time constant would go through numba's slow dispatch every time)
_RHS_ENTRY = {code: _rhs_entry(code) for code in MODEL_STATE_SIZE}
