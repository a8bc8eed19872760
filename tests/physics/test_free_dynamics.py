"""The free thorax (issue 28, items 1-2): identities of its equations and of its integration.

Every assertion is an identity of mechanics or of the model's construction (docs/model.md,
Free thorax): momentum conservation with the forces off, the centre of mass falling at g
under gravity alone, the prescribed model recovered by the free one under the moment that
holds the thorax on its law, the thorax's own Newton-Euler balance, mirror symmetry, and
the attitude staying on SO(3).
"""

from __future__ import annotations

import numpy as np
import pytest

import flapgym
from flapgym.physics import layout as L
from flapgym.physics.kernel_io import read_only
from flapgym.physics.kinematics import angles_of, frames_of
from flapgym.sim.free import difference, initial_free_state, retract, state_parts
from flapgym.sim.simulate import ModelOptions, Simulator


def _m(t):
    return np.asarray(t, dtype=float).reshape(3, 3)


def _sim(options=None, held=False, **ins_set):
    """A simulator whose packed insect has ``ins_set`` entries replaced (test-only switches:
    I_RHO = 0 turns the aerodynamics off, I_G = 0 gravity; ``held`` the moment that holds the
    thorax on its law)."""
    sim = Simulator("monarch", options or ModelOptions())
    if ins_set or held:
        ins = sim.ins.copy()
        for k, v in ins_set.items():
            ins[getattr(L, k)] = v
        if held:
            ins[L.I_FREE_FLAGS] = int(ins[L.I_FREE_FLAGS]) | L.FREE_HELD
        sim.ins = read_only(ins)
    return sim


def _parts(ins):
    """(mass, mu, nu, J about the joint) of R, L, A from the packed insect."""
    out = []
    for im, imu, inu, ij in ((L.I_MR, L.I_MUR, L.I_NUR, L.I_JR), (L.I_ML, L.I_MUL, L.I_NUL, L.I_JL),
                             (L.I_MA, L.I_MUA, L.I_NUA, L.I_JA)):
        out.append((ins[im], ins[imu:imu + 3], ins[inu:inu + 3], ins[ij:ij + 9].reshape(3, 3)))
    return out


def _momenta(ins, kin, t, y):
    """Total linear momentum and angular momentum about the inertial origin of the four bodies
    (inertial frame), computed from the body velocities directly (not from the model's rows).
    A 23-number state carries the passive abdomen's pitch: the abdomen's attitude and rate from it."""
    p = state_parts(y)
    x, R, v, W = p["x"], p["R"], p["v"], p["omega"]
    fr = frames_of(kin, t)
    if "theta_A" in p:
        c, s = np.cos(p["theta_A"]), np.sin(p["theta_A"])
        fr = tuple(fr[:9]) + ((c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c), (0.0, float(p["theta_A_dot"]), 0.0), (0.0, 0.0, 0.0))
    mB, JB = ins[L.I_MB], ins[L.I_JB:L.I_JB + 9].reshape(3, 3)
    P = mB * v
    H = np.cross(x, mB * v) + R @ JB @ W
    for (m, mu, nu, J), (Q, Wi) in zip(_parts(ins), ((fr[3], fr[4]), (fr[6], fr[7]), (fr[9], fr[10]))):
        Q = _m(Q)
        Wi = np.asarray(Wi)
        pos = mu + Q @ nu
        vc = v + R @ (np.cross(W, pos) + Q @ np.cross(Wi, nu))
        w = Q.T @ W + Wi
        Jc = J + m * (np.outer(nu, nu) - nu @ nu * np.eye(3))
        P = P + m * vc
        H = H + np.cross(x + R @ pos, m * vc) + R @ Q @ Jc @ w
    return P, H


def _com(ins, kin, t, y):
    p = state_parts(y)
    fr = frames_of(kin, t)
    c = ins[L.I_MB] * p["x"]
    for (m, mu, nu, J), Q in zip(_parts(ins), (fr[3], fr[6], fr[9])):
        c = c + m * (p["x"] + p["R"] @ (mu + _m(Q) @ nu))
    return c / ins[L.I_M]


