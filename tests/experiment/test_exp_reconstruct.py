"""The section 2.4 pipeline: the shipped trial against the paper's figures, and exact
recovery of known kinematics from synthetic markers (issue 7, must show 1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flapgym.experiment.kinematics import PUBLISHED_DEG, PAPER_THETA_B_OFFSET_DEG, PAPER_THETA_B_SCALE
from flapgym.experiment.mocap import MocapRecord
from flapgym.experiment.reconstruct import (
    _rot_y, _rot_z, capture_to_ned, estimate_frequency, fit_fourier, reconstruct, stroke_plane, wing_euler,
)

D = math.pi / 180


# ---- the shipped trial vs the paper --------------------------------------------------
def test_stroke_plane_angle(shipped_reconstruction):
    assert abs(math.degrees(shipped_reconstruction.beta) - 25.42) < 0.5


def test_yaw_offset_is_estimated_near_paper(shipped_reconstruction):
    # the paper removes 7.77 deg; flapgym estimates it from the stroke-plane normal
    assert abs(math.degrees(shipped_reconstruction.yaw_offset) - 7.77) < 1.0


def test_flapping_frequency(shipped_reconstruction):
    assert abs(shipped_reconstruction.f - 10.2) < 0.1
    assert shipped_reconstruction.wingbeats > 4.9


@pytest.mark.parametrize("angle", ["phi", "theta"])
def test_first_harmonics_within_10_percent(shipped_reconstruction, angle):
    s = shipped_reconstruction.fits[angle].to_dict()
    _, an, bn, _ = PUBLISHED_DEG[angle]
    assert s["AN"][0] == pytest.approx(an[0], rel=0.10)
    assert s["BN"][0] == pytest.approx(bn[0], rel=0.10)


def test_other_series_near_paper(shipped_reconstruction):
    fits = {k: s.to_dict() for k, s in shipped_reconstruction.fits.items()}
    assert len(fits["phi"]["AN"]) == 5 and len(fits["theta"]["AN"]) == 5
    assert fits["psi"]["multiple"] == 2 and len(fits["psi"]["AN"]) == 1
    for k in ("psi", "theta_A"):
        a0, an, bn, _ = PUBLISHED_DEG[k]
        assert fits[k]["A0"] == pytest.approx(a0, abs=0.5)
        assert math.hypot(fits[k]["AN"][0], fits[k]["BN"][0]) == pytest.approx(math.hypot(an[0], bn[0]), rel=0.1)
    # SPEC 10's theta_B row is the fit with mean -3 deg and harmonic x1.3: undo that and compare
    a0, an, bn, _ = PUBLISHED_DEG["theta_B"]
    assert fits["theta_B"]["A0"] == pytest.approx(a0 - PAPER_THETA_B_OFFSET_DEG, abs=0.5)
    amp = math.hypot(an[0], bn[0]) / PAPER_THETA_B_SCALE
    assert math.hypot(fits["theta_B"]["AN"][0], fits["theta_B"]["BN"][0]) == pytest.approx(amp, rel=0.05)


def test_attitudes_are_rotations(shipped_reconstruction):
    r = shipped_reconstruction
    for Q in (r.R, r.Q_A, r.Q_R, r.Q_L):
        np.testing.assert_allclose(np.einsum("nji,njk->nik", Q, Q), np.broadcast_to(np.eye(3), Q.shape), atol=1e-12)
        np.testing.assert_allclose(np.linalg.det(Q), 1.0, atol=1e-12)
    # no roll: the body's second axis is horizontal
    np.testing.assert_allclose(r.R[:, 2, 1], 0.0, atol=1e-12)


def test_flight_is_along_x_in_ned(shipped_reconstruction):
    r = shipped_reconstruction
    dx = r.x[-1] - r.x[0]
    assert dx[0] > 0.5 and abs(dx[1]) < 0.02  # forward along x (the T1 line), m
    assert dx[2] < -0.1  # climbing: z is down
    assert r.info["tip_markers"] == {"R": "RW2", "L": "LW2"}


# ---- synthetic captures with known kinematics -----------------------------------------
def _euler_Q(phi, theta, psi, beta, side):
    Rx = lambda a: np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])  # noqa: E731
    if side == "R":
        return _rot_y(beta) @ Rx(phi) @ _rot_z(-psi) @ _rot_y(theta)
    return _rot_y(beta) @ Rx(-phi) @ _rot_z(psi) @ _rot_y(theta)


def test_euler_round_trip():
    rng = np.random.default_rng(3)
    beta = 0.4
    ang = rng.uniform([-1.2, -0.9, -0.3], [1.2, 0.9, 0.3], size=(50, 3))
    for side in "RL":
        Q = np.stack([_euler_Q(*a, beta, side) for a in ang])
        phi, theta, psi = wing_euler(Q, beta, side)
        np.testing.assert_allclose(np.column_stack([phi, theta, psi]), ang, atol=1e-12)


def test_stroke_plane_recovers_beta_and_yaw():
    n = 400
    t = np.linspace(0, 1, n, endpoint=False)
    phi = 1.0 * np.cos(2 * math.pi * t)
    beta, yaw = 0.45, 0.12
    Z = _rot_z(-yaw)
    QR = np.stack([Z @ _euler_Q(p, 0.3, 0.0, beta, "R") for p in phi])
    QL = np.stack([Z @ _euler_Q(p, 0.3, 0.0, beta, "L") for p in phi])
    sp = stroke_plane(QR, QL)
    assert sp["beta"] == pytest.approx(beta, abs=1e-12)
    assert sp["yaw"] == pytest.approx(yaw, abs=1e-12)


def test_fourier_fit_and_frequency_exact_on_clean_series():
    t = np.arange(120) / 200.0
    f = 9.7
    y = 0.1 + 0.8 * np.cos(2 * math.pi * f * t) - 0.2 * np.sin(2 * math.pi * f * t) + 0.05 * np.cos(6 * math.pi * f * t)
    assert estimate_frequency(t, y) == pytest.approx(f, rel=1e-6)
    s = fit_fourier(t, y, f, 5)
    assert s.A0 == pytest.approx(0.1, abs=1e-10)
    np.testing.assert_allclose(s.AN, [0.8, 0, 0.05, 0, 0], atol=1e-9)
    np.testing.assert_allclose(s.BN, [-0.2, 0, 0, 0, 0], atol=1e-9)


def _synthetic_capture(f=9.8, beta=0.42, yaw=0.09, heading=2.2, n_beats=4, rate=400.0, psi_scale=1.0):
    """Markers of a monarch-like flier with known Fourier kinematics, in a z-up capture frame."""
    t = np.arange(int(round(n_beats * rate / f)) + 1) / rate
    w = 2 * math.pi * f
    phi = -0.05 + 1.0 * np.cos(w * t) - 0.1 * np.sin(w * t) + 0.05 * np.cos(2 * w * t)
    theta = -0.1 + 0.4 * np.cos(w * t) + 0.5 * np.sin(w * t) + 0.1 * np.cos(3 * w * t)
    psi = psi_scale * (0.04 * np.cos(2 * w * t) - 0.03 * np.sin(2 * w * t))
    thB = 0.3 + 0.02 * np.cos(w * t) + 0.15 * np.sin(w * t)
    thA = 0.3 - 0.2 * np.cos(w * t) - 0.07 * np.sin(w * t)
    x = np.column_stack([1.2 * t, 0 * t, -0.4 * t - 0.02 * np.sin(w * t)])  # NED, along x
    wing_pts = {"1": [0.012, 0.03, 0.0], "2": [0.0, 0.052, 0.0], "3": [-0.016, 0.036, 0.0]}
    ned: dict[str, np.ndarray] = {k: np.empty((len(t), 3)) for k in
                                  ["T1", "T2", "A1", "A2"] + [f"{s}W{i}" for s in "RL" for i in "123"]}
    Zm = _rot_z(-yaw)
    Dm = np.diag([1.0, -1.0, 1.0])
    for k in range(len(t)):
        R = _rot_y(thB[k])
        QA = _rot_y(thA[k])
        ned["T1"][k] = x[k] + R @ [0.0018, 0, 0]
        ned["T2"][k] = x[k] - R @ [0.0018, 0, 0]
        ned["A1"][k] = ned["T2"][k] + R @ QA @ [-0.02, 0.0005, 0.001]
        ned["A2"][k] = ned["T2"][k] + R @ QA @ [-0.024, -0.0005, -0.001]
        QR = Zm @ _euler_Q(phi[k], theta[k], psi[k], beta, "R")
        QL = Zm @ _euler_Q(phi[k], theta[k], psi[k], beta, "L")
        for i, p in wing_pts.items():
            ned[f"RW{i}"][k] = x[k] + R @ QR @ p
            ned[f"LW{i}"][k] = x[k] + R @ QL @ (Dm @ p)
    # to a z-up capture frame, heading rotated and offset
    F = np.diag([1.0, -1.0, -1.0])
    C = _rot_z(heading) @ F
    off = np.array([0.3, -0.2, 0.5])
    cap = {k: v @ C.T + off for k, v in ned.items()}
    truth = dict(f=f, beta=beta, yaw=yaw, phi=phi, theta=theta, psi=psi, theta_B=thB, theta_A=thA, x=x)
    return MocapRecord(t=t, markers=cap, source="synthetic"), truth


def test_synthetic_capture_without_deviation_is_recovered_exactly():
    rec, truth = _synthetic_capture(psi_scale=0.0)
    r = reconstruct(rec)
    assert r.beta == pytest.approx(truth["beta"], abs=1e-9)
    assert r.yaw_offset == pytest.approx(truth["yaw"], abs=1e-9)
    assert r.f == pytest.approx(truth["f"], rel=1e-5)
    for k in ("phi", "theta", "psi", "theta_B", "theta_A"):
        np.testing.assert_allclose(r.angles[k], truth[k], atol=1e-9, err_msg=k)
    for k in ("phi", "theta", "psi"):
        np.testing.assert_allclose(r.right[k], r.left[k], atol=1e-9)
    np.testing.assert_allclose(r.x - r.x[0], truth["x"] - truth["x"][0], atol=1e-9)
    s = r.fits["theta"]
    assert s.AN[0] == pytest.approx(0.4, abs=1e-5) and s.BN[0] == pytest.approx(0.5, abs=1e-5)
    assert s.AN[2] == pytest.approx(0.1, abs=1e-5)
    assert r.fits["theta_B"].BN[0] == pytest.approx(0.15, abs=1e-5)
    assert r.fits["theta_A"].AN[0] == pytest.approx(-0.2, abs=1e-5)


def test_synthetic_capture_with_deviation():
    # A deviation psi correlated with an asymmetric flapping tilts the least-squares stroke
    # plane slightly (a property of the paper's method): beta comes out ~0.2 deg high here.
    rec, truth = _synthetic_capture()
    r = reconstruct(rec)
    assert r.beta == pytest.approx(truth["beta"], abs=0.5 * D)
    assert r.yaw_offset == pytest.approx(truth["yaw"], abs=1e-6)
    for k in ("phi", "theta", "psi"):
        np.testing.assert_allclose(r.angles[k], truth[k], atol=0.5 * D, err_msg=k)
    p = r.fits["psi"]
    assert p.multiple == 2 and p.AN[0] == pytest.approx(0.04, abs=0.2 * D) and p.BN[0] == pytest.approx(-0.03, abs=0.2 * D)


def test_ned_transform_puts_t1_line_on_x():
    rec, _ = _synthetic_capture()
    mk, frame = capture_to_ned(rec.markers)
    d = mk["T1"][-1] - mk["T1"][0]
    assert abs(d[1]) < 1e-12 and d[0] > 0
    np.testing.assert_allclose(mk["T1"][0], 0.0, atol=1e-15)
    assert mk["T1"][-1][2] < 0  # climbing flight goes to negative z (down axis)
