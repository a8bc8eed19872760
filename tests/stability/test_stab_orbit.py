"""Newton shooting (must show 4) and bad input (must show 6)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from flapgym.errors import FlapgymValueError
from flapgym.model.gait import load_gait
from flapgym.sim.simulate import ModelOptions, Simulator
from flapgym.stability import find_orbit, floquet
import importlib

fq_mod = importlib.import_module("flapgym.stability.floquet")
from flapgym.stability.monodromy import MonodromyRun

CASES = ["monarch-hover", "monarch-hover-fixed-abdomen", "monarch-climb", "monarch-climb-fixed-abdomen"]


@pytest.mark.parametrize("gait", CASES)
def test_newton_from_perturbed_v0(gait):
    g = load_gait(gait)
    sim = Simulator("monarch", ModelOptions().tight(1e-12))
    for d in ([0.1, 0.0, 0.0], [0.0, 0.0, -0.1], [0.0, 0.1, 0.0]):
        o = find_orbit("monarch", gait, v0=np.array(g.v0) + d)
        assert o.converged and o.status == 0, o.message
        assert o.iterations <= 6
        assert o.residual < 1e-10
        # independent check through the plain 6-state model at the same tolerance: the two
        # runs' global integration errors differ by a few 1e-9 m/s (docs/stability.md)
        y = sim.wingbeat(g.kin(), np.r_[0, 0, 0, o.v0], n_samples=3, outputs=False)["y_T"]
        assert np.linalg.norm(y[3:] - o.v0) < 1e-8
    if g.x_f is not None:
        np.testing.assert_allclose(o.x_drift, g.x_f, atol=1e-3)


def test_orbit_does_not_depend_on_start():
    a = find_orbit("monarch", "monarch-hover")
    b = find_orbit("monarch", "monarch-hover", v0=[-0.2, 0.0, -0.15])
    np.testing.assert_allclose(a.v0, b.v0, atol=1e-9)


def test_not_periodic_warns_or_finds_orbit():
    g = load_gait("monarch-hover")
    v0 = np.array(g.v0) + [0.05, 0.0, 0.0]
    with pytest.warns(RuntimeWarning, match="not periodic"):
        r = floquet("monarch", "monarch-hover", v0=v0, n_samples=0)
    assert r.status == 1 and "not periodic" in r.message and r.warnings
    assert r.multipliers is not None
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        r2 = floquet("monarch", "monarch-hover", v0=v0, find_orbit=True, n_samples=0)
    assert r2.status == 0 and r2.orbit.converged and r2.orbit_residual < 1e-10 and r2.wingbeat_residual < 1e-8


def test_diverging_search_is_a_status_not_an_exception():
    r = floquet("monarch", "monarch-hover", find_orbit=True, max_iter=1, v0=[1.5, 0.0, 1.5], n_samples=0)
    assert r.status == -2 and "no periodic orbit" in r.message
    assert not r.success
    o = find_orbit("monarch", "monarch-hover", max_iter=0, v0=[1.0, 0.0, 1.0])
    assert o.status == -2 and not o.converged


def test_failed_simulation_is_a_status():
    r = floquet("monarch", "monarch-hover", options=ModelOptions(max_steps=5), n_samples=0)
    assert r.status == -1 and "Too many steps" in r.message and r.multipliers is None
    assert r.to_dict()["velocity_multipliers"] is None


def test_unstable_verdict():
    A = np.diag([1.3, 0.5, 0.2])
    M = np.eye(6)
    M[3:, 3:] = A
    M[:3, 3:] = 0.01
    run = MonodromyRun(M=M, y0=np.zeros(6), y_T=np.zeros(6), t=np.array([0.0, 0.1]),
                       Psi=np.stack([np.eye(6), M]), y=np.zeros((2, 6)), status=0, message="", nfev=0,
                       method="variational")
    r = fq_mod._result(run, 0.1, 0.0, np.zeros(3), "variational", None, [], {"n_samples": 0}, 1e-3, False)
    assert r.status == 0 and r.stable is False and "unstable" in r.message
    assert r.slowest_exponent == pytest.approx(np.log(1.3) / 0.1)


@pytest.mark.parametrize("kw", [dict(method="rk4"), dict(v0=[1.0, 2.0]), dict(v0=[np.nan, 0, 0]),
                                dict(start_periods=-1), dict(n_samples=1), dict(rtol=0.5)])
def test_bad_arguments_raise_value_errors(kw):
    with pytest.raises(FlapgymValueError):
        floquet("monarch", "monarch-hover", **kw)


def test_start_periods_matches_shifted_start():
    """The wingbeat after kT equals the first wingbeat from v(kT) (periodic kinematics)."""
    from flapgym.experiment.kinematics import ExperimentalKinematics
    from flapgym.experiment import floquet as efq

    k = ExperimentalKinematics.published()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        r = floquet("monarch", k, start_periods=4, n_samples=0)
    v4 = efq.reference_velocity(k)
    np.testing.assert_allclose(r.v0, v4, atol=1e-9)
    np.testing.assert_allclose(np.sort(np.abs(r.velocity_multipliers)), np.sort(efq.PAPER_MULTIPLIERS), rtol=0.05)


# An in-bounds monarch gait (drawn at random) whose wingbeats have a velocity multiplier
# above 1 and whose Newton search does not find an orbit: the evaluator reports it.
DIVERGING = dict(f=10.548873547017994, beta=0.43027757192321126, phi_m=0.9901008149642195, phi_K=0.3764271713520635,
                 phi_0=-0.18411005298680072, theta_m=0.018489703171190912, theta_C=1.3957575600299106,
                 theta_0=-0.13419358062905967, theta_a=-0.07202413546594388, psi_m=0.0111370058650594, psi_N=2,
                 psi_a=-1.7435407827295963, psi_0=0.010830045533378449, theta_Bm=0.1015177170861463,
                 theta_B0=0.8835647177119956, theta_Ba=-1.412371938187178, theta_Am=0.22547909080903805,
                 theta_A0=0.5051270876405134, theta_Aa=-3.3500774088153604, v0=(-0.2123843978040043, 0.0, -0.2487324218289182))


def test_real_unstable_diverging_gait():
    from flapgym.model.gait import Gait

    g = Gait(**DIVERGING)
    assert not g.violations(10.2247)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        r = floquet("monarch", g, n_samples=0)
    assert r.status == 1 and r.stable is False and "unstable" in r.message
    r = floquet("monarch", g, find_orbit=True, n_samples=0, max_iter=8)
    assert r.status == -2 and not r.orbit.converged and r.stable is False
    assert "orbit not found" in r.message and "unstable" in r.message
    assert r.to_dict()["status"] == -2
