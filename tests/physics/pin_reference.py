"""An independent second opinion on the free-thorax dynamics, by Pinocchio (test-only).

The four bodies of the insect (thorax B, right wing R, left wing L, abdomen A) are built as a
Pinocchio multibody: a free-flyer root at the thorax centre of mass x, and three spherical
joints at the joint positions mu_i (thorax frame). With the three joint motions prescribed
(Q_i, W_i, W_i-dot from the gait, paper eqs 4-8) and the thorax unactuated, the floating-base
rows of the equations of motion,

    M_bb a_b + M_bj a_j + b_b(q, v) = J_b^T f_ext,

give the thorax's spatial acceleration a_b (docs/model.md, Free thorax; the x and W rows of
the paper's eq 17 with the joint torques absent from them). Each part's external wrench acts
on the part, so its moment about the joint reaches the thorax through the joint: the W row's
aerodynamic generalized force is ``sum_i mu_i x Q_i F_i + Q_i M_i`` by virtual work, where eq
16's f_a prints ``sum_i mu_i x Q_i F_i`` alone; ``thorax_row="paper"`` flies the latter (the
free-thorax check value of docs/model.md is that one's). Nothing here uses flapgym's
dynamics: only the bodies' data (masses, inertias, centres of mass, joint positions) and the
external wrenches come in, so the result checks flapgym's free model from outside.

Frames and conventions are flapgym's (paper eqs 2-3 and 16-17):

- inertial frame NED, gravity ``+g e3``; thorax attitude R (thorax -> inertial), ``dR/dt = R hat(W)``;
- part attitude Q_i relative to the thorax, ``dQ_i/dt = Q_i hat(W_i)``, W_i in the part frame;
- J_B about the thorax centre of mass (thorax frame); J_i about joint i (part frame);
  nu_i the part's centre of mass relative to its joint (part frame); the part's inertia about
  its centre of mass is ``J_i + m_i hat(nu_i)^2`` (``hat(a)^2 = a a^T - |a|^2 I``).

Pinocchio's side of the mapping, written once here:

- configuration ``q = [x (3), quat(R) (x, y, z, w), quat(Q_R), quat(Q_L), quat(Q_A)]`` (nq = 19);
- velocity ``v = [R^T xdot, W, W_R, W_L, W_A]`` (nv = 15): the free flyer's twist is in its own
  (thorax) frame, a spherical joint's velocity is the child's angular velocity relative to the
  parent, in the child (part) frame, which is flapgym's W_i;
- the base acceleration is ``a_b = d/dt (R^T xdot, W)``, so ``xddot = R (a_lin + W x R^T xdot)``
  and ``Wdot = a_ang``;
- external wrenches are ``pin.Force(linear, angular)`` in each joint's local frame, the moment
  about the joint origin: exactly the blade-element F_i (part frame) and M_i (about the wing
  root, part frame) of the paper's eqs 9-15.

Use from any test (tests/ is on sys.path, see tests/conftest.py)::

    pytest.importorskip("pinocchio")
    from physics.pin_reference import PinFreeThorax   # in tests/physics: from pin_reference import ...
    xddot, Wdot = PinFreeThorax(pack_insect(insect, options), gait.kin()).accelerations(t, xdot, R, W)

Checked in tests/physics/test_pin_reference.py (conventions, momentum balance, com at g, Newton,
the prescribed model recovered under the body-holding moment, the free-thorax check value).
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import pinocchio as pin

__all__ = [
    "PARTS",
    "THORAX_ROWS",
    "V_ABDOMEN_PITCH",
    "params_from_packed",
    "params_from_insect",
    "build_model",
    "configuration",
    "velocity",
    "pin_free_accelerations",
    "com_inertia",
    "default_initial_state",
    "PinFreeThorax",
    "pin_free_flight",
]

PARTS = ("R", "L", "A")
#: the thorax (W) row's aerodynamic generalized force (:func:`pin_free_accelerations`):
#: ``virtual-work`` includes the wings' root moments ``Q_i M_i``, ``paper`` is eq 16's f_a
#: as printed (``mu_i x Q_i F_i`` only)
THORAX_ROWS = ("virtual-work", "paper")
# joint ids in the model: 0 the universe, 1 the free flyer (thorax), then the parts
JOINT_ID = {"B": 1, "R": 2, "L": 3, "A": 4}
_NAMES = {"R": "right_wing", "L": "left_wing", "A": "abdomen"}


def params_from_packed(ins: np.ndarray) -> dict:
    """``params`` (see :func:`pin_free_accelerations`) from flapgym's packed insect ``ins``
    (the flat array the compiled kernels read, ``flapgym.physics.layout``): the very numbers
    the simulator uses, so the wing centre of mass follows the ``wing_centroid`` option it
    was packed with. Also carries ``g`` (m/s^2)."""
    from flapgym.physics import layout as L

    ins = np.asarray(ins, dtype=float)

    def v3(i):
        return ins[i : i + 3].copy()

    def m3(i):
        return ins[i : i + 9].reshape(3, 3).copy()

    return {
        "m_B": float(ins[L.I_MB]), "m_R": float(ins[L.I_MR]), "m_L": float(ins[L.I_ML]), "m_A": float(ins[L.I_MA]),
        "J_B": m3(L.I_JB), "J_R": m3(L.I_JR), "J_L": m3(L.I_JL), "J_A": m3(L.I_JA),
        "nu_R": v3(L.I_NUR), "nu_L": v3(L.I_NUL), "nu_A": v3(L.I_NUA),
        "mu_R": v3(L.I_MUR), "mu_L": v3(L.I_MUL), "mu_A": v3(L.I_MUA),
        "g": float(ins[L.I_G]),
    }


def params_from_insect(insect, wing_centroid: str = "paper") -> dict:
    """``params`` of a flapgym :class:`~flapgym.model.insect.Insect`, read from the same packed
    array the simulator flies (``pack_insect`` with ``ModelOptions(wing_centroid=...)``):
    ``"paper"`` is the paper's halved spanwise wing centroid (flapgym's default),
    ``"physical"`` the plate's own."""
    from flapgym.sim.simulate import ModelOptions, pack_insect

    return params_from_packed(pack_insect(insect, ModelOptions(wing_centroid=wing_centroid)))


