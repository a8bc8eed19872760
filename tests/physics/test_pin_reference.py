"""The Pinocchio reference of the free-thorax dynamics (``pin_reference``) checked on its own:
frame and inertia conventions, momentum balance (conservation with the forces off), the
centre of mass falling at g, Newton's law, agreement with flapgym's prescribed model (eq 18)
and passive abdomen when the thorax is held on its prescribed motion by the moment the
prescribed run implies, and the free-thorax check value (docs/model.md, Free thorax)."""

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

from pin_reference import (  # noqa: E402
    PARTS, JOINT_ID, PinFreeThorax, build_model, com_inertia, configuration, params_from_insect, pin_free_accelerations, velocity,
)

import flapgym  # noqa: E402
from flapgym.physics import layout as L  # noqa: E402
from flapgym.physics.dynamics import sample_outputs  # noqa: E402
from flapgym.physics.kinematics import frames_of  # noqa: E402
from flapgym.sim.simulate import ModelOptions, pack_insect  # noqa: E402

G = 9.81
E3 = np.array([0.0, 0.0, 1.0])


@pytest.fixture(scope="module")
def params(monarch):
    return params_from_insect(monarch)


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def _random_state(rng, loaded=True):
    """A random state of the four bodies at flapping scale, and random wrenches (or none)."""
    def rot():
        return pin.exp3(rng.normal(0.0, 1.5, 3))

    st = dict(
        x=rng.normal(0.0, 0.05, 3), R=rot(), W=rng.normal(0.0, 20.0, 3), xdot=rng.normal(0.0, 1.0, 3),
        Q={p: rot() for p in PARTS}, Wrel={p: rng.normal(0.0, 100.0, 3) for p in PARTS},
        Wdot_rel={p: rng.normal(0.0, 1e4, 3) for p in PARTS},
    )
    keys = ("R", "L", "B") if loaded else ()
    st["forces"] = {k: rng.normal(0.0, 1e-4, 3) for k in keys}
    st["moments"] = {k: rng.normal(0.0, 3e-6, 3) for k in keys + (("A",) if loaded else ())}
    return st


def _solve(params, st, gravity):
    return pin_free_accelerations(params, st["R"], st["W"], st["xdot"], st["Q"], st["Wrel"], st["Wdot_rel"],
                                  st["forces"], st["moments"], gravity, x=st["x"])


# -- momenta of the four bodies, written from the kinetic energy (docs/model.md, Dynamics),
#    independent of Pinocchio ---------------------------------------------------------------
def _bodies(params, x, R, xdot, W, Q, Wrel):
    """Per body: (mass, com position, com velocity, attitude, angular velocity (body frame),
    inertia about the com (body frame)), all inertial except the last two."""
    out = [(params["m_B"], x, xdot, R, W, np.asarray(params["J_B"]))]
    for p in PARTS:
        m, mu, nu = params["m_" + p], params["mu_" + p], params["nu_" + p]
        pp = mu + Q[p] @ nu
        c = x + R @ pp
        v = xdot + R @ (np.cross(W, pp) + Q[p] @ np.cross(Wrel[p], nu))
        out.append((m, c, v, R @ Q[p], Q[p].T @ W + Wrel[p], com_inertia(params["J_" + p], m, nu)))
    return out


def _momenta(params, x, R, xdot, W, Q, Wrel):
    """(2, 3, 4) array: linear momentum, then angular momentum about the inertial origin (first
    axis), inertial components (second), per body B, R, L, A (last)."""
    P = []
    for m, c, v, Rk, w, Jc in _bodies(params, x, R, xdot, W, Q, Wrel):
        P.append([m * v, m * np.cross(c, v) + Rk @ (Jc @ w)])
    return np.moveaxis(np.array(P), 0, -1)


