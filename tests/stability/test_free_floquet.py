"""Floquet of free flight in 12 tangent coordinates (issue 28, item 3)."""

from __future__ import annotations

import numpy as np
import pytest

from flapgym.stability.free_floquet import MODE_GROUPS, free_floquet, label_modes


def test_labels_follow_the_dominant_group():
    # a diagonal map in scaled coordinates: each tangent direction is its own mode
    l, f = 0.05, 10.0
    rho = np.array([1.0, 1.0, 1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1])
    M = np.diag(rho)
    w, vec, labels, shares = label_modes(M, l, f)
    assert np.allclose(np.sort(np.abs(w))[::-1], rho[3:])
    want = {0.9: "roll", 0.8: "pitch", 0.7: "yaw", 0.6: "surge", 0.5: "sideslip", 0.4: "heave",
            0.3: "roll", 0.2: "pitch", 0.1: "yaw"}
    for z, lab, s in zip(w, labels, shares):
        assert lab == want[round(abs(z), 6)] and s == pytest.approx(1.0)
    assert set(labels) == set(MODE_GROUPS)


@pytest.mark.slow
def test_segmented_monodromy_agrees_with_whole_wingbeat_central_differences():
    # the chain rule on the group (segments joined through retract/difference at the nominal
    # states) against central differences of the whole wingbeat's flow, rel 1e-12, step 1e-5
    a = free_floquet(None, "monarch-hover", segments=4)
    b = free_floquet(None, "monarch-hover", segments=1)
    assert a.status == 0 and b.status == 0
    scale = np.abs(b.monodromy).max()
    assert np.abs(a.monodromy - b.monodromy).max() <= 1e-4 * scale
    # translation invariance: the position columns are the identity's
    E = np.zeros((12, 3))
    E[:3] = np.eye(3)
    assert np.abs(a.monodromy[:, :3] - E).max() < 1e-6
    # the symmetric gait: longitudinal and lateral blocks decouple
    lon = [0, 2, 4, 6, 8, 10]
    lat = [1, 3, 5, 7, 9, 11]
    assert np.abs(a.monodromy[np.ix_(lon, lat)]).max() < 1e-6 * scale
    assert np.abs(a.monodromy[np.ix_(lat, lon)]).max() < 1e-6 * scale
    assert np.allclose(np.abs(a.multipliers), np.abs(b.multipliers), rtol=1e-4)
    assert a.body == "free" and a.body_rate_frame == "paper" and a.thorax_row == "paper"
    assert not a.stable  # the published hover gait, flown free, grows (a multiplier > 1)
