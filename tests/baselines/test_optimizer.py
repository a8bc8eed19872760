"""Optimizer baseline: problem structure, gradients, determinism, resume, bad input.

The default tests use the hawkmoth (its smooth aerodynamics make short runs cheap) with
tiny designs and iteration limits: they check behaviour, not the paper's J. The paper's
J for all seven cases is checked by the slow tests in ``test_paper_cases.py``.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import flapgym
from flapgym.baselines import OptimizerSettings, Problem, optimize
from flapgym.baselines import optimizer as opt_mod
from flapgym.baselines.local import local_solve
from flapgym.cli import main
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import PARAM_NAMES, PHI_MAX, PSI_MAX, load_gait
from flapgym.sim.simulate import ModelOptions

TINY = dict(starts=2, n_design=8, maxiter=12, workers=1)


@pytest.fixture(scope="module")
def hawk():
    return Problem("hawkmoth", "hover")


def test_free_parameters_and_bounds():
    p = Problem("monarch", "hover")
    assert len(p.names) == 18 and "psi_N" not in p.names
    q = Problem("monarch", "climb", abdomen=False)
    assert len(q.names) == 16 and "theta_Am" not in q.names and "theta_Aa" not in q.names
    np.testing.assert_allclose(q.x_f, [0.1654, 0.0, -0.0626])
    i = p.names.index("phi_K")
    assert 0 < p.lo[i] and p.hi[i] < 1  # open interval (0, 1)
    assert p.lo[p.names.index("theta_C")] > 0
    f = p.names.index("f")
    assert p.lo[f] == pytest.approx(0.85 * 10.2247) and p.hi[f] == pytest.approx(1.15 * 10.2247)


def test_linear_constraints_and_projection():
    p = Problem("monarch", "hover")
    A, b = p.linear_constraints()
    rng = np.random.default_rng(1)
    for u in rng.random((200, p.n)):
        g = p.gait(u, [0, 0, 0])
        par = dict(zip(PARAM_NAMES, g.params()))
        ok_phi = abs(par["phi_m"]) + abs(par["phi_0"]) <= PHI_MAX
        ok_psi = abs(par["psi_m"]) + abs(par["psi_0"]) <= PSI_MAX
        c = A @ u + b
        assert (c[:2].min() >= 0) == ok_phi and (c[2:].min() >= 0) == ok_psi
        g2 = p.gait(p.project(u), [0, 0, 0])
        assert g2.constraint_violation(p.insect.f_n) == 0.0 and not g2.violations(p.insect.f_n)


def test_shooting_finds_the_periodic_velocity(hawk):
    g = load_gait("hawkmoth-hover")
    hawk.reset()
    ev = hawk.evaluate(hawk.u_of(g))
    assert ev.shoot_residual < 1e-8
    np.testing.assert_allclose(ev.v0, g.v0, atol=2e-3)  # the table's v0 is rounded to 4 decimals
    r = flapgym.simulate("hawkmoth", g.replace(v0=tuple(ev.v0)))
    assert np.max(np.abs(r.dv)) < 1e-7
    assert ev.J == pytest.approx(0.1282, rel=2e-3)


def test_reduced_gradient_matches_reshot_differences(hawk):
    g = load_gait("hawkmoth-hover")
    u = hawk.u_of(g)
    hawk.reset()
    grad = hawk.gradient(u)
    d = np.random.default_rng(0).normal(size=hawk.n)
    d /= np.linalg.norm(d)
    h = 1e-4
    ep, em = hawk.evaluate(u + h * d), hawk.evaluate(u - h * d)
    fd_T = (ep.T_int - em.T_int) / (2 * h)
    fd_X = (ep.X - em.X) / (2 * h)
    fd_v = (ep.v0[[0, 2]] - em.v0[[0, 2]]) / (2 * h)
    assert grad["T_int"] @ d == pytest.approx(fd_T, rel=2e-3)
    np.testing.assert_allclose(grad["X"] @ d, fd_X, rtol=5e-3, atol=1e-3 * np.abs(fd_X).max())
    np.testing.assert_allclose(grad["v0"] @ d, fd_v, rtol=5e-3, atol=1e-3 * np.abs(fd_v).max())


def test_local_solve_reaches_a_feasible_lower_J_from_table3(hawk):
    g = load_gait("hawkmoth-hover")
    r = local_solve(hawk, hawk.u_of(g), maxiter=15)
    assert r["J"] < 0.1282
    assert np.max(np.abs(r["X"])) < 1e-4


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    return out, optimize("hawkmoth", "hover", settings=OptimizerSettings(**TINY), out=out)


def test_small_run_is_feasible_and_writes_its_files(tiny_run):
    out, res = tiny_run
    assert res.status == 0 and res.success, res.message
    assert res.starts_done == 2 and len(res.history) == 2
    assert max(map(abs, res.dx)) <= 1e-5 and max(map(abs, res.dv)) <= 1e-5
    assert res.constraint_violation == 0.0
    lines = (out / "starts.jsonl").read_text().splitlines()
    assert len(lines) == 2 and {json.loads(l)["start"] for l in lines} == {0, 1}
    hist = res.history[0]["history"]
    assert hist and {"it", "J", "dx", "n_sim"} <= set(hist[0])
    # the gait file is a gait file: the simulator flies it periodically with the reported J
    g = load_gait(out / "best_gait.yaml")
    sim = flapgym.simulate("hawkmoth", g, options=ModelOptions().tight(1e-10))
    assert sim.J == pytest.approx(res.J, rel=1e-9)
    assert np.max(np.abs(sim.dx)) <= 1e-5 and np.max(np.abs(sim.dv)) <= 1e-5
    assert not g.violations(26.3)
    d = json.loads((out / "result.json").read_text())
    assert d["status"] == 0 and d["J"] == pytest.approx(res.J)


def test_determinism_same_seed_same_gait(tiny_run, tmp_path):
    _, res = tiny_run
    res2 = optimize("hawkmoth", "hover", settings=OptimizerSettings(**TINY))
    assert res2.gait == res.gait and res2.J == res.J and res2.best_start == res.best_start


def test_worker_count_does_not_change_the_result(tiny_run):
    _, res = tiny_run
    res2 = optimize("hawkmoth", "hover", settings=OptimizerSettings(**(TINY | {"workers": 2})))
    assert res2.gait == res.gait and res2.J == res.J


def test_resume_keeps_finished_starts_and_reaches_the_same_result(tiny_run, tmp_path):
    _, full = tiny_run
    out = tmp_path / "killed"

    class Kill(Exception):
        pass

    def kill_after_first(rec):
        raise Kill()

    with pytest.raises(Kill):
        optimize("hawkmoth", "hover", settings=OptimizerSettings(**TINY), out=out, on_start=kill_after_first)
    first = (out / "starts.jsonl").read_text()
    assert len(first.splitlines()) == 1
    with open(out / "starts.jsonl", "a") as fh:  # a line half-written when the process died
        fh.write('{"start": 1, "status": "o')
    seen = []
    res = optimize("hawkmoth", "hover", settings=OptimizerSettings(**TINY), out=out, resume=True,
                   on_start=seen.append)
    assert [r["start"] for r in seen] == [1]  # start 0 was not redone
    assert (out / "starts.jsonl").read_text().startswith(first)
    assert res.gait == full.gait and res.J == full.J and res.starts_done == 2


def test_resume_refuses_another_run(tiny_run, tmp_path):
    out, _ = tiny_run
    with pytest.raises(FlapgymValueError, match="different run"):
        optimize("hawkmoth", "hover", settings=OptimizerSettings(**(TINY | {"seed": 3})), out=out, resume=True)
    with pytest.raises(FlapgymValueError, match="already holds finished starts: resume=True continues"):
        optimize("hawkmoth", "hover", settings=OptimizerSettings(**TINY), out=out)
    with pytest.raises(FlapgymValueError, match="resume=True needs out"):
        optimize("hawkmoth", "hover", settings=OptimizerSettings(**TINY), resume=True)


def test_diverging_start_is_recorded_as_failed(monkeypatch, tmp_path):
    real = opt_mod.run_start
    broken = opt_mod.ProblemSpec("hawkmoth", "hover", True, 201, ModelOptions(max_steps=5))

    def run_start(spec, k, *args):
        return real(broken if k == 0 else spec, k, *args)

    monkeypatch.setattr(opt_mod, "run_start", run_start)
    res = optimize("hawkmoth", "hover", settings=OptimizerSettings(**TINY), out=tmp_path)
    rec = {r["start"]: r for r in res.history}
    assert rec[0]["status"] == "failed" and "maximum step count" in rec[0]["reason"]
    assert rec[1]["status"] == "ok" and res.starts_failed == 1 and res.starts_done == 2
    assert json.loads((tmp_path / "starts.jsonl").read_text().splitlines()[0])["status"] == "failed"


def test_all_starts_failing_is_a_result_not_a_crash():
    res = optimize("hawkmoth", "hover", settings=OptimizerSettings(**TINY), options=ModelOptions(max_steps=5))
    assert res.status == 2 and not res.success and res.gait is None and res.starts_failed == 2
    assert "no feasible gait" in res.message


@pytest.mark.parametrize("argv, msg", [
    (["--insect", "dragonfly", "--task", "hover"], "unknown insect"),
    (["--insect", "monarch", "--task", "loop"], "unknown task"),
    (["--insect", "monarch", "--task", "hover", "--budget-s", "-5"], "--budget-s"),
    (["--insect", "monarch", "--task", "hover", "--starts", "0"], "--starts"),
    (["--insect", "monarch", "--task", "hover", "--out", "/proc/flapgym-no"], "not a writable directory"),
])
def test_bad_input_is_a_clear_error(argv, msg, capsys):
    assert main(["optimize", *argv, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert msg in err and "Traceback" not in err


def test_settings_validation():
    with pytest.raises(FlapgymValueError, match="budget_s"):
        OptimizerSettings(budget_s=-1)
    with pytest.raises(FlapgymValueError, match="backend"):
        OptimizerSettings(backend="mpi")
    with pytest.raises(FlapgymValueError, match="unknown task"):
        optimize("monarch", "loop")


def test_cli_json(tmp_path, capsys):
    code = main(["optimize", "--insect", "hawkmoth", "--task", "hover", "--starts", "1", "--design", "8",
                 "--maxiter", "12", "--workers", "1", "--out", str(tmp_path / "o"), "--json"])
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    assert {"J", "dx", "dv", "gait", "constraint_violation", "wall_s", "starts_done", "status", "message"} <= set(d)
    # the wing differences are written only when set (a symmetric gait's file keeps the paper's keys)
    from flapgym.model.gait import DIFF_NAMES

    assert set(d["gait"]) >= set(flapgym.Gait.__dataclass_fields__) - {"x_f", "notes", "name", "orbit"} - set(DIFF_NAMES)


def test_budget_stops_the_run(tmp_path):
    # 8 hawkmoth starts take ~10 s on this machine: a 1 s budget must stop the run (with the
    # session-1 simulator, 4 starts and 3 s did; the faster one finished them within 3 s)
    res = optimize("hawkmoth", "hover", settings=OptimizerSettings(starts=8, n_design=8, maxiter=200, workers=1,
                                                                  budget_s=1.0), out=tmp_path)
    assert res.status in (1, 2) and res.wall_s < 60
    assert res.starts_done < 8 or any(r["status"] == "timeout" for r in res.history)


def test_ray_backend_matches_processes(tiny_run):
    pytest.importorskip("ray")
    _, res = tiny_run
    res2 = optimize("hawkmoth", "hover", settings=OptimizerSettings(**(TINY | {"backend": "ray", "workers": 2})))
    assert res2.gait == res.gait and res2.J == res.J


def test_shipped_configs_load():
    from pathlib import Path

    from flapgym.baselines import load_settings

    files = sorted((Path(__file__).resolve().parents[2] / "configs" / "optimizer").glob("*.yaml"))
    assert files
    for f in files:
        s = load_settings(f)
        assert s.starts >= 1
    assert load_settings(files[0], starts=3).starts == 3
    assert load_settings(Path(files[0]).parent / "default.yaml") == OptimizerSettings()


def test_cli_killed_and_resumed(tmp_path, tiny_run):
    """A real kill (SIGKILL of the CLI process) mid-run, then --resume."""
    import os
    import signal
    import time

    _, full = tiny_run
    out = tmp_path / "k"
    args = [sys.executable, "-m", "flapgym", "optimize", "--insect", "hawkmoth", "--task", "hover",
            "--starts", "2", "--design", "8", "--maxiter", "12", "--workers", "1", "--quiet", "--out", str(out)]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    sp = out / "starts.jsonl"
    t0 = time.time()
    while time.time() - t0 < 120 and proc.poll() is None:
        if sp.exists() and sp.read_text().count("\n") >= 1:
            os.kill(proc.pid, signal.SIGKILL)
            break
        time.sleep(0.05)
    proc.communicate(timeout=30)  # waits and closes the stderr pipe
    if proc.returncode == 0:
        pytest.skip("the run finished before it could be killed")
    kept = sp.read_text().splitlines()
    assert len(kept) == 1
    r = subprocess.run(args + ["--resume", "--json"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert sp.read_text().splitlines()[0] == kept[0]
    assert d["starts_done"] == 2 and d["J"] == full.J and d["gait"] == full.gait.to_dict()


def test_per_start_progress_messages_and_bars():
    msgs = []

    class Sink:
        put = msgs.append

    spec = opt_mod.ProblemSpec("hawkmoth", "hover", True, 201)
    prob = spec.build()
    starts, _, _ = opt_mod.design_starts(prob, OptimizerSettings(**TINY))
    rec = opt_mod.run_start(spec, 0, starts[0].tolist(), 5, None, "full", Sink())
    assert rec["status"] == "ok" and [m[1] for m in msgs] == list(range(len(msgs))) and len(msgs) >= 2
    assert all(m[0] == 0 and m[2] > 0 for m in msgs)
    bars = opt_mod._StartBars(5)
    for m in msgs:
        bars.put(m)
    assert bars.bars[0].n == min(msgs[-1][1], 5)
    bars.put((3, 1, 0.5))
    assert bars.slots == {0: 1, 3: 2}
    bars.done(0)
    bars.close()
    assert not bars.bars and not bars.slots