def _momentum_rate_fd(params, st, xdd, Wd, h):
    """d/dt of :func:`_momenta` along the motion with the given accelerations, by central
    differences with one Richardson step (error O(h^4)). The state at t + s is the motion's
    second-order expansion (for attitudes R exp(s W + s^2/2 Wdot), the Magnus expansion);
    its O(s^3) error is odd in s and cancels in the central difference to O(h^2)."""
    def at(s):
        Q = {p: st["Q"][p] @ pin.exp3(s * st["Wrel"][p] + 0.5 * s * s * st["Wdot_rel"][p]) for p in PARTS}
        Wrel = {p: st["Wrel"][p] + s * st["Wdot_rel"][p] for p in PARTS}
        return _momenta(params, st["x"] + s * st["xdot"] + 0.5 * s * s * xdd, st["R"] @ pin.exp3(s * st["W"] + 0.5 * s * s * Wd),
                        st["xdot"] + s * xdd, st["W"] + s * Wd, Q, Wrel)

    def D(k):
        return (at(k) - at(-k)) / (2 * k)

    return (4 * D(h / 2) - D(h)) / 3


def _external_wrench(params, st, gravity):
    """Total external force and its moment about the inertial origin (inertial frame)."""
    x, R = st["x"], st["R"]
    F = np.zeros(3)
    T = np.zeros(3)
    for m, c, *_ in _bodies(params, x, R, st["xdot"], st["W"], st["Q"], st["Wrel"]):
        F += m * gravity * E3
        T += np.cross(c, m * gravity * E3)
    zero = np.zeros(3)
    for key in ("B",) + PARTS:
        RQ = R if key == "B" else R @ st["Q"][key]
        o = x if key == "B" else x + R @ params["mu_" + key]
        f = RQ @ st["forces"].get(key, zero)
        F += f
        T += np.cross(o, f) + RQ @ st["moments"].get(key, zero)
    return F, T


def test_inertia_and_frame_conventions(params):
    """pin's body inertia about each joint origin is J_i (so J_i + m hat(nu)^2 is the com's,
    parallel axes in SPEC's sign); q and v place each part at x + R mu_i with attitude R Q_i,
    and its angular velocity is Q_i^T W + W_i (part frame); integrating v over dt moves a
    part's attitude by Q exp(dt hat(W_i)) (quaternion order x, y, z, w)."""
    model = build_model(params)
    data = model.createData()
    for p in PARTS:
        Y = model.inertias[JOINT_ID[p]]
        assert np.allclose(Y.lever, params["nu_" + p], rtol=0, atol=1e-15)
        about_joint = Y.matrix()[3:, 3:]
        assert _rel(about_joint, params["J_" + p]) < 1e-12
    assert _rel(model.inertias[1].inertia, params["J_B"]) < 1e-15
    assert model.inertias[1].mass == params["m_B"]

    st = _random_state(np.random.default_rng(7))
    q = configuration(st["R"], st["Q"], st["x"])
    v = velocity(st["R"], st["W"], st["xdot"], st["Wrel"])
    pin.forwardKinematics(model, data, q, v)
    assert np.allclose(data.oMi[1].rotation, st["R"], atol=1e-14)
    assert np.allclose(data.oMi[1].translation, st["x"], atol=1e-15)
    assert np.allclose(data.oMi[1].rotation @ data.v[1].linear, st["xdot"], atol=1e-14)
    for p in PARTS:
        M = data.oMi[JOINT_ID[p]]
        assert np.allclose(M.rotation, st["R"] @ st["Q"][p], atol=1e-14)
        assert np.allclose(M.translation, st["x"] + st["R"] @ params["mu_" + p], atol=1e-15)
        assert _rel(data.v[JOINT_ID[p]].angular, st["Q"][p].T @ st["W"] + st["Wrel"][p]) < 1e-14
    dt = 1e-3
    q1 = pin.integrate(model, q, v * dt)
    pin.forwardKinematics(model, data, q1)
    for p in PARTS:
        Qp = data.oMi[1].rotation.T @ data.oMi[JOINT_ID[p]].rotation
        assert np.allclose(Qp, st["Q"][p] @ pin.exp3(dt * st["Wrel"][p]), atol=1e-13)


