"""The paper's exponents (eqs 27-30, SPEC 9) and its undulation conclusion (issue 4, must show 2-3)."""

from __future__ import annotations

import numpy as np
import pytest
from stab_helpers import evaluate

from flapgym.stability import PAPER_EXPONENTS


CASES = ["monarch-hover", "monarch-hover-fixed-abdomen", "monarch-climb", "monarch-climb-fixed-abdomen"]
SPEC9_SLOWEST = {"monarch-hover": -2.7314, "monarch-hover-fixed-abdomen": -2.7176,
                 "monarch-climb": -7.2374, "monarch-climb-fixed-abdomen": -6.6876}


@pytest.mark.parametrize("find_orbit", [False, True], ids=["published", "orbit"])
@pytest.mark.parametrize("gait", CASES)
def test_exponents_within_3_percent(gait, find_orbit):
    r = evaluate("monarch", gait, find_orbit=find_orbit)
    assert r.status == 0, r.message
    mu = r.exponents[3:].real
    np.testing.assert_allclose(mu, PAPER_EXPONENTS[gait], rtol=0.03)
    assert r.slowest_exponent == pytest.approx(SPEC9_SLOWEST[gait], rel=0.03)
    assert r.stable


@pytest.mark.parametrize("find_orbit", [False, True], ids=["published", "orbit"])
@pytest.mark.parametrize("flight", ["hover", "climb"])
def test_undulation_makes_the_slowest_mode_faster(flight, find_orbit):
    und = evaluate("monarch", f"monarch-{flight}", find_orbit=find_orbit)
    fix = evaluate("monarch", f"monarch-{flight}-fixed-abdomen", find_orbit=find_orbit)
    assert und.slowest_exponent < fix.slowest_exponent


def test_same_gait_without_undulation():
    """The hover gait itself with theta_Am = 0 (not the separately optimised fixed-abdomen gait)."""
    und = evaluate("monarch", "monarch-hover", find_orbit=True)
    fix = evaluate("monarch", "monarch-hover", find_orbit=True, abdomen=False)
    assert fix.status == 0 and np.isfinite(fix.slowest_exponent)
    assert und.settings["abdomen"] and not fix.settings["abdomen"]