def com_inertia(J_joint: np.ndarray, m: float, nu: np.ndarray) -> np.ndarray:
    """Rotational inertia about the centre of mass from the one about the joint (parallel
    axes): ``J_joint + m hat(nu)^2`` (kg m^2, part frame)."""
    S = pin.skew(np.asarray(nu, dtype=float))
    return np.asarray(J_joint, dtype=float) + m * S @ S


def build_model(params: Mapping, gravity: float = 9.81) -> pin.Model:
    """The four-body Pinocchio model: free flyer at the thorax centre of mass (joint 1), and
    spherical joints for R, L, A (joints 2, 3, 4) placed at mu_i in the thorax frame with
    identity orientation (so that the joint rotation is Q_i). Gravity ``+g e3`` (NED)."""
    model = pin.Model()
    model.gravity = pin.Motion(np.array([0.0, 0.0, gravity]), np.zeros(3))
    jb = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "thorax")
    model.appendBodyToJoint(jb, pin.Inertia(float(params["m_B"]), np.zeros(3), np.asarray(params["J_B"], float)),
                            pin.SE3.Identity())
    for p in PARTS:
        placement = pin.SE3(np.eye(3), np.asarray(params["mu_" + p], dtype=float))
        jid = model.addJoint(jb, pin.JointModelSpherical(), placement, _NAMES[p])
        assert jid == JOINT_ID[p]
        m, nu = float(params["m_" + p]), np.asarray(params["nu_" + p], dtype=float)
        model.appendBodyToJoint(jid, pin.Inertia(m, nu, com_inertia(params["J_" + p], m, nu)), pin.SE3.Identity())
    return model


