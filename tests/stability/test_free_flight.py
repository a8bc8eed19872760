"""The published gaits flown with the thorax free (issue 28, item 5, first bullet)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flapgym.sim.simulate import ModelOptions
from flapgym.stability.free_flight import fly_free, published_table, thorax_pitch


def test_thorax_pitch_is_theta_of_a_pure_pitch_and_unwraps():
    th = np.linspace(-1.0, 9.0, 400)  # past pi twice: the unwrapped angle keeps counting
    c, s = np.cos(th), np.sin(th)
    z, o = np.zeros_like(th), np.ones_like(th)
    R = np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)
    assert np.allclose(thorax_pitch(R), th, rtol=0, atol=1e-13)


@pytest.fixture(scope="module")
def hover():
    return fly_free("monarch-hover", periods=2)


def test_hover_after_one_wingbeat_is_the_check_value(hover):
    # SPEC 6b check value (Table 1 hover gait, eq 14 as printed, the paper's thorax row):
    # pitch 2.600218 rad after one wingbeat, starting on the thorax law theta_B(0) = 0.981168 rad
    assert hover["body_rate_frame"] == "paper" and hover["thorax_row"] == "paper" and hover["body"] == "free"
    assert abs(hover["pitch_0"] - 0.981168) < 1e-6
    assert abs(hover["pitch_after"]["1"] - 2.600218) < 1e-5
    assert abs(hover["omega_T"][1] - 16.68758) > 1.0  # after two wingbeats, not one: W has moved on
    # the symmetric gait flies symmetrically: no roll or yaw at all
    assert hover["lateral_max"] == 0.0
    # the law is 2 pi-periodic: theta_B back at theta_B(0) after each wingbeat
    assert abs(hover["law_pitch_after"]["1"] - hover["pitch_0"]) < 1e-12


def test_passing_vertical_is_located_on_the_pitch_series(hover):
    tv = hover["t_vertical"]
    assert tv is not None and 0.0 < tv["wingbeats"] < 1.0
    t, p = np.asarray(hover["series"]["t"]), np.asarray(hover["series"]["pitch"])
    assert abs(np.interp(tv["s"], t, p) - math.pi / 2) < 1e-9
    assert np.all(p[t < tv["s"]] < math.pi / 2)
    assert tv["wingbeats"] == pytest.approx(tv["s"] / hover["T"], rel=1e-14)


@pytest.mark.parametrize("row", ["paper", "virtual-work"])
def test_hidden_moment_is_the_free_models_holding_moment(row):
    # the moment the report averages is the external thorax moment under which the free
    # model flies the prescribed run (the compiled one the held-thorax identity uses), at
    # every sample of the prescribed wingbeat, for either thorax row
    import flapgym
    from flapgym.physics.dynamics import live_aux
    from flapgym.physics.free import _holding_moment
    from flapgym.sim.simulate import Simulator
    from flapgym.stability.free_flight import hidden_moment

    opts = ModelOptions(thorax_row=row)
    r = flapgym.simulate(None, "monarch-hover", options=opts, n_samples=41)
    kin = flapgym.load_gait("monarch-hover").kin()
    ins = Simulator("monarch", opts).ins
    tau = hidden_moment(kin, r.t, r.outputs, row)
    aux = live_aux(ins)
    y = np.zeros(21)
    for k in range(r.t.shape[0]):
        y[:3], y[3:6] = r.x[k], r.v[k]
        ref = np.asarray(_holding_moment(float(r.t[k]), y, kin, ins, aux))
        assert np.allclose(tau[k], ref, rtol=1e-12, atol=1e-18)
    if row == "virtual-work":
        assert np.array_equal(tau, r.outputs[:, 28:31])  # tau_B itself
    else:
        assert np.max(np.abs(tau - r.outputs[:, 28:31])) > 1e-6  # the root moments are not small


def test_table_has_one_row_per_case(hover):
    md = published_table([hover])
    lines = md.splitlines()
    assert len(lines) == 3 and lines[2].startswith("| monarch-hover | undulating | paper | paper | 56.2 | 149.0 |")
    assert "not reached" in lines[2]  # 5 wingbeats not flown


def test_orbit_verdict_reads_the_pitch_multipliers():
    from flapgym.stability.free_flight import orbit_verdict

    def orb(ab, pitch_mod, row="paper"):
        return {"gait": "monarch-hover", "abdomen": ab, "thorax_row": row,
                "floquet": {"moduli": [2.0, pitch_mod, 0.5], "labels": ["yaw", "pitch", "pitch"]}}

    assert "is confirmed" in orbit_verdict([orb("undulating", 1.2), orb("fixed", 1.1)])
    assert "makes it worse" in orbit_verdict([orb("undulating", 1.2), orb("fixed", 1.1)])
    assert "is refuted" in orbit_verdict([orb("undulating", 0.9), orb("fixed", 0.8)])
    # another thorax row's orbits do not stand in for the paper row's pair
    assert "not tested" in orbit_verdict([orb("undulating", 1.2, "virtual-work"), orb("fixed", 1.1)])
    assert "stable with the abdomen undulating only" in orbit_verdict([orb("undulating", 0.9), orb("fixed", 1.1)])


def test_trim_verdict_reads_the_multipliers():
    """The free trims' comparison says which orbit is stable and by how much, from the moduli given."""
    from flapgym.stability.free_flight import trim_table, trim_verdict

    def trim(ab, moduli, labels, ratio=1.03):
        return {"task": "hover", "abdomen": ab, "found": True, "J": 0.03, "J_prescribed": 0.03 / ratio,
                "J_ratio": ratio, "pitch_mean": 1.0, "pitch_amplitude": 0.2, "pitch_min": 0.8, "pitch_max": 1.2,
                "periodicity_residual": 1e-9,
                "floquet": {"moduli": moduli, "labels": labels, "stable": max(moduli) < 1.0}}

    both = trim_verdict([trim("undulating", [1.7, 0.5], ["pitch", "heave"]), trim("fixed", [1.5, 0.4], ["yaw", "pitch"])])
    assert "Both orbits are unstable" in both and "fixed-abdomen orbit's largest multiplier is smaller by 0.2" in both
    one = trim_verdict([trim("undulating", [0.9, 0.5], ["pitch", "heave"]), trim("fixed", [1.5], ["pitch"])])
    assert "Only the undulating-abdomen orbit is stable" in one
    assert "No free trim" in trim_verdict([{"task": "hover", "abdomen": "fixed", "found": False}])
    table = trim_table([{"task": "climb", "abdomen": "fixed", "found": False}])
    assert "| climb | fixed | no trim shipped: no periodic orbit found inside the paper's bounds" in table and "| hover | passive | no optimised trim: see the passive abdomen's free orbits |" in table
