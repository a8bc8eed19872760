"""Floquet of free flight with the passive abdomen in 14 tangent coordinates (issue 28, items 1, 3)."""

from __future__ import annotations

import numpy as np
import pytest

from flapgym.sim.simulate import ModelOptions
from flapgym.stability.free_floquet import ABDOMEN_GROUP, MODE_GROUPS, free_floquet, label_modes


def test_labels_with_the_abdomen():
    # a diagonal map in scaled coordinates: each tangent direction its own mode, the last two the abdomen's
    l, f = 0.05, 10.0
    rho = np.array([1.0, 1.0, 1.0, 0.95, 0.9, 0.85, 0.8, 0.75, 0.7, 0.65, 0.6, 0.55, 0.5, 0.45])
    w, vec, labels, shares = label_modes(np.diag(rho), l, f)
    assert vec.shape == (14, 11) and len(labels) == 11
    want = {0.95: "roll", 0.9: "pitch", 0.85: "yaw", 0.8: "surge", 0.75: "sideslip", 0.7: "heave", 0.65: "roll",
            0.6: "pitch", 0.55: "yaw", 0.5: "abdomen", 0.45: "abdomen"}
    for z, lab, s in zip(w, labels, shares):
        assert lab == want[round(abs(z), 6)] and s == pytest.approx(1.0)
    assert set(labels) == set(MODE_GROUPS) | {"abdomen"} and ABDOMEN_GROUP == (12, 13)


@pytest.mark.parametrize("frame", ["paper", "consistent"])
def test_segmented_monodromy_agrees_with_whole_wingbeat_central_differences(frame):
    # the chain rule on the group with the abdomen's two coordinates appended, against central
    # differences of the whole wingbeat's flow (rel 1e-12, step 1e-5), at 1e-4
    opts = ModelOptions(body_rate_frame=frame)
    a = free_floquet(None, "monarch-hover", abdomen="passive", segments=4, options=opts)
    b = free_floquet(None, "monarch-hover", abdomen="passive", segments=1, options=opts)
    assert a.status == 0 and b.status == 0
    assert a.monodromy.shape == (14, 14)
    scale = np.abs(b.monodromy).max()
    assert np.abs(a.monodromy - b.monodromy).max() <= 1e-4 * scale
    E = np.zeros((14, 3))
    E[:3] = np.eye(3)
    assert np.abs(a.monodromy[:, :3] - E).max() < 1e-6  # translation invariance
    lon = [0, 2, 4, 6, 8, 10, 12, 13]  # the abdomen's pitch is longitudinal
    lat = [1, 3, 5, 7, 9, 11]
    assert np.abs(a.monodromy[np.ix_(lon, lat)]).max() < 1e-6 * scale
    assert np.abs(a.monodromy[np.ix_(lat, lon)]).max() < 1e-6 * scale
    assert a.abdomen == "passive" and a.body_rate_frame == frame and a.spring is not None
    assert len(a.multipliers) == 11 and "abdomen" in a.labels