def _quat(M: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a rotation matrix, Pinocchio's storage order."""
    return pin.Quaternion(np.asarray(M, dtype=float)).normalized().coeffs().copy()


def configuration(R: np.ndarray, Q: Mapping, x=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Pinocchio's q (19,) for thorax position x (inertial), attitude R and part attitudes Q."""
    return np.concatenate([np.asarray(x, dtype=float), _quat(R)] + [_quat(Q[p]) for p in PARTS])


def velocity(R: np.ndarray, W, xdot, Wrel: Mapping) -> np.ndarray:
    """Pinocchio's v (15,): the thorax twist in its own frame (R^T xdot, W), then W_R, W_L, W_A."""
    R = np.asarray(R, dtype=float)
    return np.concatenate([R.T @ np.asarray(xdot, dtype=float), np.asarray(W, dtype=float)]
                          + [np.asarray(Wrel[p], dtype=float) for p in PARTS])


_ZERO6 = np.zeros(6)


def _fext(model: pin.Model, forces: Mapping, moments: Mapping) -> pin.StdVec_Force:
    """One pin.Force (linear, angular) per joint in its local frame (none on the universe)."""
    fext = pin.StdVec_Force()
    fext.append(pin.Force(_ZERO6))
    for key in JOINT_ID:  # joints 1..4 in order
        w = np.zeros(6)
        if key in forces:
            w[:3] = forces[key]
        if key in moments:
            w[3:] = moments[key]
        fext.append(pin.Force(w))
    return fext


_UPPER = np.triu(np.ones((15, 15), dtype=bool))


#: index in Pinocchio's v of the abdomen's relative pitch rate (W_A's e2 component)
V_ABDOMEN_PITCH = 6 + 3 * PARTS.index("A") + 1


def base_acceleration(model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray, a_joints: np.ndarray,
                      fext: pin.StdVec_Force, abdomen_pitch_torque=None) -> np.ndarray:
    """The unactuated base's spatial acceleration a_b (6,) (Pinocchio's (linear, angular), base
    frame) with the joint accelerations given: the base rows of ``M a + b = tau + J^T f_ext``
    with ``tau_b = 0``. RNEA at ``a = (0, a_j)`` gives ``M_bj a_j + b_b - (J^T f)_b``; then
    ``a_b = -M_bb^{-1}`` of it.

    With ``abdomen_pitch_torque`` (N m) the abdomen's relative pitch acceleration is unknown
    too (``a_joints``' entry for it is ignored), driven by that joint torque about the
    abdomen's e2 axis: the rows of the base and of that degree of freedom are solved together,
    and the 7-vector (a_b, theta_A'') is returned."""
    free = list(range(6)) if abdomen_pitch_torque is None else list(range(6)) + [V_ABDOMEN_PITCH]
    a0 = np.concatenate([np.zeros(6), a_joints])
    a0[free] = 0.0
    rhs = -pin.rnea(model, data, q, v, a0, fext)[free]
    if abdomen_pitch_torque is not None:
        rhs[6] += float(abdomen_pitch_torque)
    M = pin.crba(model, data, q)
    M = np.where(_UPPER, M, M.T)  # crba fills the upper triangle
    return np.linalg.solve(M[np.ix_(free, free)], rhs)


def pin_free_accelerations(params, R, W, xdot, Q, Wrel, Wdot_rel, forces, moments, gravity=9.81, *,
                           x=(0.0, 0.0, 0.0), model=None, data=None, thorax_row="virtual-work",
                           abdomen_pitch_torque=None, return_state=False):
    """Floating-base accelerations of the 4-body insect (thorax B, right wing R, left wing L,
    abdomen A) with the three joint motions prescribed, by Pinocchio.

    params: dict with m_B, m_R, m_L, m_A (kg); J_B (3,3) about the thorax centre of mass, thorax
        frame; J_R, J_L, J_A (3,3) about each part's joint, in the part frame; nu_R, nu_L, nu_A (3,)
        part centre of mass in the part frame relative to its joint; mu_R, mu_L, mu_A (3,) joint
        positions in the thorax frame relative to the thorax centre of mass x
        (:func:`params_from_insect` builds it).
    R: (3,3) thorax attitude (thorax -> inertial; NED inertial frame, gravity +g e3).
    W: (3,) thorax angular velocity, thorax frame (rad/s). xdot: (3,) velocity of x, inertial (m/s).
    Q: dict part -> (3,3) attitude relative to the thorax; Wrel: part -> (3,) relative angular
        velocity in the part frame (dQ/dt = Q hat(Wrel)); Wdot_rel: part -> (3,) its time derivative.
    forces / moments: dict part -> (3,) external force on the part in the part frame (N), and its
        moment about the part's joint in the part frame (N m) (the blade-element F_R, M_R of the
        paper's eqs 9-15; zero or absent for the abdomen); the thorax may get a force and a moment
        too under key "B" (thorax frame, moment about x).
    gravity: g (m/s^2), along +e3. x: (3,) thorax position (inertial, m); the accelerations do
        not depend on it. model: a model from :func:`build_model` to reuse (its gravity is used),
        data: its ``model.createData()`` to reuse.
    thorax_row: ``"virtual-work"`` (default) applies each part's wrench to the part, so that its
        moment about the joint reaches the thorax through the joint, as virtual work says: the W
        row's aerodynamic generalized force is ``sum_i mu_i x Q_i F_i + Q_i M_i``.
        ``"paper"``: the W row as eq 16's f_a prints it, ``sum_i mu_i x Q_i F_i`` without the
        ``Q_i M_i``; done here by adding ``-sum_i Q_i M_i`` to the thorax moment (not physical:
        the angular momentum then misses those moments; see :data:`THORAX_ROWS`).
    abdomen_pitch_torque: None (the abdomen's motion prescribed), or the joint torque tau_A2
        (N m, about the abdomen's e2 axis; the passive abdomen's spring-damper, paper section
        3.2): the abdomen's relative pitch acceleration theta_A'' is then solved for (the e2
        entry of ``Wdot_rel["A"]`` is ignored, the others kept) and returned third.
    returns (xddot (3,) inertial, m/s^2; Wdot (3,) thorax frame, rad/s^2), then theta_A''
        (rad/s^2) with ``abdomen_pitch_torque``; with ``return_state=True`` also
        (model, data, q, v, a) of the solved state.
    """
    R = np.asarray(R, dtype=float)
    W = np.asarray(W, dtype=float)
    if model is None:
        model = build_model(params, gravity)
    if data is None:
        data = model.createData()
    q = configuration(R, Q, x)
    v = velocity(R, W, xdot, Wrel)
    aj = np.concatenate([np.asarray(Wdot_rel[p], dtype=float) for p in PARTS])
    if thorax_row not in THORAX_ROWS:
        raise ValueError(f"thorax_row must be one of {list(THORAX_ROWS)}, got {thorax_row!r}")
    if thorax_row == "paper":
        moments = dict(moments)
        moments["B"] = np.asarray(moments.get("B", np.zeros(3)), dtype=float) - sum(
            np.asarray(Q[p], dtype=float) @ np.asarray(moments[p], dtype=float) for p in PARTS if p in moments)
    sol = base_acceleration(model, data, q, v, aj, _fext(model, forces, moments), abdomen_pitch_torque)
    ab = sol[:6]
    v_lin = v[:3]
    xddot = R @ (ab[:3] + pin.skew(W) @ v_lin)
    Wdot = ab[3:].copy()
    out = (xddot, Wdot)
    if abdomen_pitch_torque is not None:
        aj = aj.copy()
        aj[V_ABDOMEN_PITCH - 6] = sol[6]
        out = out + (float(sol[6]),)
    if return_state:
        return out + ((model, data, q, v, np.concatenate([ab, aj])),)
    return out


# -- free flight over time: Pinocchio's accelerations, flapgym's blade elements and kinematics ---
def default_initial_state(kin) -> dict:
    """The free thorax's default initial state from the gait's thorax law (docs/model.md, Free
    thorax): x = 0, R = exp(theta_B(0) e2-hat), W = theta_B'(0) e2 (the velocity is the gait's
    v0, not in ``kin``)."""
    from flapgym.physics.kinematics import angles_of

    a = angles_of(kin, 0.0)
    return {"x": np.zeros(3), "R": pin.exp3(np.array([0.0, a[9], 0.0])), "W": np.array([0.0, a[10], 0.0])}


def _project_so3(M: np.ndarray) -> np.ndarray:
    """The rotation nearest to M (its polar factor) for M within ~1e-6 of a rotation, by two
    Newton-Schulz steps ``M (3 I - M^T M) / 2`` (each squares the distance from SO(3)): the
    integrator carries R as 9 numbers, which drift off the group by about rtol."""
    for _ in range(2):
        M = M @ (1.5 * np.eye(3) - 0.5 * (M.T @ M))
    return M


class PinFreeThorax:
    """The free thorax of one insect and gait on Pinocchio: :meth:`accelerations` at a state (t,
    xdot, R, W) with the joint motions of flapgym's gait kinematics (``frames_of(kin, t)``, paper
    eqs 2-8) and the wrenches of its blade elements (``wing_forces``, paper eqs 9-15) at that
    free state; only the multibody dynamics is Pinocchio's. :func:`pin_free_flight` integrates it.

    ins: flapgym's packed insect (``pack_insect``); kin: kinematics (``Gait.kin()``);
    thorax_row: as in :func:`pin_free_accelerations`.
    """

    def __init__(self, ins, kin, thorax_row="virtual-work"):
        from flapgym.physics.dynamics import live_aux

        self.ins = np.asarray(ins, dtype=float)
        self.kin = np.asarray(kin, dtype=float)
        self.thorax_row = thorax_row
        self.params = params_from_packed(self.ins)
        self.model = build_model(self.params, self.params["g"])
        self.data = self.model.createData()
        self._aux = live_aux(self.ins)

    def accelerations(self, t, xdot, R, W, thorax_moment=None, abdomen=None):
        """(xddot (3,) inertial m/s^2, Wdot (3,) thorax frame rad/s^2) at time t (s), thorax
        velocity xdot (3,) inertial, attitude R (3,3) thorax -> inertial (used as given: pass a
        rotation), angular velocity W (3,) thorax frame. thorax_moment: None, a (3,) moment
        (thorax frame, about x), or a callable ``(t, frames, xdot, FR, MR, FL, ML) -> (3,)``
        with ``frames`` flapgym's prescribed-frame tuple at t. abdomen: None (the gait's
        abdomen law), or (theta_A, theta_A', tau_A2) of a passive abdomen (rad, rad/s, N m):
        its attitude exp(theta_A e2-hat) and rate from the state, its pitch acceleration
        solved under the joint torque tau_A2 and returned third (rad/s^2)."""
        from flapgym.physics.dynamics import wing_forces
        from flapgym.physics.kinematics import frames_of

        R = np.asarray(R, dtype=float)
        xdot = np.asarray(xdot, dtype=float)
        fr = frames_of(self.kin, t)
        tau_A = None
        if abdomen is not None:
            thA, thA1, tau_A = (float(a) for a in abdomen)
            fr = tuple(fr[:9]) + (tuple(pin.exp3(np.array([0.0, thA, 0.0])).ravel()), (0.0, thA1, 0.0), (0.0, 0.0, 0.0))
        free = (tuple(R.ravel()), tuple(map(float, W)), (0.0, 0.0, 0.0)) + tuple(fr[3:])
        FR, MR, FL, ML = wing_forces(self.ins, free, tuple(xdot), self._aux)
        Q = {p: np.reshape(fr[3 + 3 * k], (3, 3)) for k, p in enumerate(PARTS)}
        Wrel = {p: fr[4 + 3 * k] for k, p in enumerate(PARTS)}
        Wdot_rel = {p: fr[5 + 3 * k] for k, p in enumerate(PARTS)}
        moments = {"R": MR, "L": ML}
        if callable(thorax_moment):
            moments["B"] = thorax_moment(t, fr, xdot, FR, MR, FL, ML)
        elif thorax_moment is not None:
            moments["B"] = thorax_moment
        return pin_free_accelerations(self.params, R, W, xdot, Q, Wrel, Wdot_rel, {"R": FR, "L": FL}, moments,
                                      model=self.model, data=self.data, thorax_row=self.thorax_row,
                                      abdomen_pitch_torque=tau_A)


def pin_free_flight(ins, kin, t1, *, v0, x0=(0.0, 0.0, 0.0), R0=None, W0=None, thorax_moment=None,
                    thorax_row="virtual-work", passive=False, rtol=1e-9, atol=1e-14, t_eval=None):
    """Fly the free thorax from t = 0 to t1 (s) on :class:`PinFreeThorax`'s accelerations.

    Integrated by scipy's DOP853 on y = (x, xdot, R (9, row-major), W); each right-hand side
    uses the rotation nearest to the carried R, and the returned R is projected onto SO(3).
    The lift switches are not located (adaptive steps only): at rtol 1e-8 (2.4 s of CPU per
    hover wingbeat) a wingbeat's x and xdot are good to about 2e-6 relative, at 1e-10 (22 s)
    to 1e-7.

    ins: flapgym's packed insect (``pack_insect``); kin: kinematics (``Gait.kin()``).
    v0 (3,) initial velocity, inertial (m/s); x0 (3,) m; R0 (3,3), W0 (3,) rad/s thorax frame,
        default :func:`default_initial_state`.
    thorax_moment: as in :meth:`PinFreeThorax.accelerations`; None: the thorax is unactuated.
    thorax_row: as in :func:`pin_free_accelerations`.
    passive: the abdomen's relative pitch is state too (paper section 3.2), from the gait's
        theta_A(0), theta_A'(0), under flapgym's spring-damper law in ``kin``
        (``flapgym.physics.passive.spring_torque``); ``thorax_moment`` then also gets
        (theta_A, theta_A') as keyword ``abdomen``.
    returns a dict: ``t``, ``x`` (n, 3), ``v`` (n, 3), ``R`` (n, 3, 3), ``W`` (n, 3) at t_eval
        (default: t1 only), ``theta_A``, ``theta_A_dot`` (n,) when passive, ``status``, ``nfev``.
    """
    from scipy.integrate import solve_ivp

    ref = PinFreeThorax(ins, kin, thorax_row)
    init = default_initial_state(kin)
    R0 = init["R"] if R0 is None else np.asarray(R0, dtype=float)
    W0 = init["W"] if W0 is None else np.asarray(W0, dtype=float)

    from flapgym.physics.kinematics import angles_of
    from flapgym.physics.passive import spring_torque

    def rhs(t, y):
        xdot, R, W = y[3:6], _project_so3(y[6:15].reshape(3, 3)), y[15:18]
        if not passive:
            xdd, Wdot = ref.accelerations(t, xdot, R, W, thorax_moment)
            return np.concatenate([xdot, xdd, (R @ pin.skew(W)).ravel(), Wdot])
        thA, thA1 = y[18], y[19]
        tm = thorax_moment
        if callable(thorax_moment):
            def tm(*args):
                return thorax_moment(*args, abdomen=(thA, thA1))
        xdd, Wdot, thA2 = ref.accelerations(t, xdot, R, W, tm, abdomen=(thA, thA1, spring_torque(ref.kin, thA, thA1)))
        return np.concatenate([xdot, xdd, (R @ pin.skew(W)).ravel(), Wdot, [thA1, thA2]])

    y0 = np.concatenate([np.asarray(x0, dtype=float), np.asarray(v0, dtype=float), R0.ravel(), W0])
    if passive:
        a = angles_of(kin, 0.0)
        y0 = np.concatenate([y0, [a[12], a[13]]])
    t_eval = np.array([t1]) if t_eval is None else np.asarray(t_eval, dtype=float)
    sol = solve_ivp(rhs, (0.0, t1), y0, method="DOP853", rtol=rtol, atol=atol, t_eval=t_eval)
    y = sol.y.T
    return {
        "t": sol.t, "x": y[:, :3], "v": y[:, 3:6],
        "R": np.array([_project_so3(r.reshape(3, 3)) for r in y[:, 6:15]]), "W": y[:, 15:18],
        "status": sol.status, "nfev": sol.nfev,
        **({"theta_A": y[:, 18], "theta_A_dot": y[:, 19]} if passive else {}),
    }
