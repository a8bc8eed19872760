"""Physics by properties and the paper's numbers: SPEC 9 check values at t = 0,
Newton form = Euler-Lagrange form, the compiled path against the plain reference,
lateral symmetry, angular-velocity formulas, energy balance."""

import numpy as np
import pytest
from reference_model import Reference, angular_velocities, attitudes

import flapgym
from flapgym.physics import layout as L
from flapgym.physics.dynamics import sample_outputs
from flapgym.physics.kinematics import frames
from flapgym.sim.simulate import ModelOptions, pack_insect


def outputs(insect, gait, t, x, v, options=ModelOptions()):
    out = np.zeros(L.O_LEN)
    sample_outputs(float(t), tuple(map(float, x)), tuple(map(float, v)), gait.kin(), pack_insect(insect, options), out)
    return out


def rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_spec9_check_values_at_t0(monarch):
    g = flapgym.load_gait("monarch-hover")
    o = outputs(monarch, g, 0.0, (0, 0, 0), g.v0)
    checks = {
        L.O_XDD: [3.3722677, 0, 18.424854],
        L.O_TAUR: [-9.3450241e-5, 6.7623752e-6, 2.1303080e-5],
        L.O_TAUL: [9.3450241e-5, 6.7623752e-6, -2.1303080e-5],
        L.O_TAUA: [0, 9.5951727e-6, 0],
        L.O_FR: [2.8301010e-5, 0, 1.1037733e-4],
        L.O_MR: [3.0485939e-6, 0, -1.2876753e-6],
    }
    for i, ref in checks.items():
        ref = np.array(ref)
        got = o[i : i + 3]
        nz = ref != 0
        assert np.all(np.abs(got[nz] - ref[nz]) <= 1e-6 * np.abs(ref[nz]) + 1e-12 * np.abs(ref).max()), (i, got, ref)
        assert np.all(np.abs(got[~nz]) <= 1e-12 * np.abs(ref).max())
    assert o[L.O_E] == pytest.approx(1.2257394e-5, rel=1e-6)


def _random_states(n, seed):
    rng = np.random.default_rng(seed)
    g = flapgym.load_gait("monarch-hover")
    for _ in range(n):
        yield g, rng.uniform(0, 1 / g.f), rng.normal(0, 0.5, 3)


@pytest.mark.parametrize("seed", [0, 1])
def test_newton_equals_euler_lagrange(monarch, seed):
    """eq 18 (compiled) against the x-row of eq 17 differentiated from the kinetic energy."""
    ref = Reference(monarch)
    for g, t, v in _random_states(4, seed):
        a = outputs(monarch, g, t, (0, 0, 0), v)[L.O_XDD : L.O_XDD + 3]
        assert rel(a, ref.accel_lagrange(g, t, v)) < 1e-9


def test_compiled_aero_matches_reference_both_wings(monarch):
    ref = Reference(monarch)
    for g, t, v in _random_states(6, 3):
        o = outputs(monarch, g, t, (0, 0, 0), v)
        FR, MR = ref.wing(g, t, v, "R")
        FL, ML = ref.wing(g, t, v, "L")
        assert rel(o[L.O_FR : L.O_FR + 3], FR) < 1e-12
        assert rel(o[L.O_FL : L.O_FL + 3], FL) < 1e-12
        assert rel(o[L.O_MR : L.O_MR + 3], MR) < 1e-12
        assert rel(o[L.O_ML : L.O_ML + 3], ML) < 1e-12


@pytest.mark.parametrize("frame", ["paper", "consistent"])
def test_symmetric_shortcut_equals_two_wing_evaluation(monarch, frame):
    """With v2 = 0 only the right wing is evaluated; a tiny v2 forces both: same forces."""
    opts = ModelOptions(body_rate_frame=frame)
    ref = Reference(monarch, body_rate_frame=frame)
    g = flapgym.load_gait("monarch-climb")
    for t in np.linspace(0, 1 / g.f, 7):
        v = np.array([1.2, 0.0, -0.9])
        o = outputs(monarch, g, t, (0, 0, 0), v, opts)
        FL, ML = ref.wing(g, t, v, "L")
        assert rel(o[L.O_FL : L.O_FL + 3], FL) < 1e-12
        assert rel(o[L.O_ML : L.O_ML + 3], ML) < 1e-12


def test_wing_angular_velocity_formula(monarch):
    """SPEC 1's W_R, W_L and their derivatives against Q^T dQ/dt of eqs 2-3."""
    g = flapgym.load_gait("monarch-hover")
    kin = g.kin()
    for t in np.linspace(0, 1 / g.f, 5):
        fr = frames(kin, t)
        W, WR, WL, WA = angular_velocities(g, t)
        assert np.allclose(fr[4], WR, rtol=1e-12, atol=1e-9)
        assert np.allclose(fr[7], WL, rtol=1e-12, atol=1e-9)
        assert np.allclose(fr[1], W, atol=1e-9) and np.allclose(fr[10], WA, atol=1e-9)
        R, QR, QL, QA = [np.real(M) for M in attitudes(g, t)]
        assert np.allclose(np.reshape(fr[3], (3, 3)), QR, atol=1e-14)
        assert np.allclose(np.reshape(fr[6], (3, 3)), QL, atol=1e-14)
        # angular acceleration: complex step of the angular velocity
        h = 1e-6
        WRp = np.array(frames(kin, t + h)[4])
        WRm = np.array(frames(kin, t - h)[4])
        assert np.allclose(fr[5], (WRp - WRm) / (2 * h), rtol=1e-6, atol=1e-3)


def test_lateral_velocity_stays_zero():
    for name in ("monarch-hover", "monarch-climb", "hawkmoth-hover"):
        r = flapgym.simulate(None, name, periods=2)
        assert np.all(r.v[:, 1] == 0.0) and np.all(r.x[:, 1] == 0.0)


@pytest.mark.parametrize("name", ["monarch-hover", "monarch-climb", "bumblebee-hover"])
def test_energy_balance(name):
    """dE/dt = joint power + aerodynamic power + power of the body-holding torque, pointwise.

    dE/dt by central differences of E along the integrated trajectory (dense output,
    tight tolerance); the powers are sampled at the same times."""
    r = flapgym.simulate(None, name, n_samples=4001, options=ModelOptions().tight(1e-11))
    dt = r.t[1] - r.t[0]
    dEdt = (r.E[2:] - r.E[:-2]) / (2 * dt)
    W = np.zeros_like(r.tau_B)
    from flapgym.physics.kinematics import angle_series

    W[:, 1] = angle_series(flapgym.load_gait(name).kin(), r.t)[:, 10]
    power = r.P.sum(1) + r.P_aero + np.sum(r.tau_B * W, 1)
    scale = np.max(np.abs(power))
    err = np.abs(dEdt - power[1:-1])
    # away from the (rare) instants where a blade element's lift flips (dE/dt jumps)
    assert np.median(err) < 1e-5 * scale
    assert np.quantile(err, 0.98) < 1e-3 * scale
