"""A periodic free-thorax orbit of the published hover wing motion (issue 28, items 3 and 4)."""

from __future__ import annotations

import numpy as np
import pytest

from flapgym.sim.free import difference, initial_free_state
from flapgym.sim.simulate import ModelOptions, Simulator, resolve
from flapgym.stability.free_floquet import free_orbit


@pytest.mark.slow
def test_hover_wing_motion_has_a_periodic_free_orbit():
    o = free_orbit(None, "monarch-hover")
    assert o["converged"] and o["residual"] <= 1e-10 and o["body"] == "free" and o["thorax_row"] == "paper"
    # the orbit, flown again from its state by an independent run, returns attitude, velocity
    # and angular velocity after one wingbeat (12 tangent coordinates but position)
    ins, k = resolve(None, "monarch-hover")
    kin = k.kin()
    y0 = initial_free_state(kin, (0, 0, 0), o["v0"], np.asarray(o["R0"]), o["omega0"])
    sim = Simulator(ins, ModelOptions(body="free", rtol=1e-10))
    st, yT, _, _ = sim.flow(kin, y0, 0.0, o["T"], model="free")
    d = difference(y0, yT)
    assert st == 0 and np.max(np.abs(d[3:])) < 1e-9
    assert np.allclose(d[:3], o["drift_per_wingbeat"], rtol=0, atol=1e-12)
    assert d[1] == 0.0 and d[3] == 0.0 and d[5] == 0.0  # symmetric: no sideslip, roll or yaw
