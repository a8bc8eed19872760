"""The passive-abdomen free-flight study's pieces (docs/free_flight.md): springs and verdict wording."""

from __future__ import annotations

import pytest

from flapgym import paper
from flapgym.stability.free_passive import lateral_multiplier, longitudinal_multiplier, passive_verdict, scaled_spring


def test_scaled_springs_keep_rest_angle_and_damping_ratio():
    k, c, t0 = paper.SPRING_DAMPER["climb"]
    assert scaled_spring("monarch-climb", 1.0, dissipative=False) == (k, c, t0)
    ks, cs, ts = scaled_spring("monarch-climb", 4.0)
    assert (ks, cs, ts) == (4.0 * k, 4.0 * abs(c), 4.0 * t0)
    assert ts / ks == pytest.approx(t0 / k, rel=1e-15) and cs > 0
    with pytest.raises(Exception, match="stiffness factor"):
        scaled_spring("monarch-hover", 0.0)


def _row(gait, s, pm):
    f = None if pm is None else {"moduli": [1.4, pm, 0.5], "labels": ["yaw", "pitch", "abdomen"], "stable": False}
    return {"gait": gait, "stiffness_factor": s,
            "orbit": {"converged": pm is not None, "residual": 1e-12 if pm else 3.0, "floquet": f}}


def test_verdict_compares_with_the_undulating_and_fixed_orbits():
    res = {"thorax_row": "paper", "fitted": [_row("monarch-hover", 1.0, 1.5), _row("monarch-climb", 1.0, None)],
           "best_hover": _row("monarch-hover", 4.0, 0.9), "sweep_hover": [_row("monarch-hover", 1.0, 1.5),
                                                                          _row("monarch-hover", 4.0, 0.9)]}
    ref = [{"gait": "monarch-hover", "abdomen": "undulating", "thorax_row": "paper",
            "floquet": {"moduli": [1.46], "labels": ["pitch"]}},
           {"gait": "monarch-hover", "abdomen": "fixed", "thorax_row": "virtual-work",
            "floquet": {"moduli": [9.0], "labels": ["pitch"]}}]
    text = passive_verdict(res, ref)
    assert "multiplier 1.5, pitch unstable (lateral 1.4: the orbit unstable)" in text
    assert "(4 x fit): largest longitudinal (pitch-plane) multiplier 0.9, pitch stable" in text
    assert "undulating 1.46" in text and "9" not in text.split("monarch-climb")[0].split("undulating 1.46")[1]
    assert "no periodic free orbit" in text
    # the pitch-plane block: an unstable pitch-abdomen mode labelled by its larger share still counts
    f = {"moduli": [2.0, 1.5, 1.2], "labels": ["yaw", "abdomen", "pitch"]}
    assert longitudinal_multiplier(f) == 1.5 and lateral_multiplier(f) == 2.0
