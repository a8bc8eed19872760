"""Multipliers of the live-monarch wingbeat after 4T (paper eq 31; issue 7, must show 2)."""

from __future__ import annotations

import numpy as np
import pytest

from flapgym.experiment import floquet as fq
from flapgym.experiment.kinematics import ExperimentalKinematics


@pytest.fixture(scope="module")
def fd_published():
    return fq.fd_live_multipliers(ExperimentalKinematics.published())


def test_published_multipliers_match_eq31_by_finite_differences(fd_published):
    m = fd_published.multipliers
    assert np.all(np.abs(m.imag) < 1e-12)
    np.testing.assert_allclose(m.real, fq.PAPER_MULTIPLIERS, rtol=0.05)


def test_velocity_block_decouples_lateral(fd_published):
    A = fd_published.monodromy
    # symmetric kinematics: y is decoupled from x and z (to the differencing error)
    assert np.max(np.abs(A[1, [0, 2]])) < 1e-6 and np.max(np.abs(A[[0, 2], 1])) < 1e-6
    assert fd_published.multipliers[2].real == pytest.approx(A[1, 1])


def test_reference_is_settled_after_4T(fd_published):
    k = ExperimentalKinematics.published()
    v5 = fq.reference_velocity(k, start_periods=5)
    # the flight is nearly periodic after 4T (paper Fig 12): v(5T) close to v(4T)
    assert np.max(np.abs(v5 - fd_published.v_start)) < 5e-3


def test_difference_step_insensitive(fd_published):
    m2 = fq.fd_live_multipliers(ExperimentalKinematics.published(), step=3e-5).multipliers
    np.testing.assert_allclose(m2, fd_published.multipliers, atol=1e-5)


def test_multiplier_ordering():
    A = np.array([[0.2, 0.0, 0.01], [0.0, 0.3, 0.0], [-0.05, 0.0, 0.14]])
    m = fq.velocity_multipliers(A)
    assert m[2] == pytest.approx(0.3)
    assert abs(m[0]) >= abs(m[1])


def test_stability_evaluator_agrees_with_finite_differences(fd_published):
    try:
        m = fq.live_multipliers(ExperimentalKinematics.published())
    except fq.StabilityUnavailable as e:
        pytest.skip(f"Floquet evaluator not available: {e}")
    np.testing.assert_allclose(np.sort_complex(m.multipliers), np.sort_complex(fd_published.multipliers), atol=1e-4)
    np.testing.assert_allclose(np.sort(m.multipliers.real), np.sort(fq.PAPER_MULTIPLIERS), rtol=0.05)


def test_adapter_to_the_stability_package(monkeypatch, fd_published):
    """The call into flapgym.stability, exercised with a stand-in evaluator of issue 4's interface."""
    import sys
    import types
    import warnings

    calls = []

    class Result:
        def __init__(self, A):
            self.A = A

        def to_dict(self):
            M = np.eye(6)
            M[3:, 3:] = self.A
            return {"velocity_multipliers": [[z.real, z.imag] for z in np.linalg.eigvals(self.A)],
                    "monodromy": M.tolist(), "method": "stand-in"}

    def floquet(insect, kinematics, find_orbit=False):
        calls.append(np.array(kinematics.v0))
        warnings.warn("gait is not periodic", RuntimeWarning)
        return Result(fq.fd_velocity_monodromy(kinematics, np.array(kinematics.v0), insect))

    stand_in = types.ModuleType("flapgym.stability")
    stand_in.floquet = floquet
    monkeypatch.setitem(sys.modules, "flapgym.stability", stand_in)
    m = fq.live_multipliers(ExperimentalKinematics.published())
    # the evaluator was handed the flight at 4T
    np.testing.assert_allclose(calls[0], fd_published.v_start, atol=1e-8)
    np.testing.assert_allclose(m.multipliers, fd_published.multipliers, atol=1e-6)
    assert m.method == "flapgym.stability (stand-in)"

    stand_in.floquet = lambda insect, gait: None  # an interface this module does not know
    with pytest.raises(fq.StabilityUnavailable, match="interface"):
        fq.live_multipliers(ExperimentalKinematics.published())
    del stand_in.floquet
    with pytest.raises(fq.StabilityUnavailable, match="no floquet"):
        fq.live_multipliers(ExperimentalKinematics.published())
