"""Simulator.run, the one simulator entry: rows do not depend on N, wind is the air-frame run
shifted back exactly, and the wrappers (simulate, simulate_batch, wingbeat) return its numbers."""

from __future__ import annotations

import numpy as np
import pytest

import flapgym
from flapgym.errors import FlapgymValueError
from flapgym.sim.simulate import RunResult, Simulator

FIELDS = ("x_T", "v_T", "y_T", "J", "energy_integral", "torque_integral", "mean_power", "mean_energy",
          "status", "ok", "nfev", "n_steps", "n_rejected")


def _rows(n: int = 3):
    g = flapgym.load_gait("monarch-hover")
    kins = np.tile(g.kin(), (n, 1))
    kins[:, 1] *= 1.0 + 0.01 * np.arange(n)  # different frequencies: different grids
    states = np.tile(np.r_[0.0, 0.0, 0.0, g.v0], (n, 1))
    states[:, 3] += 1e-3 * np.arange(n)
    return kins, states


@pytest.mark.parametrize("outputs", [False, True])
def test_single_row_equals_its_batched_row_bit_for_bit(outputs):
    sim = Simulator("monarch", rtol=1e-6, n_samples=101)
    kins, states = _rows()
    batch = sim.run(kins, states, outputs=outputs)
    assert isinstance(batch, RunResult) and len(batch) == 3 and batch.ok.all()
    for i in range(3):
        one = sim.run(kins[i], states[i], outputs=outputs)
        for f in FIELDS:
            np.testing.assert_array_equal(getattr(one, f)[0], getattr(batch, f)[i], err_msg=f)
        if outputs:
            for f in ("t", "y", "outputs"):
                np.testing.assert_array_equal(getattr(one, f)[0], getattr(batch, f)[i], err_msg=f)
    if outputs:
        assert (batch.t[:, -1] == 1.0 / kins[:, 1]).all()


def test_wrappers_return_the_entry_numbers():
    sim = Simulator("monarch")
    g = flapgym.load_gait("monarch-climb")
    y0 = np.r_[0.0, 0.0, 0.0, g.v0]
    r = sim.run(g.kin(), y0, outputs=True)
    w = flapgym.simulate("monarch", g)
    assert w.J == r.J[0] and (w.x_T == r.x_T[0]).all() and w.nfev == r.nfev[0]
    np.testing.assert_array_equal(w.tau_A, r.series("tau_A")[0])
    np.testing.assert_array_equal(w.E, r.series("E")[0])
    d = sim.wingbeat(g.kin(), y0)
    assert d["J"] == r.J[0] and (d["y"] == r.y[0]).all()
    b = flapgym.simulate_batch("monarch", g.kin()[None], np.asarray(g.v0)[None])
    assert b.J[0] == r.J[0]
    assert round(float(r.J[0]), 3) == 0.587  # paper Table 1


def test_wind_equals_the_air_frame_flight_shifted_and_the_env():
    """The env's wind numbers (flapgym/envs/engine.py) come out of the entry unchanged."""
    from flapgym.envs.engine import FlightEngine

    wind = np.array([0.3, 0.0, -0.1])
    eng = FlightEngine("monarch-hover", wind=tuple(wind))
    eng.reset_rows([0], [np.random.default_rng(1)])
    state = np.r_[eng.x[0], eng.v[0]]
    out = eng.step(np.zeros((1, eng.action_dim)))
    sim = Simulator(eng.insect, eng.options, n_samples=eng.n_samples)
    r = sim.run(eng.last_kins[0], state, wind=wind)
    assert r.J[0] == out["info"]["J"][0]
    assert r.energy_integral[0] == out["info"]["energy_integral"][0]
    np.testing.assert_array_equal(r.x_T[0], out["info"]["x"][0])
    np.testing.assert_array_equal(r.v_T[0], out["info"]["v"][0])
    # air frame by hand: the same run from u0 = v0 - w, shifted back
    air = sim.run(eng.last_kins[0], np.r_[state[:3], state[3:] - wind])
    T = 1.0 / eng.last_kins[0, 1]
    np.testing.assert_array_equal(r.v_T[0], air.v_T[0] + wind)
    np.testing.assert_array_equal(r.x_T[0], air.x_T[0] + wind * T)
    assert r.torque_integral[0] == air.torque_integral[0]
    # batched rows with per-row wind equal the single rows
    rb = sim.run(np.tile(eng.last_kins[0], (2, 1)), np.tile(state, (2, 1)), wind=np.stack([wind, 0 * wind]))
    assert rb.J[0] == r.J[0]
    assert rb.J[1] == sim.run(eng.last_kins[0], state, wind=0 * wind).J[0]


