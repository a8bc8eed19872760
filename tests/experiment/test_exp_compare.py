"""Model vs experiment (paper Fig 5; issue 7, must show 3): the model climbs and flies faster."""

from __future__ import annotations

import numpy as np
import pytest

from flapgym.experiment.compare import compare_flight, speed_summary
from flapgym.experiment.kinematics import ExperimentalKinematics


@pytest.fixture(scope="module")
def published_flight(shipped_reconstruction):
    return compare_flight(shipped_reconstruction, ExperimentalKinematics.published())


def test_window_covers_five_wingbeats(published_flight):
    assert published_flight.window == pytest.approx(5 / 10.2247, abs=1e-9)
    assert published_flight.t[-1] <= published_flight.window


def test_measured_mean_velocity(published_flight):
    v = published_flight.mean_velocity_measured
    assert 1.1 < v[0] < 1.5  # forward, m/s
    assert -0.5 < v[2] < -0.25  # climbing (z down)
    assert abs(v[1]) < 0.05


def test_model_flies_and_climbs_faster_than_the_monarch(published_flight):
    s = speed_summary(published_flight)
    assert s["forward_model"] > s["forward_measured"] * 1.1
    assert s["climb_model"] > s["climb_measured"] * 1.1
    assert published_flight.mean_velocity_model[1] == 0.0


def test_fitted_kinematics_behaves_like_published(shipped_reconstruction, published_flight):
    c = compare_flight(shipped_reconstruction, shipped_reconstruction.kinematics(paper_theta_B_adjustment=True))
    np.testing.assert_allclose(c.mean_velocity_model, published_flight.mean_velocity_model, atol=0.05)
    # the windows differ slightly (5 wingbeats at the fitted vs the published frequency)
    np.testing.assert_allclose(c.mean_velocity_measured, published_flight.mean_velocity_measured, atol=1e-3)
