"""The free thorax with the passive abdomen (issue 28, items 1-2): identities of its equations.

The abdomen's relative pitch theta_A is state, driven by the spring-damper of ``flapgym passive``
(paper section 3.2); the thorax is free (docs/model.md, Free thorax, passive abdomen). Every
assertion is an identity: momentum conservation with the forces off (the spring is internal),
Pinocchio's floating-base and abdomen accelerations, the prescribed-abdomen free model recovered
when the passive model is driven by the joint torque that model implies, the abdomen row's
torque equal to the spring's, and the tangent coordinates' round trip.
"""

from __future__ import annotations

import numpy as np
import pytest

import flapgym
from flapgym import paper
from flapgym.physics import layout as L
from flapgym.physics.dynamics import live_aux, wing_forces
from flapgym.physics.free_passive import free_passive_accel
from flapgym.physics.kinematics import angles_of, frames_of
from flapgym.physics.passive import spring_torque
from flapgym.sim.models import MODEL_FREE, rhs
from flapgym.sim.free import difference, initial_free_state, retract, state_parts, tangent_size
from flapgym.sim.simulate import ModelOptions, pack_insect

from test_free_dynamics import _momenta, _sim  # noqa: E402  (tests/physics on sys.path)


def _law_kin(gait, case=None):
    """The gait's kinematics with the paper's fitted spring-damper of ``case`` (hover, climb)."""
    kin = flapgym.load_gait(gait).kin()
    k, c, t0 = paper.SPRING_DAMPER[case or gait.split("-")[1]]
    kin[L.K_SPRING_K], kin[L.K_SPRING_C], kin[L.K_SPRING_T0] = k, c, t0
    return kin


def _m(t):
    return np.asarray(t, dtype=float).reshape(3, 3)


def test_state_and_tangent_coordinates():
    """23 numbers, the abdomen's pitch from the gait's law at t = 0 (eq 8); 14 tangent
    coordinates, and retract/difference invert each other."""
    g = flapgym.load_gait("monarch-hover")
    kin = _law_kin("monarch-hover")
    y = initial_free_state(kin, v0=g.v0, passive=True)
    a = angles_of(kin, 0.0)
    assert y.shape == (23,) and tangent_size(y) == 14
    assert (y[21], y[22]) == (a[12], a[13])
    p = state_parts(y)
    assert p["theta_A"] == a[12] and p["theta_A_dot"] == a[13]
    d = np.linspace(-1e-2, 1e-2, 14)
    assert np.allclose(difference(y, retract(y, d)), d, rtol=0, atol=1e-14)
    with pytest.raises(flapgym.FlapgymValueError, match="delta must have shape"):
        retract(y, np.zeros(12))


@pytest.mark.parametrize("gait", ["monarch-hover", "monarch-climb"])
def test_momentum_conserved_with_the_abdomen_swinging(gait):
    """Aerodynamics and gravity off, 10 wingbeats: the spring-damper is internal (between thorax and
    abdomen), so the four bodies' total linear momentum and their angular momentum about the
    inertial origin stay constant (1e-10 rel) while the abdomen swings under it."""
    g = flapgym.load_gait(gait)
    kin = _law_kin(gait, "hover")  # the dissipative fit (the climb's c < 0 feeds the swing without bound)
    sim = _sim(ModelOptions().tight(1e-13), I_RHO=0.0, I_G=0.0)
    y0 = initial_free_state(kin, v0=g.v0, passive=True)
    r = sim.run(kin, y0, model="free-passive", periods=10, n_samples=11, objective=False, outputs=True)
    assert r.ok[0]
    assert np.ptp(r.y[0, :, 21]) > 0.2  # it swings (rad)
    P0, H0 = _momenta(sim.ins, kin, r.t[0, 0], r.y[0, 0])
    sP = np.abs(P0).max()
    sH = max(np.abs(H0).max(), float(sim.ins[L.I_M] * np.linalg.norm(r.y[0, :, :3], axis=1).max() * sP))
    for k in range(r.t.shape[1]):
        P, H = _momenta(sim.ins, kin, r.t[0, k], r.y[0, k])
        assert np.abs(P - P0).max() <= 1e-10 * sP
        assert np.abs(H - H0).max() <= 1e-10 * sH