def test_spec_initial_state_from_the_thorax_law():
    """R(0) = exp(theta_B(0) e2^), W(0) = theta_B'(0) e2 of the Table 1 hover gait: theta_B(0) =
    0.981168 rad, W(0) = (0, 18.49680, 0) rad/s (docs/model.md, Free thorax)."""
    g = flapgym.load_gait("monarch-hover")
    y = initial_free_state(g.kin(), v0=g.v0)
    p = state_parts(y)
    assert np.arctan2(p["R"][0, 2], p["R"][0, 0]) == pytest.approx(0.981168, abs=5e-7)
    assert np.allclose(p["omega"], [0.0, 18.49680, 0.0], atol=5e-6)
    assert np.allclose(p["v"], g.v0) and np.array_equal(p["x"], np.zeros(3))


@pytest.mark.parametrize("gait", ["monarch-hover", "monarch-climb"])
def test_momentum_conserved_with_forces_off(gait):
    """Aerodynamics and gravity off, 10 wingbeats of flapping: the four bodies' total linear
    momentum and their angular momentum about the inertial origin stay constant (1e-10 rel)."""
    g = flapgym.load_gait(gait)
    kin = g.kin()
    sim = _sim(ModelOptions().tight(1e-13), I_RHO=0.0, I_G=0.0)
    y0 = initial_free_state(kin, v0=g.v0)
    r = sim.run(kin, y0, model="free", periods=10, n_samples=11, objective=False, outputs=True)
    assert r.ok[0]
    P0, H0 = _momenta(sim.ins, kin, r.t[0, 0], r.y[0, 0])
    sP = np.abs(P0).max()
    # the angular momentum's scale: its largest term (orbital about the origin or spin)
    sH = max(np.abs(H0).max(), float(sim.ins[L.I_M] * np.linalg.norm(r.y[0, :, :3], axis=1).max() * sP))
    for k in range(r.t.shape[1]):
        P, H = _momenta(sim.ins, kin, r.t[0, k], r.y[0, k])
        assert np.abs(P - P0).max() <= 1e-10 * sP
        assert np.abs(H - H0).max() <= 1e-10 * sH


def test_com_falls_at_g_with_gravity_only():
    """Aerodynamics off: the system's centre of mass moves as c0 + c0' t + g t^2 / 2 e3."""
    g = flapgym.load_gait("monarch-hover")
    kin = g.kin()
    sim = _sim(ModelOptions().tight(1e-13), I_RHO=0.0)
    y0 = initial_free_state(kin, v0=g.v0)
    r = sim.run(kin, y0, model="free", periods=3, n_samples=21, objective=False, outputs=True)
    assert r.ok[0]
    t = r.t[0]
    c = np.array([_com(sim.ins, kin, tk, yk) for tk, yk in zip(t, r.y[0])])
    c0 = c[0]
    # c0' from the body velocities at t = 0 (linear momentum / m)
    P0, _ = _momenta(sim.ins, kin, 0.0, y0)
    v0 = P0 / sim.ins[L.I_M]
    pred = c0 + np.outer(t, v0) + 0.5 * 9.81 * np.outer(t * t, [0.0, 0.0, 1.0])
    scale = np.abs(pred - c0).max()
    assert np.abs(c - pred).max() <= 1e-9 * scale


@pytest.mark.parametrize("gait,frame,row", [("monarch-hover", "paper", "paper"),
                                            ("monarch-climb", "paper", "virtual-work"),
                                            ("monarch-hover", "consistent", "virtual-work")])