@pytest.mark.parametrize("loaded", [False, True], ids=["conservation", "with-wrenches"])
def test_momentum_balance(params, loaded):
    """With forces and gravity off, pin's accelerations conserve the four bodies' total linear
    momentum and their angular momentum about the inertial origin (to 1e-10 of the largest
    single body's rate); with random wrenches and gravity, dP/dt and dL_O/dt equal the total
    external force and its moment about the origin. Momenta from the kinetic energy, not pin."""
    rng = np.random.default_rng(11 if loaded else 12)
    g = G if loaded else 0.0
    for _ in range(8):
        st = _random_state(rng, loaded)
        xdd, Wd = _solve(params, st, g)
        rate = _momentum_rate_fd(params, st, xdd, Wd, 1e-5)
        F, T = _external_wrench(params, st, g)
        scale_P = np.abs(rate[0]).max()
        scale_L = np.abs(rate[1]).max()
        assert np.abs(rate[0].sum(axis=-1) - F).max() < 1e-10 * scale_P
        assert np.abs(rate[1].sum(axis=-1) - T).max() < 1e-10 * scale_L


def test_pin_centroidal_momentum_rate_vanishes(params):
    """pin's own centroidal momentum rate (about the com) is zero at the solved accelerations
    with forces and gravity off: a second reading of conservation, through pin's algorithms."""
    rng = np.random.default_rng(5)
    for _ in range(8):
        st = _random_state(rng, loaded=False)
        *_, (model, data, q, v, a) = pin_free_accelerations(
            params, st["R"], st["W"], st["xdot"], st["Q"], st["Wrel"], st["Wdot_rel"], {}, {}, 0.0,
            x=st["x"], return_state=True)
        pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
        # scale: the largest single body's momentum rate (independent finite differences)
        rate = _momentum_rate_fd(params, st, *pin_free_accelerations(
            params, st["R"], st["W"], st["xdot"], st["Q"], st["Wrel"], st["Wdot_rel"], {}, {}, 0.0, x=st["x"]), 1e-5)
        assert np.abs(data.dhg.linear).max() < 1e-10 * np.abs(rate[0]).max()
        assert np.abs(data.dhg.angular).max() < 1e-10 * np.abs(rate[1]).max()


def test_gravity_only_com_falls_at_g(params):
    """With gravity the only external force, the system's centre of mass accelerates at g e3
    whatever the flapping: from the bodies' accelerations (finite differences of the com
    velocity) and from pin's centerOfMass."""
    rng = np.random.default_rng(3)
    m = sum(params["m_" + k] for k in ("B", "R", "L", "A"))
    for _ in range(8):
        st = _random_state(rng, loaded=False)
        xdd, Wd, (model, data, q, v, a) = pin_free_accelerations(
            params, st["R"], st["W"], st["xdot"], st["Q"], st["Wrel"], st["Wdot_rel"], {}, {}, G,
            x=st["x"], return_state=True)
        rate = _momentum_rate_fd(params, st, xdd, Wd, 1e-5)
        acom = rate[0].sum(axis=-1) / m
        scale = np.abs(rate[0]).max() / m
        assert np.abs(acom - G * E3).max() < 1e-9 * scale
        pin.centerOfMass(model, data, q, v, a)
        assert np.abs(data.acom[0] - G * E3).max() < 1e-10 * scale


def test_newton_at_random_states(params):
    """m a_com = sum of external forces + m g e3 (pin's centerOfMass at the solved a)."""
    rng = np.random.default_rng(4)
    m = sum(params["m_" + k] for k in ("B", "R", "L", "A"))
    for _ in range(8):
        st = _random_state(rng, loaded=True)
        *_, (model, data, q, v, a) = pin_free_accelerations(
            params, st["R"], st["W"], st["xdot"], st["Q"], st["Wrel"], st["Wdot_rel"], st["forces"], st["moments"], G,
            x=st["x"], return_state=True)
        F, _ = _external_wrench(params, st, G)
        pin.centerOfMass(model, data, q, v, a)
        assert _rel(m * data.acom[0], F) < 1e-10


