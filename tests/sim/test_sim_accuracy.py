"""Default accuracy against tight solutions; the integrator's own properties."""

import numpy as np
import pytest
from gaitgen import random_gaits

import flapgym
from flapgym.model.gait import gait_insect
from flapgym.sim.simulate import ModelOptions, Simulator, simulate_batch

L_MONARCH = flapgym.load_insect("monarch").l
CASES = [(gait_insect(n), n) for n in flapgym.gait_names()] + [("monarch", g) for g in random_gaits(9, seed=11)]


@pytest.mark.parametrize("insect,gait", CASES, ids=[str(getattr(g, "name", "") or g) if isinstance(g, str) else f"random{i}" for i, (_, g) in enumerate(CASES)])
def test_default_accuracy_against_rel_1e10(insect, gait):
    ref = flapgym.simulate(insect, gait, outputs=False, options=ModelOptions().tight(1e-10))
    r = flapgym.simulate(insect, gait, outputs=False)
    scale = flapgym.load_insect(insect).l / L_MONARCH
    assert np.max(np.abs(r.v_T - ref.v_T)) <= 1e-5
    assert np.max(np.abs(r.x_T - ref.x_T)) <= 1e-6 * scale


def test_tight_solutions_converge_to_an_independent_integrator():
    """rel 1e-11 against SciPy's DOP853 on the true (unfrozen) right-hand side with a
    step limit fine enough to resolve every lift switch."""
    from scipy.integrate import solve_ivp

    from flapgym.physics.dynamics import live_aux
    from flapgym.sim.models import rhs
    from flapgym.sim.simulate import pack_insect

    g = flapgym.load_gait("monarch-hover")
    ins = pack_insect(flapgym.load_insect("monarch"))
    live = live_aux(ins)
    kin = g.kin()

    def f(t, y):
        dy = np.empty(6)
        rhs(0, t, y, kin, ins, live, dy)
        return dy

    T = 1 / g.f
    s = solve_ivp(f, (0, T), np.r_[0, 0, 0, g.v0], method="DOP853", rtol=1e-13, atol=1e-15, max_step=T / 3000)
    r = flapgym.simulate("monarch", g, outputs=False, options=ModelOptions().tight(1e-11))
    assert np.max(np.abs(r.v_T - s.y[3:, -1])) < 1e-8
    assert np.max(np.abs(r.x_T - s.y[:3, -1])) < 1e-10


def test_dense_output_is_fourth_order():
    """Samples between steps (dense output) agree with a tight run to the step tolerance."""
    g = flapgym.load_gait("monarch-climb")
    a = flapgym.simulate(None, g, outputs=False, n_samples=401)
    b = flapgym.simulate(None, g, outputs=False, n_samples=401, options=ModelOptions().tight(1e-10))
    assert np.max(np.abs(a.v - b.v)) < 2e-5


def test_multi_wingbeat_run_equals_chained_wingbeats():
    g = flapgym.load_gait("monarch-hover")
    sim = Simulator("monarch")
    y = np.r_[0, 0, 0, g.v0]
    for _ in range(3):
        y = sim.wingbeat(g.kin(), y, outputs=False)["y_T"]
    r = flapgym.simulate(None, g, periods=3, outputs=False)
    assert np.max(np.abs(r.v_T - y[3:])) < 1e-5


def test_batch_equals_single_path():
    gaits = [flapgym.load_gait("monarch-hover"), flapgym.load_gait("monarch-climb")] + random_gaits(4, seed=5)
    kins = np.array([g.kin() for g in gaits])
    v0s = np.array([g.v0 for g in gaits])
    b = simulate_batch("monarch", kins, v0s)
    for i, g in enumerate(gaits):
        r = flapgym.simulate("monarch", g)
        assert np.array_equal(b.v_T[i], r.v_T) and np.array_equal(b.x_T[i], r.x_T)
        assert b.J[i] == r.J and b.mean_power[i] == r.mean_power


def test_fewer_samples_change_J_little():
    r = flapgym.simulate(None, "monarch-hover")
    r101 = flapgym.simulate(None, "monarch-hover", n_samples=101)
    assert abs(r101.J / r.J - 1) < 1e-3


def test_diverging_simulation_reports_status_not_crash():
    g = flapgym.load_gait("monarch-hover")
    r = flapgym.simulate(None, g, v0=(1e200, 0, 1e200), raise_on_failure=False, outputs=False)
    assert r.status != 0 and not r.success and r.message
    with pytest.raises(flapgym.SimulationError):
        flapgym.simulate(None, g, v0=(1e200, 0, 1e200), outputs=False)


@pytest.mark.parametrize("gait", ["monarch-hover", "monarch-climb"])
def test_free_thorax_default_accuracy_against_rel_1e10(gait):
    """The free thorax meets the same targets (1e-5 m/s, 1e-6 m per wingbeat) with the switch
    corrections' error bound taken row by row (docs/performance.md, Free flight)."""
    from flapgym.sim.free import initial_free_state

    g = flapgym.load_gait(gait)
    kin = g.kin()
    y0 = initial_free_state(kin, v0=g.v0)
    r = Simulator("monarch").run(kin, y0, model="free", objective=False, n_samples=2)
    ref = Simulator("monarch", ModelOptions().tight(1e-10)).run(kin, y0, model="free", objective=False, n_samples=2)
    assert r.ok[0] and ref.ok[0]
    assert np.max(np.abs(r.v_T - ref.v_T)) <= 1e-5
    assert np.max(np.abs(r.x_T - ref.x_T)) <= 1e-6