@pytest.mark.parametrize("gait,frame,row", [("monarch-hover", "paper", "virtual-work"),
                                            ("monarch-hover", "paper", "paper"),
                                            ("monarch-climb", "consistent", "virtual-work")])
def test_free_passive_accelerations_equal_pinocchio(gait, frame, row):
    """At random states (time, attitude, rates, velocity, abdomen pitch and rate, joint torque)
    flapgym's floating-base accelerations and theta_A'' equal Pinocchio's (the abdomen's pitch a
    free degree of freedom under the torque) to 1e-9 relative."""
    pin = pytest.importorskip("pinocchio")
    from pin_reference import build_model, params_from_packed, pin_free_accelerations

    g = flapgym.load_gait(gait)
    kin = g.kin()
    ins = pack_insect(flapgym.load_insect("monarch"), ModelOptions(body_rate_frame=frame, thorax_row=row))
    params = params_from_packed(ins)
    model = build_model(params, params["g"])
    live = live_aux(ins)
    rng = np.random.default_rng(281)
    n = 200 if row == "virtual-work" and gait == "monarch-hover" else 40
    worst = 0.0
    for _ in range(n):
        t = rng.uniform(0.0, 1.0 / g.f)
        R = pin.exp3(rng.normal(0.0, 1.5, 3))
        W = rng.normal(0.0, 15.0, 3)
        v = rng.normal(0.0, 1.0, 3)
        thA, thA1 = rng.uniform(-1.0, 1.5), rng.normal(0.0, 20.0)
        tau = rng.normal(0.0, 1e-4)
        fr0 = frames_of(kin, t)
        c, s = np.cos(thA), np.sin(thA)
        QA = (c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
        fr = (tuple(R.ravel()), tuple(W), (0.0, 0.0, 0.0)) + tuple(fr0[3:9]) + (QA, (0.0, thA1, 0.0), (0.0, 0.0, 0.0))
        FR, MR, FL, ML = wing_forces(ins, fr, tuple(v), live)
        xdd, Wd, thA2 = free_passive_accel(ins, fr, FR, MR, FL, ML, tau)
        Q = {"R": _m(fr0[3]), "L": _m(fr0[6]), "A": _m(QA)}
        Wrel = {"R": np.asarray(fr0[4]), "L": np.asarray(fr0[7]), "A": np.array([0.0, thA1, 0.0])}
        Wdr = {"R": np.asarray(fr0[5]), "L": np.asarray(fr0[8]), "A": np.zeros(3)}
        px, pw, pa = pin_free_accelerations(params, R, W, v, Q, Wrel, Wdr, {"R": FR, "L": FL}, {"R": MR, "L": ML},
                                            params["g"], model=model, thorax_row=row, abdomen_pitch_torque=tau)
        ex = np.abs(np.asarray(xdd) - px).max() / np.abs(px).max()
        ew = np.abs(np.asarray(Wd) - pw).max() / np.abs(pw).max()
        ea = abs(thA2 - pa) / abs(pa)
        worst = max(worst, ex, ew, ea)
    assert worst <= 1e-9, worst


@pytest.mark.parametrize("gait,frame,row", [("monarch-hover", "paper", "paper"),
                                            ("monarch-climb", "consistent", "virtual-work")])
def test_driven_by_the_implied_torque_the_prescribed_abdomen_returns(gait, frame, row):
    """Along a free flight with the abdomen on its law (eq 8), the passive model at the same states
    (theta_A, theta_A' from the law) driven by the abdomen joint torque that flight implies (its
    W_A row's tau_A2) has that flight's xddot and Wdot, and theta_A'' equal to the law's: the
    same vector field along the trajectory, so the prescribed-abdomen free trajectory returns
    (rel 1e-12)."""
    g = flapgym.load_gait(gait)
    kin = g.kin()
    sim = _sim(ModelOptions(body_rate_frame=frame, thorax_row=row))
    r = sim.run(kin, initial_free_state(kin, v0=g.v0), model="free", n_samples=41, outputs=True)
    assert r.ok[0]
    ins = sim.ins
    live = live_aux(ins)
    for t, y, o in zip(r.t[0], r.y[0], r.outputs[0]):
        a = angles_of(kin, t)
        p = state_parts(y)
        fr0 = frames_of(kin, t)
        fr = (tuple(p["R"].ravel()), tuple(p["omega"]), (0.0, 0.0, 0.0)) + tuple(fr0[3:11]) + ((0.0, 0.0, 0.0),)
        FR, MR, FL, ML = wing_forces(ins, fr, tuple(p["v"]), live)
        xdd, Wd, thA2 = free_passive_accel(ins, fr, FR, MR, FL, ML, o[L.O_TAUA + 1])
        assert np.abs(np.asarray(xdd) - o[L.O_XDD:L.O_XDD + 3]).max() <= 1e-12 * np.abs(o[L.O_XDD:L.O_XDD + 3]).max()
        dy = np.empty(21)
        rhs(MODEL_FREE, t, y, kin, ins, live, dy)  # the free model's own right-hand side, for Wdot
        assert np.abs(np.asarray(Wd) - dy[15:18]).max() <= 1e-12 * max(np.abs(dy[15:18]).max(), 1.0)
        assert thA2 == pytest.approx(a[14], rel=1e-12, abs=1e-9)


def test_abdomen_row_carries_the_spring_torque_and_flight_stays_symmetric():
    """The sampled abdomen joint torque (the W_A row) is the spring-damper's, to rounding; a
    mirror-symmetric start stays in the x-z plane exactly (no roll, yaw or sideslip)."""
    g = flapgym.load_gait("monarch-hover")
    kin = _law_kin("monarch-hover")
    sim = _sim()
    r = sim.run(kin, initial_free_state(kin, v0=g.v0, passive=True), model="free-passive", periods=2, n_samples=51,
                outputs=True)
    assert r.ok[0]
    y, o = r.y[0], r.outputs[0]
    sp = np.array([spring_torque(kin, a, b) for a, b in y[:, 21:23]])
    assert np.abs(o[:, L.O_TAUA + 1] - sp).max() <= 1e-12 * np.abs(sp).max()
    assert np.all(y[:, [1, 4, 15, 17, 7, 9, 11, 13]] == 0.0)


def test_simulate_api_flies_the_passive_models():
    """``flapgym.simulate(abdomen="passive")`` flies the passive model: with the thorax prescribed
    it is ``flapgym passive``'s flight exactly; with ``body="free"`` its states carry theta_A."""
    from flapgym.passive.study import SpringDamperLaw, simulate_passive

    law = SpringDamperLaw.paper("hover")
    a = flapgym.simulate(None, "monarch-hover", abdomen="passive", periods=2, n_samples=201)
    b = simulate_passive(None, "monarch-hover", law, periods=2, n_samples=201)
    assert np.array_equal(a.x, b.y[:, :3]) and np.array_equal(a.theta_A, b.theta_A)
    assert a.settings["spring"] == {"k": law.k, "c": law.c, "tau_0": law.tau_0}
    f = flapgym.simulate(None, "monarch-hover", abdomen="passive", body="free", n_samples=21, spring=(1e-4, 0.0, 6e-5),
                         abdomen0=(0.6, 0.0))
    assert f.success and f.theta_A[0] == 0.6 and f.state_at(-1)["theta_A"] == f.theta_A[-1]
    with pytest.raises(flapgym.FlapgymValueError, match="spring must be 3 finite numbers"):
        flapgym.simulate(None, "monarch-hover", abdomen="passive", spring=(1e-4, float("nan"), 0.0))
    with pytest.raises(flapgym.FlapgymValueError, match="need abdomen='passive'"):
        flapgym.simulate(None, "monarch-hover", spring=(1e-4, 0.0, 0.0))
    with pytest.raises(flapgym.FlapgymValueError, match="give spring"):
        flapgym.simulate(None, "hawkmoth-hover", abdomen="passive")