# -- against flapgym's prescribed model ------------------------------------------------------
def _prescribed(insect, gait, t, v, options=ModelOptions()):
    """flapgym's prescribed-model state at (t, v) (x = 0): the kinematic frames, the
    blade-element wrenches, eq 18's xddot and the body-holding moment (thorax frame)."""
    ins = pack_insect(insect, options)
    kin = gait.kin()
    out = np.zeros(L.O_LEN)
    sample_outputs(float(t), (0.0, 0.0, 0.0), tuple(map(float, v)), kin, ins, out)
    R, W, Wd, QR, WR, WdR, QL, WL, WdL, QA, WA, WdA = (np.array(a) for a in frames_of(kin, t))
    st = dict(
        R=R.reshape(3, 3), W=W, Wd=Wd, xdot=np.asarray(v, float),
        Q={"R": QR.reshape(3, 3), "L": QL.reshape(3, 3), "A": QA.reshape(3, 3)},
        Wrel={"R": WR, "L": WL, "A": WA}, Wdot_rel={"R": WdR, "L": WdL, "A": WdA},
        forces={"R": out[L.O_FR:L.O_FR + 3], "L": out[L.O_FL:L.O_FL + 3]},
        moments={"R": out[L.O_MR:L.O_MR + 3], "L": out[L.O_ML:L.O_ML + 3]},
        xdd=out[L.O_XDD:L.O_XDD + 3].copy(), tauB=out[L.O_TAUB:L.O_TAUB + 3].copy(), g=ins[L.I_G],
    )
    return st


def _holding_moment(params, st):
    """The thorax moment (thorax frame, about x) under which pin's free thorax follows the
    prescribed Wdot: the accelerations are affine in it, so three unit moments give the map."""
    def wd(MB):
        return _solve(params, dict(st, x=np.zeros(3), moments=dict(st["moments"], B=MB)), st["g"])[1]

    w0 = wd(np.zeros(3))
    K = np.column_stack([wd(e) - w0 for e in np.eye(3)])
    return np.linalg.solve(K, st["Wd"] - w0)


def test_hover_t0_equals_eq18_check_value(monarch, params):
    """Table 1 hover gait at t = 0 (docs/model.md check values): held on its prescribed pitch
    by flapgym's body-holding moment, pin's free thorax has eq 18's xddot =
    [3.3722677, 0, 18.424854] and the prescribed pitch acceleration; Newton's law holds."""
    gait = flapgym.load_gait("monarch-hover")
    st = _prescribed(monarch, gait, 0.0, gait.v0)
    st["moments"]["B"] = st["tauB"]
    xdd, Wd, (model, data, q, v, a) = pin_free_accelerations(
        params, st["R"], st["W"], st["xdot"], st["Q"], st["Wrel"], st["Wdot_rel"], st["forces"], st["moments"],
        st["g"], return_state=True)
    ref = np.array([3.3722677, 0.0, 18.424854])
    assert np.abs(xdd - ref).max() < 1e-6 * np.abs(ref).max()
    assert abs(xdd[1]) < 1e-12 * np.abs(ref).max()
    assert _rel(xdd, st["xdd"]) < 1e-11
    assert _rel(Wd, st["Wd"]) < 1e-11
    m = sum(params["m_" + k] for k in ("B", "R", "L", "A"))
    pin.centerOfMass(model, data, q, v, a)
    Fa = st["R"] @ (st["Q"]["R"] @ st["forces"]["R"] + st["Q"]["L"] @ st["forces"]["L"])
    assert _rel(m * data.acom[0], Fa + m * st["g"] * E3) < 1e-11