def test_held_free_thorax_is_the_prescribed_model(gait, frame, row):
    """The free model driven by the external thorax moment the prescribed run implies (its
    body-holding torque tau_B) flies the prescribed trajectory: x, xdot to 1e-8 relative, and
    R, W the gait's thorax law."""
    g = flapgym.load_gait(gait)
    kin = g.kin()
    opts = ModelOptions(body_rate_frame=frame, thorax_row=row).tight(1e-12)
    pres = _sim(opts).run(kin, np.r_[0.0, 0.0, 0.0, g.v0], objective=False, outputs=True, n_samples=101)
    held = _sim(opts, held=True).run(kin, initial_free_state(kin, v0=g.v0), model="free",
                                                objective=False, outputs=True, n_samples=101)
    assert pres.ok[0] and held.ok[0]
    yp, yf = pres.y[0], held.y[0]
    sx = np.abs(yp[:, :3]).max()
    sv = np.abs(yp[:, 3:6]).max()
    assert np.abs(yf[:, :3] - yp[:, :3]).max() <= 1e-8 * sx
    assert np.abs(yf[:, 3:6] - yp[:, 3:6]).max() <= 1e-8 * sv
    for tk, yk in zip(held.t[0], yf):
        a = angles_of(kin, tk)
        p = state_parts(yk)
        assert np.abs(p["R"] - _m(frames_of(kin, tk)[0])).max() <= 1e-8
        assert np.abs(p["omega"] - [0.0, a[10], 0.0]).max() <= 1e-8 * abs(a[10] if a[10] else 1.0) + 1e-8


def test_free_flight_needs_no_thorax_moment_and_stays_symmetric():
    """Free flight with the virtual-work W row: the thorax's own Newton-Euler balance (the
    prescribed model's body-holding torque, computed from the parts' reactions) needs no
    external moment; the paper's row leaves exactly the wings' root moments unbalanced. A
    symmetric start stays exactly in the longitudinal plane (zero lateral velocity, roll and
    yaw rates)."""
    r = flapgym.simulate("monarch", "monarch-hover", body="free", options=ModelOptions(thorax_row="virtual-work"))
    scale = np.abs(r.tau_R).max()
    assert np.abs(r.tau_B).max() <= 1e-12 * scale
    p = flapgym.simulate("monarch", "monarch-hover", body="free", n_samples=51)
    kin = flapgym.load_gait("monarch-hover").kin()
    for k in range(0, 51, 10):
        fr = frames_of(kin, p.t[k])
        QM = _m(fr[3]) @ p.M_R[k] + _m(fr[6]) @ p.M_L[k]
        assert np.abs(p.tau_B[k] + QM).max() <= 1e-12 * scale
    assert p.settings["thorax_row"] == "paper" and r.settings["thorax_row"] == "virtual-work"
    assert np.all(r.v[:, 1] == 0.0) and np.all(r.omega[:, [0, 2]] == 0.0)
    assert np.all(r.R[:, 1, [0, 2]] == 0.0) and np.all(r.R[:, [0, 2], 1] == 0.0)
    assert r.settings["body"] == "free" and r.settings["body_rate_frame"] == "paper"
    # the published gait, flown free, flips the body past vertical within one wingbeat
    pitch = np.unwrap(np.arctan2(r.R[:, 0, 2], r.R[:, 0, 0]))
    assert pitch[0] < np.pi / 2 < pitch[-1]


def test_energy_balance_free():
    """dE/dt equals the joint powers plus the aerodynamic power (the thorax does no work)."""
    r = flapgym.simulate("monarch", "monarch-hover", body="free", n_samples=2001,
                         options=ModelOptions(thorax_row="virtual-work").tight(1e-11))
    dt = r.t[1] - r.t[0]
    dE = np.gradient(r.E, dt, edge_order=2)
    P = r.P.sum(1) + r.P_aero
    inner = slice(5, -5)
    assert np.abs(dE[inner] - P[inner]).max() <= 2e-3 * np.abs(P).max()


def test_retract_difference_round_trip():
    rng = np.random.default_rng(3)
    g = flapgym.load_gait("monarch-hover")
    y = initial_free_state(g.kin(), v0=g.v0)
    for _ in range(20):
        d = rng.normal(0, 0.3, 12)
        y1 = retract(y, d)
        assert np.allclose(difference(y, y1), d, rtol=0, atol=1e-12)
        assert np.allclose(retract(y, difference(y, y1)), y1, rtol=0, atol=1e-14)
        R = state_parts(y1)["R"]
        assert np.abs(R.T @ R - np.eye(3)).max() <= 1e-15 * 10


