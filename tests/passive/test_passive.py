"""Issue 9: the passive abdomen flown, not fitted."""

import numpy as np
import pytest

import flapgym
from flapgym.passive import FITTED, SpringDamperLaw, passive_study, simulate_passive


@pytest.fixture(scope="module")
def hover():
    return passive_study("hover", wingbeats=30)


@pytest.fixture(scope="module")
def climb():
    return passive_study("climb", wingbeats=30)


def test_hover_settles_close_to_the_prescribed_undulation(hover):
    assert hover["settled"] and hover["orbit"]["status"] == 0 and hover["orbit"]["stable"]
    pt, pr = hover["passive_theta_A"], hover["prescribed_theta_A"]
    assert abs(pt["amplitude_deg"] - pr["amplitude_deg"]) < 0.1 * pr["amplitude_deg"]
    assert abs(pt["mean_deg"] - pr["mean_deg"]) < 1.0
    assert abs(hover["phase_difference_rad"]) < 0.2
    # perturbed starts reach the same periodic motion
    assert all(p["status"] == 0 and p["final_boundary_difference"] < 1e-3 for p in hover["perturbed_starts"])
    # three translation multipliers apart, five velocity-and-abdomen multipliers inside the unit circle
    assert len(hover["orbit"]["translation_multipliers"]) == 3 and len(hover["orbit"]["moduli"]) == 5


def test_hover_energy_and_power_against_prescribed_and_fixed(hover):
    c = hover["comparison"]
    # the passive flight is as cheap as the prescribed undulation and cheaper than the fixed abdomen
    assert c["passive"]["mean_power"] < c["fixed_abdomen"]["mean_power"]
    assert abs(c["passive"]["J"] / c["prescribed_undulation"]["J"] - 1) < 0.01
    # the spring-damper (positive c) takes energy out of the abdomen
    assert hover["abdomen_joint_work_per_wingbeat"] < 0


def test_climb_negative_damping_is_not_passive(climb):
    assert FITTED["climb"][1] < 0 and "negative" in climb["c_sign"]
    assert not climb["settled"] and climb["diverged_at_wingbeat"] is not None
    assert not climb["orbit"]["stable"]


def test_a_dissipative_law_for_the_climb_settles():
    k, c, t0 = FITTED["climb"]
    s = passive_study("climb", SpringDamperLaw(k, abs(c), t0), wingbeats=20, perturbations=())
    assert s["orbit"]["status"] == 0


def test_forced_passive_flight_matches_core_when_the_law_reproduces_the_torque():
    """Passive flight with the prescribed motion's own initial state: the first instant's
    torque is the spring law, and the state at t = 0 equals the core simulation's."""
    g = flapgym.load_gait("monarch-hover")
    f = simulate_passive("monarch", g, SpringDamperLaw(*FITTED["hover"]), periods=1, n_samples=11)
    r = flapgym.simulate(None, g, n_samples=11)
    assert np.allclose(f.y[0, :6], np.r_[r.x[0], r.v[0]])
    assert f.theta_A[0] == pytest.approx(r.theta_A[0])
    assert f.status == 0