@pytest.mark.parametrize("case,options", [
    ("monarch-hover", ModelOptions()),
    ("monarch-climb", ModelOptions()),
    ("monarch-hover", ModelOptions(wing_centroid="physical", body_rate_frame="consistent")),
], ids=["hover", "climb", "hover-physical-consistent"])
def test_prescribed_model_is_the_held_free_model(monarch, case, options):
    """Along a wingbeat (random times and velocities, lateral ones included), pin's free thorax
    driven by the moment that holds it on the prescribed attitude reproduces eq 18's xddot; and
    the holding moment that pin solves for equals flapgym's body-holding torque."""
    params = params_from_insect(monarch, options.wing_centroid)
    gait = flapgym.load_gait(case)
    ref = PinFreeThorax(pack_insect(monarch, options), gait.kin())
    rng = np.random.default_rng(21)
    for _ in range(12):
        t = rng.uniform(0.0, gait.T)
        v = np.asarray(gait.v0) + rng.normal(0.0, 0.3, 3)
        st = _prescribed(monarch, gait, t, v, options)
        tauB = _holding_moment(params, st)
        assert _rel(tauB, st["tauB"]) < 1e-9
        st["moments"]["B"] = st["tauB"]
        xdd, Wd = pin_free_accelerations(params, st["R"], st["W"], st["xdot"], st["Q"], st["Wrel"], st["Wdot_rel"],
                                         st["forces"], st["moments"], st["g"])
        assert _rel(xdd, st["xdd"]) < 1e-10
        assert np.abs(Wd - st["Wd"]).max() < 1e-10 * np.abs(st["Wd"]).max() + 1e-12
        # the same through PinFreeThorax, which evaluates the blade elements at the free state
        xdd2, Wd2 = ref.accelerations(t, v, st["R"], st["W"], st["tauB"])
        assert _rel(xdd2, st["xdd"]) < 1e-10
        assert np.abs(Wd2 - st["Wd"]).max() < 1e-10 * np.abs(st["Wd"]).max() + 1e-12


def test_params_follow_the_wing_centroid_option(monarch):
    """params carry the packed nu the simulator flies: the paper's halved spanwise centroid by
    default (docs/model.md check value nu_R = [-4.4377817e-3, 1.5176339e-2, 0]), the plate's own
    (twice the spanwise entry) with wing_centroid="physical"; the left wing mirrors the right."""
    p, ph = params_from_insect(monarch), params_from_insect(monarch, "physical")
    assert _rel(p["nu_R"], [-4.4377817e-3, 1.5176339e-2, 0.0]) < 1e-7
    assert ph["nu_R"][1] == pytest.approx(2 * p["nu_R"][1], rel=1e-14)
    assert ph["nu_R"][0] == p["nu_R"][0]
    assert np.array_equal(p["nu_L"], p["nu_R"] * [1, -1, 1])
    assert p["m_B"] + p["m_R"] + p["m_L"] + p["m_A"] == pytest.approx(3.079e-4, rel=1e-12)