def test_wind_sampled_trajectory_is_inertial():
    sim = Simulator("monarch", rtol=1e-6, n_samples=51)
    g = flapgym.load_gait("monarch-hover")
    wind = np.array([0.2, 0.0, 0.05])
    state = np.r_[0.0, 0.0, 0.0, g.v0]
    r = sim.run(g.kin(), state, wind=wind, outputs=True, periods=2)
    air = sim.run(g.kin(), np.r_[state[:3], state[3:] - wind], outputs=True, periods=2)
    np.testing.assert_allclose(r.y[0, :, :3], air.y[0, :, :3] + wind * air.t[0][:, None], rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.y[0, -1], r.y_T[0], rtol=1e-12, atol=1e-15)  # dense output at T vs the last step


def test_passive_and_variational_models():
    from flapgym.passive import SpringDamperLaw, simulate_passive
    from flapgym import paper

    law = SpringDamperLaw(*paper.SPRING_DAMPER["hover"])
    f = simulate_passive("monarch", "monarch-hover", law, periods=2, n_samples=51)
    assert f.status == 0 and np.isfinite(f.J)
    sim = Simulator("monarch", rtol=1e-10, n_samples=3)
    g = flapgym.load_gait("monarch-hover")
    r = sim.run(g.kin(), np.r_[0, 0, 0, g.v0, np.eye(6).ravel()], model="variational")
    assert r.y_T.shape == (1, 42) and r.ok[0] and np.isnan(r.J[0])
    plain = sim.run(g.kin(), np.r_[0, 0, 0, g.v0])
    np.testing.assert_allclose(r.y_T[0, :6], plain.y_T[0], rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("kw, match", [
    (dict(model="rigid"), "model must be one of"),
    (dict(periods=0), r"periods must be an integer in \[1, 10000\]"),
    (dict(n_samples=1), r"n_samples must be an integer in \[2, 100001\]"),
    (dict(wind=[1.0, 2.0]), "wind must be None or finite"),
])
def test_run_errors_name_the_argument(kw, match):
    g = flapgym.load_gait("monarch-hover")
    with pytest.raises(FlapgymValueError, match=match):
        Simulator("monarch").run(g.kin(), np.r_[0, 0, 0, g.v0], **kw)


def test_states_shape_is_checked():
    g = flapgym.load_gait("monarch-hover")
    with pytest.raises(FlapgymValueError, match=r"states must have shape \(1, 8\)"):
        Simulator("monarch").run(g.kin(), np.zeros(6), model="passive")


def test_periods_and_samples_are_bounded_in_the_api():
    """A typo such as periods=1e9 is refused naming the argument and its range, before any
    buffer is allocated (the CLI checks the same limits, flapgym.sim.limits)."""
    import flapgym
    from flapgym.errors import FlapgymValueError
    from flapgym.sim.limits import MAX_PERIODS, MAX_SAMPLES

    g = flapgym.load_gait("monarch-hover")
    sim = flapgym.Simulator("monarch")
    for kw, name in (({"periods": 1_000_000_000}, "periods"), ({"n_samples": 1_000_000_000}, "n_samples"),
                     ({"periods": MAX_PERIODS, "n_samples": MAX_SAMPLES}, "periods x n_samples")):
        with pytest.raises(FlapgymValueError, match=name):
            sim.run(g.kin(), [0, 0, 0, *g.v0], **kw)
        with pytest.raises(FlapgymValueError, match=name):
            flapgym.simulate(None, g, **kw)
