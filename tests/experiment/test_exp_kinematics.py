"""ExperimentalKinematics: SPEC 10's series through the compiled kinematics, and the simulator interface."""

from __future__ import annotations

import math

import numpy as np
import pytest

import flapgym
from flapgym.errors import FlapgymValueError
from flapgym.experiment.kinematics import ANGLE_NAMES, PUBLISHED_DEG, ExperimentalKinematics, FourierSeries
from flapgym.physics import layout as L
from flapgym.physics.kinematics import angle_series

T = np.linspace(0.0, 0.5, 37)


def spec10(name: str, t: np.ndarray, f: float = 10.2247) -> np.ndarray:
    """SPEC 10's series written out, degrees: A0 + sum AN_q cos(2 pi q m f t) + BN_q sin(...)."""
    a0, an, bn, m = PUBLISHED_DEG[name]
    y = np.full_like(t, a0)
    for q, (a, b) in enumerate(zip(an, bn), start=1):
        y += a * np.cos(2 * math.pi * q * m * f * t) + b * np.sin(2 * math.pi * q * m * f * t)
    return y


def test_published_scalars():
    k = ExperimentalKinematics.published()
    assert k.f == 10.2247
    assert math.degrees(k.beta) == pytest.approx(25.4292)
    assert k.v0 == (1.0, 0.0, -0.3)
    assert k.psi.multiple == 2 and k.phi.n_harmonics == 5 and k.theta_A.n_harmonics == 1


def test_published_kin_reproduces_spec10_series():
    k = ExperimentalKinematics.published()
    a = angle_series(k.kin(), T)  # the compiled path the simulator uses
    for j, name in enumerate(ANGLE_NAMES):
        np.testing.assert_allclose(np.degrees(a[:, 3 * j]), spec10(name, T), rtol=0, atol=1e-10, err_msg=name)


def test_spot_values_of_spec10():
    k = ExperimentalKinematics.published()
    # at t = 0 every series is A0 + sum AN
    for name in ANGLE_NAMES:
        a0, an, _, _ = PUBLISHED_DEG[name]
        assert math.degrees(getattr(k, name)(0.0, k.f)) == pytest.approx(a0 + sum(an), abs=1e-12)
    assert math.degrees(k.phi(0.0, k.f)) == pytest.approx(59.2780611, abs=1e-7)
    assert math.degrees(k.theta_A(0.0, k.f)) == pytest.approx(4.1282947, abs=1e-7)


def test_compiled_derivatives_match_numpy_and_differences():
    k = ExperimentalKinematics.published()
    a = angle_series(k.kin(), T)
    h = 1e-6
    for j, name in enumerate(ANGLE_NAMES):
        s = getattr(k, name)
        np.testing.assert_allclose(a[:, 3 * j + 1], s(T, k.f, 1), rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(a[:, 3 * j + 2], s(T, k.f, 2), rtol=1e-12, atol=1e-7)
        fd = (s(T + h, k.f) - s(T - h, k.f)) / (2 * h)
        np.testing.assert_allclose(s(T, k.f, 1), fd, rtol=1e-6, atol=1e-6)


def test_kin_layout():
    k = ExperimentalKinematics.published().kin()
    assert k.shape == (L.KIN_LEN,)
    assert k[L.K_KIND] == L.KIND_FOURIER
    b = L.FOURIER_BASE + 2 * L.FOURIER_STRIDE  # psi
    assert k[b] == 2 and k[b + 1] == 1
    assert math.degrees(k[b + 3]) == pytest.approx(-2.0631607)
    assert math.degrees(k[b + 8]) == pytest.approx(-2.6015894)


def test_without_abdomen_holds_mean():
    k = ExperimentalKinematics.published().without_abdomen()
    np.testing.assert_allclose(np.degrees(k.theta_A(T, k.f)), 17.3417, atol=1e-12)
    assert k.phi == ExperimentalKinematics.published().phi


def test_dict_round_trip():
    k = ExperimentalKinematics.published()
    d = k.to_dict()
    assert d["fourier"]["theta"]["AN"][0] == pytest.approx(24.0863054)
    k2 = ExperimentalKinematics.from_dict(d)
    np.testing.assert_allclose(k2.kin(), k.kin(), rtol=1e-15, atol=1e-15)


def test_from_fit_with_paper_theta_B_adjustment(shipped_reconstruction):
    raw = shipped_reconstruction.kinematics()
    adj = shipped_reconstruction.kinematics(paper_theta_B_adjustment=True)
    assert math.degrees(adj.theta_B.A0 - raw.theta_B.A0) == pytest.approx(-3.0)
    assert adj.theta_B.BN[0] / raw.theta_B.BN[0] == pytest.approx(1.3)
    assert adj.f == shipped_reconstruction.f and adj.beta == shipped_reconstruction.beta
    assert adj.phi == raw.phi


def test_bad_series_are_rejected():
    with pytest.raises(FlapgymValueError, match="at most 5 harmonics"):
        FourierSeries(0.0, (0.0,) * 6, (0.0,) * 6)
    with pytest.raises(FlapgymValueError, match="same length"):
        FourierSeries(0.0, (0.0, 1.0), (0.0,))
    with pytest.raises(FlapgymValueError, match="positive integer"):
        FourierSeries(0.0, (1.0,), (0.0,), multiple=1.5)
    with pytest.raises(FlapgymValueError, match="finite"):
        FourierSeries(float("nan"), (1.0,), (0.0,))
    with pytest.raises(FlapgymValueError, match="f must be > 0"):
        ExperimentalKinematics.published().replace(f=0.0)


def test_simulates_like_a_gait():
    k = ExperimentalKinematics.published()
    r = flapgym.simulate("monarch", k, periods=5, n_samples=51, check_bounds=False)
    assert r.success
    assert r.settings["kinematics"] == "ExperimentalKinematics"
    np.testing.assert_array_equal(r.v[:, 1], 0.0)  # symmetric kinematics: no lateral motion
    np.testing.assert_allclose(r.v[0], [1.0, 0.0, -0.3])
    ra = flapgym.simulate("monarch", k, periods=1, n_samples=51, check_bounds=False, abdomen=False)
    assert ra.success and not np.allclose(ra.x_T, flapgym.simulate("monarch", k, periods=1, n_samples=51,
                                                                     check_bounds=False).x_T)