def test_batch_rows_equal_single_runs():
    """N free rows in one call are bit-identical to the single runs."""
    gs = [flapgym.load_gait("monarch-hover"), flapgym.load_gait("monarch-climb")]
    sim = Simulator("monarch")
    kins = np.stack([g.kin() for g in gs])
    ys = np.stack([initial_free_state(g.kin(), v0=g.v0) for g in gs])
    b = sim.run(kins, ys, model="free")
    for i in range(2):
        s = sim.run(kins[i], ys[i], model="free")
        assert np.array_equal(b.y_T[i], s.y_T[0]) and b.J[i] == s.J[0]


def test_simulate_batch_free_equals_simulate():
    gs = [flapgym.load_gait("monarch-hover"), flapgym.load_gait("monarch-climb")]
    b = flapgym.simulate_batch("monarch", np.stack([g.kin() for g in gs]), np.stack([g.v0 for g in gs]),
                               options=ModelOptions(body="free"))
    for i, g in enumerate(gs):
        r = flapgym.simulate("monarch", g, body="free")
        assert np.array_equal(b.x_T[i], r.x_T) and np.array_equal(b.v_T[i], r.v_T) and b.J[i] == r.J


@pytest.mark.slow
def test_attitude_stays_on_so3_for_1000_wingbeats():
    """After 1000 wingbeats of a 3-D tumble |R^T R - I| <= 1e-12 (the exponential updates and
    the fold's polar step). Aerodynamics off: flown with them, this tumble spins up and the
    integration fails after about 400 wingbeats (a known limit, docs/model.md, Free thorax)."""
    g = flapgym.load_gait("monarch-climb")
    kin = g.kin()
    y0 = initial_free_state(kin, v0=g.v0, R0=np.array([[0.0, -0.6, 0.8], [1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]),
                            omega0=(3.0, 10.0, -2.0))
    r = _sim(ModelOptions(max_steps=1_000_000), I_RHO=0.0).run(kin, y0, model="free", periods=1000, n_samples=2,
                                                               objective=False)
    assert r.ok[0]
    R = state_parts(r.y_T[0])["R"]
    assert np.abs(R.T @ R - np.eye(3)).max() <= 1e-12


def test_spec_check_value_free_hover():
    """The one-wingbeat check value of the free hover gait (eq 14 as printed, abdomen undulating,
    the W row as the paper's f_a prints it): x = (-8.25298e-3, 0, 1.490057e-2) m, xdot =
    (-0.2437646, 0, 0.6097376) m/s (within 1e-6 m/s), W = (0, 16.68758, 0) rad/s, pitch 2.600218
    rad, R_11 = -0.8570013, R_13 = 0.5153142. The virtual-work row (the wings' root moments in
    the W row too) flies another wingbeat (docs/model.md, Free thorax)."""
    g = flapgym.load_gait("monarch-hover")
    kin = g.kin()
    y0 = initial_free_state(kin, v0=g.v0)
    r = Simulator("monarch", ModelOptions().tight(1e-11)).run(kin, y0, model="free", objective=False)
    p = state_parts(r.y_T[0])
    assert np.allclose(p["x"], [-8.25298e-3, 0.0, 1.490057e-2], rtol=0, atol=5e-9)
    assert np.allclose(p["v"], [-0.2437646, 0.0, 0.6097376], rtol=0, atol=1e-6)
    assert np.allclose(p["omega"], [0.0, 16.68758, 0.0], rtol=0, atol=5e-5)
    assert np.arctan2(p["R"][0, 2], p["R"][0, 0]) == pytest.approx(2.600218, abs=5e-7)
    assert p["R"][0, 0] == pytest.approx(-0.8570013, abs=5e-8) and p["R"][0, 2] == pytest.approx(0.5153142, abs=5e-8)
    vw = Simulator("monarch", ModelOptions(thorax_row="virtual-work").tight(1e-11)).run(kin, y0, model="free",
                                                                                         objective=False)
    assert abs(vw.y_T[0, 3] - r.y_T[0, 3]) > 0.1  # the root moments matter: 0.12 m/s in one wingbeat