def test_held_free_flight_returns_the_prescribed_wingbeat(monarch):
    """Flown free by Pinocchio under the thorax moment that the prescribed run implies (flapgym's
    body-holding torque at the prescribed attitude), the hover wingbeat comes back: after one
    wingbeat x and xdot equal the prescribed model's (eq 18, flapgym's integrator) and R, W the
    prescribed thorax law's (eq 7)."""
    from flapgym.physics.dynamics import accel, live_aux, outputs_from, wing_forces
    from pin_reference import pin_free_flight

    gait = flapgym.load_gait("monarch-hover")
    ins, kin = pack_insect(monarch), gait.kin()
    aux, out = live_aux(ins), np.zeros(L.O_LEN)

    def holding(t, fr, xdot, *_):
        FR, MR, FL, ML = wing_forces(ins, fr, tuple(xdot), aux)
        outputs_from(ins, fr, (0.0, 0.0, 0.0), tuple(xdot), accel(ins, fr, FR, FL), FR, MR, FL, ML, out)
        return out[L.O_TAUB:L.O_TAUB + 3].copy()

    # rtol 1e-8: 2.4 s of CPU, x and xdot within 2e-6 (the lift switches are not located;
    # 1e-10 takes 22 s for 1e-7)
    fl = pin_free_flight(ins, kin, gait.T, v0=gait.v0, thorax_moment=holding, rtol=1e-8)
    assert fl["status"] == 0
    ref = flapgym.simulate(monarch, gait, options=ModelOptions().tight(1e-11), outputs=False)
    R, W = (np.array(a) for a in frames_of(kin, gait.T)[:2])
    scale_x = np.abs(ref.x).max()
    scale_v = np.abs(ref.v).max()
    assert np.abs(fl["x"][-1] - ref.x_T).max() < 1e-5 * scale_x
    assert np.abs(fl["v"][-1] - ref.v_T).max() < 1e-5 * scale_v
    assert np.abs(fl["R"][-1] - R.reshape(3, 3)).max() < 1e-9
    assert np.abs(fl["W"][-1] - W).max() < 1e-9 * np.abs(W).max()


def test_paper_thorax_row_misses_exactly_the_wing_root_moments(params):
    """eq 16's f_a as printed puts only ``mu_i x Q_i F_i`` in the thorax (W) row; virtual work
    of a part's wrench also gives ``Q_i M_i`` there. With the paper's row, dL_O/dt falls short of
    the external moments by exactly ``R sum_i Q_i M_i`` (dP/dt unchanged); the default row
    balances (test_momentum_balance)."""
    rng = np.random.default_rng(13)
    for _ in range(6):
        st = _random_state(rng, loaded=True)
        xdd, Wd = pin_free_accelerations(params, st["R"], st["W"], st["xdot"], st["Q"], st["Wrel"], st["Wdot_rel"],
                                         st["forces"], st["moments"], G, x=st["x"], thorax_row="paper")
        rate = _momentum_rate_fd(params, st, xdd, Wd, 1e-5)
        F, T = _external_wrench(params, st, G)
        missing = st["R"] @ sum(st["Q"][p] @ st["moments"][p] for p in PARTS if p in st["moments"])
        assert np.abs(rate[0].sum(axis=-1) - F).max() < 1e-10 * np.abs(rate[0]).max()
        assert np.abs(rate[1].sum(axis=-1) - (T - missing)).max() < 1e-10 * np.abs(rate[1]).max()
        assert np.abs(missing).max() > 1e-3 * np.abs(rate[1]).max()  # the test would see it


# the free-thorax check value after one hover wingbeat (docs/model.md, Free thorax)
SPEC6B = dict(x=[-8.25298e-3, 0.0, 1.490057e-2], v=[-0.2437646, 0.0, 0.6097376], W=[0.0, 16.68758, 0.0],
              R11=-0.8570013, R13=0.5153142)


def _spec6b(monarch, rtol, thorax_row):
    from pin_reference import pin_free_flight

    gait = flapgym.load_gait("monarch-hover")
    fl = pin_free_flight(pack_insect(monarch), gait.kin(), gait.T, v0=gait.v0, rtol=rtol, thorax_row=thorax_row)
    assert fl["status"] == 0
    return fl["x"][-1], fl["v"][-1], fl["W"][-1], fl["R"][-1]


def test_spec6b_check_value_is_the_paper_thorax_row(monarch):
    """The free-thorax check value (one hover wingbeat from R(0) = exp(theta_B(0) e2-hat),
    W(0) = theta_B'(0) e2) is what Pinocchio flies with the paper's thorax row, to the 2e-6
    that DOP853 at rtol 1e-8 reaches across the unlocated lift switches."""
    x, v, W, R = _spec6b(monarch, 1e-8, "paper")
    assert np.abs(x - SPEC6B["x"]).max() < 1e-5 * np.abs(SPEC6B["x"]).max()
    assert np.abs(v - SPEC6B["v"]).max() < 1e-5 * np.abs(SPEC6B["v"]).max()
    assert np.abs(W - SPEC6B["W"]).max() < 1e-5 * np.abs(SPEC6B["W"]).max()
    assert abs(R[0, 0] - SPEC6B["R11"]) < 1e-5 and abs(R[0, 2] - SPEC6B["R13"]) < 1e-5


