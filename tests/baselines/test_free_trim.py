"""The free-flight trim (issue 28, item 4): ``optimize(..., body="free")`` and its shipped gaits.

Identities, not recorded numbers: the local phase lowers the periodicity residual from its
start; a shipped free gait flown free returns to its initial state after one wingbeat within
the optimizer's feasibility tolerance and moves by its task's x_f; the gait file format
round-trips its orbit and refuses a bad one.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import flapgym
from flapgym.baselines.free_problem import FreeProblem, seed_gaits
from flapgym.baselines.local import local_solve_full
from flapgym.baselines.problem import TASKS
from flapgym.baselines.settings import FEAS_TOL
from flapgym.cli import main
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import FreeOrbit, Gait, load_gait
from flapgym.sim.free import difference
from flapgym.stability.free_flight import thorax_pitch

OPT = Path(flapgym.__file__).resolve().parent / "data" / "gaits" / "optimized"
FREE_GAITS = sorted(p.stem for p in OPT.glob("monarch-*-free*.yaml"))


def _scaled(prob: FreeProblem, F: np.ndarray) -> float:
    return float(np.max(np.abs(F[:6] / prob.eq_scales())))


def test_local_phase_lowers_the_periodicity_residual():
    """From the published hover gait's wing motion and its thorax law's state at t = 0 (which
    tumbles free), a few SLSQP iterations of the one local solver lower the residual of the
    six equality rows (position x, z; pitch, v1, v3, W2) by orders of magnitude."""
    prob = FreeProblem("monarch", "hover", True)
    u0 = prob.u_of(load_gait("monarch-hover"))
    y0 = np.concatenate([u0, prob._w_seed])
    r0 = _scaled(prob, prob.residuals_full(y0))
    assert r0 > 1e-2  # the thorax law's state is far from periodic
    r = local_solve_full(prob, u0, maxiter=8)
    r1 = _scaled(prob, prob.residuals_full(np.concatenate([r["u"], r["w"]])))
    assert r1 < 1e-2 * r0, (r0, r1)


@pytest.mark.slow
def test_continuation_reaches_the_climb_target():
    """From the prescribed climb optimum's wing motion, whose periodic free state climbs almost
    vertically (it misses the climb's forward displacement by more than a wing length), the
    continuation in x_f ends on a point whose equality residual is far below the start's miss."""
    prob = FreeProblem("monarch", "climb", True)
    u0 = prob.u_of(load_gait("monarch-climb-optimized"))
    miss = float(np.max(np.abs(prob.evaluate(u0).X))) / prob.length_scale
    assert miss > 1.0  # more than a wing length
    y = prob.start_y(u0)
    assert _scaled(prob, prob.residuals_full(y)) < 1e-3 * miss


def test_jacobian_matches_central_differences():
    """The batched forward-difference Jacobian of the free residuals against central differences."""
    prob = FreeProblem("monarch", "hover", False)
    y = np.concatenate([prob.u_of(load_gait("monarch-hover")), prob._w_seed])
    y = np.clip(y, 0.05, 0.95)
    D = prob.jacobian_full(y)
    for j in (0, prob.n, prob.n + 3):  # f, the pitch and the pitch rate
        e = np.zeros_like(y)
        e[j] = 1e-5
        c = (prob.residuals_full(y + e) - prob.residuals_full(y - e)) / 2e-5
        assert np.allclose(D[:, j], c, rtol=2e-3, atol=2e-3 * np.abs(c).max())


def test_free_problem_refuses_the_speed_task():
    with pytest.raises(FlapgymValueError, match="hover"):
        flapgym.optimize("monarch", "cruise", speed=1.0, body="free")
    with pytest.raises(FlapgymValueError, match="full"):
        from flapgym.baselines.optimizer import OptimizerSettings

        flapgym.optimize("monarch", "hover", settings=OptimizerSettings(formulation="reduced"), body="free")


def test_seeds_are_the_published_gait_and_the_prescribed_optimum():
    names = [g.name for g in seed_gaits("monarch", "climb", False)]
    assert names == ["monarch-climb-fixed-abdomen", "monarch-climb-fixed-abdomen-optimized"]
    assert seed_gaits("hawkmoth", "hover") == []


def test_orbit_round_trip_and_bad_orbit():
    g = load_gait("monarch-hover")
    c, s = np.cos(1.1), np.sin(1.1)
    orbit = {"R0": [[c, 0, s], [0, 1, 0], [-s, 0, c]], "omega0": [0, 3.0, 0], "thorax_row": "paper",
             "body_rate_frame": "consistent"}
    d = g.to_dict() | {"orbit": orbit}
    h = Gait.from_dict(d)
    assert isinstance(h.orbit, FreeOrbit) and abs(h.orbit.pitch_0 - 1.1) < 1e-15
    assert Gait.from_dict(h.to_dict()) == h
    bad = dict(orbit, R0=[[1, 0, 0], [0, 1, 0], [0, 0, 2]])
    with pytest.raises(FlapgymValueError, match="orbit.R0"):
        Gait.from_dict(g.to_dict() | {"orbit": bad})
    with pytest.raises(FlapgymValueError, match="thorax_row"):
        Gait.from_dict(g.to_dict() | {"orbit": dict(orbit, thorax_row="sideways")})


def test_the_free_gaits_ship():
    """Hover with both abdomen settings (issue 28, item 4; the climb: docs/free_flight.md, section 4)."""
    for case in ("monarch-hover-free", "monarch-hover-free-fixed-abdomen"):
        assert case in FREE_GAITS


@pytest.mark.parametrize("stem", FREE_GAITS)
def test_shipped_free_gait_flies_its_orbit(stem):
    """One free wingbeat from the gait's orbit returns attitude, velocity and rate to the
    initial state within the optimizer's feasibility tolerance (rel 1e-10, as verified), moves
    by the task's x_f, and turns no whole pitch turn."""
    g = load_gait(f"{stem}-optimized")
    assert g.orbit is not None and g.orbit.thorax_row == "paper" and g.orbit.body_rate_frame == "paper"
    task = "climb" if "climb" in stem else "hover"
    opts = flapgym.ModelOptions().tight(1e-10)
    r = flapgym.simulate(None, g, body="free", options=opts, n_samples=201, outputs=False)
    assert r.settings["initial_attitude"] == "the gait's orbit"
    y0 = np.concatenate([r.x[0], r.v[0], r.R[0].ravel(), r.omega[0], np.zeros(3)])
    yT = np.concatenate([r.x[-1], r.v[-1], r.R[-1].ravel(), r.omega[-1], np.zeros(3)])
    d = difference(y0, yT)
    assert np.max(np.abs(d[3:])) <= FEAS_TOL, d
    assert np.max(np.abs(d[:3] - np.asarray(TASKS[task]))) <= FEAS_TOL
    p = thorax_pitch(r.R)
    assert abs(p[-1] - p[0]) < 1e-4


def test_simulate_cli_flies_a_free_gait_by_name(capsys):
    stem = "monarch-hover-free"
    assert main(["simulate", "--gait", f"{stem}-optimized", "--body", "free", "--samples", "101", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    a, b = d["initial_state"], d["final_state"]
    assert np.allclose(a["R"], b["R"], atol=1e-4) and np.allclose(a["v"], b["v"], atol=1e-4)
    assert np.allclose(a["omega"], b["omega"], atol=1e-3) and np.allclose(a["x"], b["x"], atol=1e-4)


def test_no_orbit_is_said_with_the_closest_point(monkeypatch, tmp_path):
    """When no start is feasible the result says so in one message and a ``closest`` field:
    the smallest periodicity residual verified and the bounds active there."""
    import flapgym.baselines.optimizer as opt

    recs = [{"start": 0, "status": "ok", "feasible": False, "J": 0.05, "periodicity_residual": 3e-3,
             "dx": [3e-3, 0, 0], "dR": [0, 1e-4, 0], "dv": [0, 0, 0], "dW": [0, 0, 0], "turns": 0,
             "active_bounds": ["pitch_0 at its upper bound 1.309"], "state": {}, "violations": [], "n_sim": 1},
            {"start": 1, "status": "ok", "feasible": False, "J": 0.04, "periodicity_residual": 2e-2,
             "dx": [2e-2, 0, 0], "dR": [0, 0, 0], "dv": [0, 0, 0], "dW": [0, 0, 0], "turns": 0,
             "active_bounds": [], "state": {}, "violations": [], "n_sim": 1}]

    def fake_run_starts(spec, todo, settings, deadline, finished, bars, run_start):
        for rec in recs[: len(todo)]:
            finished(rec)
        return False

    monkeypatch.setattr(opt, "run_starts", fake_run_starts)
    monkeypatch.setattr(opt, "design_starts", lambda prob, s: (np.full((2, prob.n), 0.5), [], 0))
    res = opt.optimize("monarch", "hover", settings=opt.OptimizerSettings(starts=2, n_design=2), body="free")
    assert res.status == 2 and res.gait is None
    assert "no periodic free orbit found inside the paper's bounds" in res.message
    assert "0.003" in res.message and "pitch_0 at its upper bound" in res.message
    assert res.to_dict()["closest"]["start"] == 0
