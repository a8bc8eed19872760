"""The paper's numbers from the shipped gaits (issue 2, must-show 3 and 4)."""

import numpy as np
import pytest

import flapgym
from flapgym import paper
from flapgym.sim.analysis import undulation_benefit

TABLE = {
    "monarch-hover": (0.0298, 0.003),
    "monarch-hover-fixed-abdomen": (0.0313, 0.003),
    "monarch-climb": (0.5870, 0.003),
    "monarch-climb-fixed-abdomen": (0.5899, 0.003),
    "hawkmoth-hover": (0.1282, 0.005),
    "bumblebee-hover": (9.436e-4, 0.005),
    "fruitfly-hover": (1.018e-6, 0.005),
}


@pytest.mark.parametrize("name", sorted(TABLE))
def test_published_J_and_periodicity(name):
    J, tol = TABLE[name]
    r = flapgym.simulate(None, name, abdomen="fixed" not in name)
    assert abs(r.J - J) <= tol * J, (r.J, J)
    assert np.max(np.abs(r.dx)) < 5e-5
    assert np.max(np.abs(r.dv)) < 1e-3


@pytest.mark.parametrize("case,k,c,tau0", [(case, *v) for case, v in paper.SPRING_DAMPER.items()])
def test_spring_damper_fit(case, k, c, tau0):
    sd = flapgym.simulate(None, f"monarch-{case}", periods=3).spring_damper()
    assert sd.k == pytest.approx(k, rel=0.01)
    assert sd.c == pytest.approx(c, rel=0.01)
    assert sd.tau_0 == pytest.approx(tau0, rel=0.01)


@pytest.mark.parametrize("case,want", [(case, v[0]) for case, v in paper.REDUCTIONS.items()])
def test_mean_power_reduction_from_undulation(case, want):
    b = undulation_benefit(case)
    assert abs(b.power_reduction_pct - want) <= 0.2
    assert b.paper_power_reduction_pct == want


def test_energy_reduction_is_what_eq20_gives_not_the_papers():
    """SPEC 9 known issue: eq 20 gives ~6.5% / ~0.5%, not the quoted 10.7% / 4.1%."""
    h, c = undulation_benefit("hover"), undulation_benefit("climb")
    assert 5.5 < h.energy_reduction_pct < 7.5 and h.paper_energy_reduction_pct == 10.7
    assert 0.0 < c.energy_reduction_pct < 1.0 and c.paper_energy_reduction_pct == 4.1


def test_known_issue_options_change_the_result_as_spec_says():
    base = flapgym.simulate(None, "monarch-hover")
    phys = flapgym.simulate(None, "monarch-hover", options=flapgym.ModelOptions(wing_centroid="physical"))
    cons = flapgym.simulate(None, "monarch-hover", options=flapgym.ModelOptions(body_rate_frame="consistent"))
    assert phys.settings["wing_centroid"] == "physical" and cons.settings["body_rate_frame"] == "consistent"
    # SPEC 3: J changes by ~16% and xddot(0) by ~38% with the physical centroid
    assert 0.10 < abs(phys.J / base.J - 1) < 0.25
    ratio = np.linalg.norm(phys.xddot[0] - base.xddot[0]) / np.linalg.norm(base.xddot[0])
    assert 0.25 < ratio < 0.5
    # SPEC 5: the consistent frame breaks periodicity (|dv| ~ 0.04 m/s)
    assert 0.01 < np.linalg.norm(cons.dv) < 0.1