@pytest.mark.slow
def test_spec6b_check_value_tight(monarch):
    """As above at rtol 1e-10 (22 s of CPU): v within 1e-6 m/s of the check value, x within
    half a unit of its printed last digit (5e-9 m)."""
    x, v, W, R = _spec6b(monarch, 1e-10, "paper")
    assert np.abs(v - SPEC6B["v"]).max() < 1e-6
    assert np.abs(x - SPEC6B["x"]).max() < 5e-9
    assert np.abs(W - SPEC6B["W"]).max() < 1e-6 * np.abs(SPEC6B["W"]).max()
    assert abs(R[0, 0] - SPEC6B["R11"]) < 1e-6 and abs(R[0, 2] - SPEC6B["R13"]) < 1e-6


# -- passive abdomen: its relative pitch solved with the thorax's accelerations ----------------
def test_passive_abdomen_torque_is_internal(params):
    """A torque in the abdomen joint is internal: with the abdomen's pitch acceleration solved
    under a random joint torque, forces and gravity off, the total momenta are conserved."""
    rng = np.random.default_rng(17)
    for _ in range(6):
        st = _random_state(rng, loaded=False)
        tau = rng.normal(0.0, 3e-5)
        xdd, Wd, thA2 = pin_free_accelerations(params, st["R"], st["W"], st["xdot"], st["Q"], st["Wrel"],
                                               st["Wdot_rel"], {}, {}, 0.0, x=st["x"], abdomen_pitch_torque=tau)
        st["Wdot_rel"]["A"] = st["Wdot_rel"]["A"] * [1, 0, 1] + [0, thA2, 0]
        rate = _momentum_rate_fd(params, st, xdd, Wd, 1e-5)
        assert np.abs(rate[0].sum(axis=-1)).max() < 1e-10 * np.abs(rate[0]).max()
        assert np.abs(rate[1].sum(axis=-1)).max() < 1e-10 * np.abs(rate[1]).max()


def test_passive_abdomen_equals_flapgym_passive_under_the_holding_moment(monarch, params):
    """flapgym's passive abdomen (prescribed thorax, theta_A a degree of freedom under joint
    torque tau_A2, paper section 3.2) is pin's free thorax with the passive abdomen, held on the
    prescribed attitude by the body-holding moment: the same xddot and theta_A''."""
    from flapgym.physics.dynamics import live_aux, outputs_from, wing_forces
    from flapgym.physics.passive import passive_accel, passive_frames

    gait = flapgym.load_gait("monarch-hover")
    ins, kin = pack_insect(monarch), gait.kin()
    aux, out = live_aux(ins), np.zeros(L.O_LEN)
    rng = np.random.default_rng(23)
    for _ in range(10):
        t, thA, thA1, tau = rng.uniform(0, gait.T), rng.uniform(-0.3, 1.0), rng.normal(0, 20), rng.normal(0, 2e-5)
        v = np.asarray(gait.v0) + rng.normal(0.0, 0.3, 3)
        fr = passive_frames(kin, t, thA, thA1)
        FR, MR, FL, ML = wing_forces(ins, fr, tuple(v), aux)
        xdd_f, thA2_f = passive_accel(ins, fr, FR, FL, tau)
        frd = tuple(fr[:11]) + ((0.0, thA2_f, 0.0),)
        outputs_from(ins, frd, (0.0, 0.0, 0.0), tuple(v), xdd_f, FR, MR, FL, ML, out)
        R, W, Wd = np.reshape(fr[0], (3, 3)), np.array(fr[1]), np.array(fr[2])
        Q = {p: np.reshape(fr[3 + 3 * k], (3, 3)) for k, p in enumerate(PARTS)}
        Wrel = {p: np.array(fr[4 + 3 * k]) for k, p in enumerate(PARTS)}
        Wdot_rel = {p: np.array(fr[5 + 3 * k]) for k, p in enumerate(PARTS)}
        Wdot_rel["A"] = np.array([0.0, 1e3, 0.0])  # ignored: solved for
        xdd, Wdp, thA2 = pin_free_accelerations(
            params, R, W, v, Q, Wrel, Wdot_rel, {"R": FR, "L": FL}, {"R": MR, "L": ML, "B": out[L.O_TAUB:L.O_TAUB + 3]},
            ins[L.I_G], abdomen_pitch_torque=tau)
        assert _rel(xdd, xdd_f) < 1e-10
        assert thA2 == pytest.approx(thA2_f, rel=1e-10)
        assert np.abs(Wdp - Wd).max() < 1e-10 * np.abs(Wd).max() + 1e-12


