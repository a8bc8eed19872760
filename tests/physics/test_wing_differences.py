"""Left-right wing differences (issue 29, item 1): identities of their kinematics and flight.

A difference d of phi_m, phi_0, theta_0 or psi_0 flies the right wing at value + d/2 and the
left at value - d/2 (docs/model.md, Kinematics). Every assertion is an identity: each wing's
attitude equals that of a symmetric gait with its own values; the mirror image of a gait
(d -> -d) flies the mirror image of its flight; the general two-wing path equals the symmetric
shortcuts where both apply; the bounds follow from Table 1 per wing; a larger right stroke
rolls the body to its left (the sign derived in :func:`test_larger_right_stroke_rolls_left`).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import flapgym
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import DIFF_NAMES, Gait, kin_rows, load_gait
from flapgym.model.insect import load_insect
from flapgym.physics import layout as L
from flapgym.physics.kinematics import angles_of, frames_of
from flapgym.physics.so3 import logm_so3
from flapgym.sim.free import initial_free_state, state_parts
from flapgym.sim.simulate import ModelOptions, Simulator

HOVER = load_gait("monarch-hover")
DIFFS = {"dphi_m": 0.06, "dphi_0": -0.01, "dtheta_0": 0.05, "dpsi_0": 0.02}
M = np.diag([1.0, -1.0, 1.0])


def test_differences_default_zero_and_pack_at_the_end():
    assert HOVER.symmetric and np.all(HOVER.diffs() == 0.0)
    assert "dphi_m" not in HOVER.to_dict()  # a symmetric gait's file keeps the paper's keys
    k0 = kin_rows(HOVER.params())
    assert k0.shape == (L.KIN_LEN,) and np.array_equal(HOVER.kin(), k0)
    g = HOVER.replace(**DIFFS)
    k = g.kin()
    assert np.array_equal(k[:L.K_DPHI_M], k0[:L.K_DPHI_M])
    assert list(k[L.K_DPHI_M:L.K_DPSI_0 + 1]) == [DIFFS[n] for n in DIFF_NAMES]
    back = Gait.from_dict(g.to_dict())
    assert back == g and not back.symmetric
    assert g.wing("right")["phi_m"] == HOVER.phi_m + 0.03 and g.wing("left")["theta_0"] == HOVER.theta_0 - 0.025


def test_bounds_hold_for_each_wing():
    """The interval of a difference is where both wings keep Table 1 (theta_0: |theta_0 +- d/2|
    <= pi/6) and the psi constraint (|psi_m| + |psi_0 +- d/2| <= pi/36); outside it the error
    names the difference and the interval."""
    f_n = load_insect("monarch").f_n
    lo, hi = HOVER.difference_range("dtheta_0")
    assert hi == pytest.approx(2 * (math.pi / 6 - HOVER.theta_0), abs=1e-12) and lo == pytest.approx(-hi, abs=1e-12)
    lo, hi = HOVER.difference_range("dpsi_0")
    edge = 2 * (math.pi / 36 - abs(HOVER.psi_m) - abs(HOVER.psi_0))
    assert hi == pytest.approx(edge, abs=1e-12) and lo == pytest.approx(-edge, abs=1e-12)
    assert HOVER.replace(dtheta_0=0.99 * hi).violations(f_n) == []
    assert HOVER.replace(dpsi_0=0.99 * edge).violations(f_n) == []
    msg = HOVER.replace(dpsi_0=1.01 * edge).violations(f_n)
    assert len(msg) == 1 and msg[0].startswith("gait.dpsi_0 = ") and f"[{-edge:.6g}, {edge:.6g}]" in msg[0]
    assert "right |psi_m| + |psi_0|" in msg[0]  # psi_0 > 0: the right wing (psi_0 + d/2) is the one out
    with pytest.raises(FlapgymValueError, match=r"gait\.dtheta_0 = .* must lie in \[-0\.71"):
        flapgym.simulate("monarch", HOVER.replace(dtheta_0=-0.8))
    assert HOVER.replace(dtheta_0=-0.8).constraint_violation(f_n) == pytest.approx(
        HOVER.theta_0 + 0.4 - math.pi / 6, abs=1e-12)


def test_each_wing_flies_its_own_symmetric_gait():
    """The right wing of a gait with differences is the right wing of the symmetric gait with
    the values + d/2, its left wing the left wing of the one with values - d/2 (attitude, rate,
    acceleration), at any time; thorax and abdomen unchanged."""
    g = HOVER.replace(**DIFFS)
    right = HOVER.replace(**{p: v for p, v in g.wing("right").items()})
    left = HOVER.replace(**{p: v for p, v in g.wing("left").items()})
    for t in np.linspace(0.0, HOVER.T, 7):
        fr, fr_r, fr_l = frames_of(g.kin(), t), frames_of(right.kin(), t), frames_of(left.kin(), t)
        for i in (3, 4, 5):
            assert np.allclose(fr[i], fr_r[i], rtol=0, atol=1e-12), i
        for i in (6, 7, 8):
            assert np.allclose(fr[i], fr_l[i], rtol=0, atol=1e-12), i
        for i in (0, 1, 2, 9, 10, 11):
            assert np.array_equal(fr[i], frames_of(HOVER.kin(), t)[i])


def _fly(model, gait, y0, periods=1, rtol=None):
    sim = Simulator("monarch", ModelOptions(body="free") if model.startswith("free") else ModelOptions(), rtol=rtol)
    kin = gait.kin()
    if model in ("passive", "free-passive"):  # a soft spring on the free abdomen pitch (any law: the identities hold for each)
        kin[L.K_SPRING_K] = 1e-4
    T = gait.T
    st, yT, ye, _ = sim.flow(kin, y0, 0.0, periods * T, model=model, t_eval=np.linspace(0.0, periods * T, 21))
    assert st == 0
    return yT, ye


def _start(model, gait):
    if model == "free-passive":  # the abdomen starting on the gait's law
        return initial_free_state(gait.kin(), (0.0, 0.0, 0.0), gait.v0, passive=True)
    if model == "free":
        return initial_free_state(gait.kin(), (0.0, 0.0, 0.0), gait.v0)
    if model == "passive":  # the abdomen starting on the gait's law
        return np.r_[0.0, 0.0, 0.0, gait.v0, angles_of(gait.kin(), 0.0)[12:14]]
    return np.r_[0.0, 0.0, 0.0, gait.v0]


@pytest.mark.parametrize("model", ["prescribed", "passive", "free", "free-passive"])
def test_mirrored_gaits_fly_mirrored_flights(model):
    """d and -d: lateral position and velocity (and for the free thorax roll and yaw: M R M,
    W1, W3) opposite, longitudinal equal to round-off, along the whole flight."""
    a = HOVER.replace(**DIFFS)
    b = HOVER.replace(**{k: -v for k, v in DIFFS.items()})
    _, ya = _fly(model, a, _start(model, a))
    _, yb = _fly(model, b, _start(model, b))
    if model.startswith("free"):
        pa, pb = state_parts(ya), state_parts(yb)
        sx = np.abs(pa["x"]).max()
        assert np.abs(pa["x"][:, 1]).max() > 1e-5  # the flight is not symmetric
        assert np.allclose(pa["x"] * [1, -1, 1], pb["x"], rtol=0, atol=1e-10 * sx)
        assert np.allclose(pa["v"] * [1, -1, 1], pb["v"], rtol=0, atol=1e-10 * np.abs(pa["v"]).max())
        assert np.allclose(M @ pa["R"] @ M, pb["R"], rtol=0, atol=1e-10)
        assert np.allclose(pa["omega"] * [-1, 1, -1], pb["omega"], rtol=0, atol=1e-10 * np.abs(pa["omega"]).max())
        assert np.abs(pa["omega"][:, 0]).max() > 1e-3 and np.abs(pa["omega"][:, 2]).max() > 1e-3
    else:
        s = np.abs(ya).max(axis=0)
        assert np.abs(ya[:, 4]).max() > 1e-4
        odd = np.ones(ya.shape[1])
        odd[[1, 4]] = -1.0  # y, ydot (the passive abdomen pitch is even)
        assert np.allclose(ya * odd, yb, rtol=0, atol=1e-10 * s.max())


@pytest.mark.parametrize("model", ["prescribed", "passive", "free"])
def test_two_wing_path_equals_the_symmetric_shortcuts(model):
    """A difference of 1e-300 rad changes no angle, but switches the symmetric shortcuts off
    (both wings evaluated, all their lift switches watched and located): at rel 1e-10 the
    flight agrees with the shortcut one to the integrator's tolerance, and stays symmetric to
    round-off."""
    tiny = HOVER.replace(dphi_m=1e-300)
    assert not tiny.symmetric
    y_s, _ = _fly(model, HOVER, _start(model, HOVER), rtol=1e-10)
    y_t, _ = _fly(model, tiny, _start(model, tiny), rtol=1e-10)
    v = np.abs(y_s[3:6]).max()
    assert np.abs(y_t[3:6] - y_s[3:6]).max() <= 1e-8 * v
    assert np.abs(y_t[0:3] - y_s[0:3]).max() <= 1e-8 * v * HOVER.T
    assert abs(y_t[4]) <= 1e-14 * v and y_s[4] == 0.0
    if model == "free":
        p_s, p_t = state_parts(y_s), state_parts(y_t)
        assert np.abs(p_t["R"] - p_s["R"]).max() <= 1e-8
        assert np.abs(p_t["omega"] - p_s["omega"]).max() <= 1e-8 * np.abs(p_s["omega"]).max()


def test_larger_right_stroke_rolls_left():
    """Sign: the right wing sits at +e2 (NED: y right). A larger right stroke amplitude makes
    more aerodynamic force on the right wing; its mean is the weight support, upward (-e3
    inertial), applied at r = (0, y > 0, 0) from the thorax, so the extra moment is
    r x (-dF e3) = -y dF e1: negative about the inertial forward axis, the right side rising
    (the body rolls to its left). From the prescribed start of the thorax law, over the first
    half wingbeat (before the open-loop body pitches away), the attitude of the d > 0 flight
    relative to the symmetric one, log(R_d R_0^T) (inertial frame), has a negative first
    component, and its lateral velocity a sign that we only check is mirrored above."""
    base = HOVER
    right = HOVER.replace(dphi_m=0.05)
    y0 = _start("free", base)
    sim = Simulator("monarch", ModelOptions(body="free"))
    for frac in (0.25, 0.5):
        _, y_b, _, _ = sim.flow(base.kin(), y0, 0.0, frac * base.T, model="free")
        _, y_r, _, _ = sim.flow(right.kin(), y0, 0.0, frac * base.T, model="free")
        Rb, Rr = state_parts(y_b)["R"], state_parts(y_r)["R"]
        rot = logm_so3(Rr @ Rb.T)
        assert rot[0] < 0.0, (frac, rot)


def test_cli_simulate_flies_the_differences(capsys):
    """``flapgym simulate --dphi-m`` flies the gait with that difference (the API's numbers) and
    says so in its settings."""
    import json

    from flapgym.cli import main

    assert main(["simulate", "--gait", "monarch-hover", "--dphi-m", "0.05", "--samples", "11", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    api = flapgym.simulate("monarch", HOVER.replace(dphi_m=0.05), n_samples=11)
    assert d["settings"]["wing_differences"] == {"dphi_m": 0.05, "dphi_0": 0.0, "dtheta_0": 0.0, "dpsi_0": 0.0}
    assert d["v_T"] == api.v_T.tolist() and d["v_T"][1] != 0.0
    assert "wing_differences" not in flapgym.simulate("monarch", "monarch-hover", n_samples=11).settings