@pytest.mark.slow
def test_held_passive_free_flight_returns_flapgym_passive(monarch):
    """(slow: 3 s of CPU; the instantaneous passive check above runs by default.) The paper's hover spring-damper on the abdomen (section 3.2), thorax flown free by pin
    under the moment that holds it on its prescribed attitude (flapgym's body-holding torque of
    the passive model): after one wingbeat x, xdot, theta_A, theta_A' equal flapgym's passive
    model's (prescribed thorax)."""
    from flapgym.passive import SpringDamperLaw, simulate_passive
    from flapgym.physics.dynamics import live_aux, outputs_from, wing_forces
    from flapgym.physics.passive import passive_accel, passive_frames, spring_torque
    from pin_reference import pin_free_flight

    gait, law = flapgym.load_gait("monarch-hover"), SpringDamperLaw.paper("hover")
    ins, kin = pack_insect(monarch), gait.kin()
    kin[L.K_SPRING_K], kin[L.K_SPRING_C], kin[L.K_SPRING_T0] = law.k, law.c, law.tau_0  # the law's slots
    aux, out = live_aux(ins), np.zeros(L.O_LEN)

    def holding(t, fr, xdot, *_, abdomen):
        fr = passive_frames(kin, t, *abdomen)
        FR, MR, FL, ML = wing_forces(ins, fr, tuple(xdot), aux)
        xdd, thA2 = passive_accel(ins, fr, FR, FL, spring_torque(kin, *abdomen))
        outputs_from(ins, tuple(fr[:11]) + ((0.0, thA2, 0.0),), (0.0, 0.0, 0.0), tuple(xdot), xdd,
                     FR, MR, FL, ML, out)
        return out[L.O_TAUB:L.O_TAUB + 3].copy()

    fl = pin_free_flight(ins, kin, gait.T, v0=gait.v0, thorax_moment=holding, passive=True, rtol=1e-8)
    assert fl["status"] == 0
    ref = simulate_passive(monarch, gait, law, periods=1, outputs=False, options=ModelOptions().tight(1e-10))
    y = ref.y
    assert np.abs(fl["x"][-1] - y[-1, :3]).max() < 1e-5 * np.abs(y[:, :3]).max()
    assert np.abs(fl["v"][-1] - y[-1, 3:6]).max() < 1e-5 * np.abs(y[:, 3:6]).max()
    assert fl["theta_A"][-1] == pytest.approx(y[-1, 6], rel=1e-5)
    assert fl["theta_A_dot"][-1] == pytest.approx(y[-1, 7], abs=1e-5 * np.abs(y[:, 7]).max())
    R = np.reshape(frames_of(gait.kin(), gait.T)[0], (3, 3))
    assert np.abs(fl["R"][-1] - R).max() < 1e-9
