"""The speed task (x_f = U_vec / f per wingbeat), `flapgym optimize --task cruise`, the
envelope sweep (`flapgym envelope`) and its shipped results."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from flapgym.baselines import OptimizerSettings, Problem
from flapgym.baselines.envelope import load_envelope, shipped_envelope, sweep
from flapgym.cli import main
from flapgym.errors import FlapgymValueError
from flapgym.model.task import TaskSpec, flight_velocity, load_task_spec, speed_task

from _scripts import load_script

ROOT = Path(__file__).resolve().parents[2]


def test_speed_task_spec_displacement_is_U_over_f():
    t = speed_task(1.5)
    assert t.speed == 1.5 and t.velocity() == (1.5, 0.0, 0.0)
    for f in (8.7, 10.2247, 11.76):
        assert t.displacement(f) == pytest.approx((1.5 / f, 0.0, 0.0), rel=1e-15)
    c = speed_task(2.0, 30.0)  # 30 degrees up: NED z is down
    assert c.velocity() == pytest.approx((2.0 * math.cos(math.pi / 6), 0.0, -1.0), rel=1e-15)
    assert c.displacement(10.0) == pytest.approx((0.2 * math.cos(math.pi / 6), 0.0, -0.1), rel=1e-15)
    # a fixed-displacement task is unchanged by f, and its file has no speed keys
    h = load_task_spec("monarch-climb")
    assert h.displacement(9.0) == h.displacement(11.0) == (0.1654, 0.0, -0.0626)
    assert "speed" not in h.to_dict()
    assert TaskSpec.from_dict(c.to_dict()) == c


@pytest.mark.parametrize("speed, climb, match", [
    (-0.5, 0.0, "speed must be a finite speed >= 0"), (float("nan"), 0.0, "speed must be"),
    (float("inf"), 0.0, "speed must be"), (1.0, 91.0, r"climb_angle must be an angle in \[-90, 90\]"),
    (1.0, float("nan"), "climb_angle must be"),
])
def test_speed_task_bad_values_name_the_field(speed, climb, match):
    with pytest.raises(FlapgymValueError, match=match):
        flight_velocity(speed, climb)
    with pytest.raises(FlapgymValueError, match=match):
        speed_task(speed, climb)


def test_cruise_problem_targets_the_gaits_own_frequency():
    """The position residual of the speed task is the hover residual minus U / f, with f the
    row's own frequency: in the value and in the differenced Jacobian's f column."""
    U = 0.8
    hov = Problem("hawkmoth", "hover")
    cru = Problem("hawkmoth", "cruise", speed=U)
    y = np.full(hov.n + 2, 0.5)
    Fh, Fc = hov.residuals_full(y), cru.residuals_full(y)
    f = cru.params(y[: cru.n])[0]
    assert Fc[0] == pytest.approx(Fh[0] - U / f, abs=1e-15)
    np.testing.assert_array_equal(Fc[1:], Fh[1:])
    Dh, Dc = hov.jacobian_full(y), cru.jacobian_full(y)
    j = cru.names.index("f")
    h = cru.h_fd
    f_hi = cru.lo[j] + (0.5 + h) * (cru.hi[j] - cru.lo[j])
    assert Dc[0, j] - Dh[0, j] == pytest.approx(-U * (1 / f_hi - 1 / f) / h, rel=1e-6)
    others = [k for k in range(cru.n + 2) if k != j]
    np.testing.assert_allclose(Dc[0, others], Dh[0, others], rtol=0, atol=1e-9)
    # the gait carries its own displacement per wingbeat
    assert cru.gait(y[: cru.n], [U, 0, 0]).x_f == pytest.approx((U / f, 0.0, 0.0), rel=1e-15)


@pytest.mark.parametrize("argv, msg", [
    (["optimize", "--insect", "monarch", "--task", "cruise", "--speed", "-1"], "--speed must be a finite speed >= 0"),
    (["optimize", "--insect", "monarch", "--task", "cruise", "--speed", "nan"], "--speed must be a finite speed >= 0"),
    (["optimize", "--insect", "monarch", "--task", "cruise"], "--task cruise needs --speed"),
    (["optimize", "--insect", "monarch", "--task", "hover", "--speed", "1"], "--speed is for --task cruise"),
    (["optimize", "--insect", "monarch", "--task", "cruise", "--speed", "1", "--climb-angle", "120"],
     "--climb-angle must be an angle in [-90, 90]"),
    (["envelope", "--speeds", "0", "-0.25", "--out", "OUT"], "--speeds must be a finite speed >= 0"),
    (["envelope", "--speeds", "inf", "--out", "OUT"], "--speeds must be a finite speed >= 0"),
    (["envelope", "--climb-angle", "-100", "--out", "OUT"], "--climb-angle must be"),
    (["envelope", "--starts", "0", "--out", "OUT"], "--starts must be an integer in [1, "),
    (["envelope", "--insect", "dragonfly", "--out", "OUT"], "unknown insect"),
])
def test_cli_bad_speed_input_exits_2_naming_the_option(argv, msg, capsys, tmp_path):
    argv = [str(tmp_path / "o") if a == "OUT" else a for a in argv]
    assert main([*argv, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert msg in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_envelope_smoke_two_speeds_warm_start_and_resume(tmp_path):
    """Two speeds, tiny budgets: files, the warm start of the second speed from the first,
    each feasible optimum periodic on its own orbit, and a rerun that redoes nothing."""
    st = OptimizerSettings(starts=1, n_design=4, maxiter=40, workers=1)
    out = tmp_path / "env"
    d = sweep([0.0, 0.3], out, insect="hawkmoth", abdomen=(True,), settings=st, progress=False)
    assert [r["speed"] for r in d["rows"]] == [0.0, 0.3]
    assert [r["warm_started"] for r in d["rows"]] == [False, d["rows"][0]["feasible"]]
    for r in d["rows"]:
        assert (out / r["case"] / "analysis.json").exists()
        if r["feasible"]:
            assert r["periodic"] and r["orbit_residual"] <= 1e-8
            assert (out / "gaits" / f"{r['case']}.yaml").exists()
            np.testing.assert_allclose(r["x_drift_error"], 0.0, atol=1e-5)  # x(T) - x(0) = U T
    assert any(r["feasible"] for r in d["rows"])
    msgs: list[str] = []
    d2 = sweep([0.0, 0.3], out, insect="hawkmoth", abdomen=(True,), settings=st, log=msgs.append)
    assert all("done before" in m for m in msgs) and d2["rows"] == d["rows"]
    env = load_envelope(out)
    assert env.feasible(True)[0]["speed"] == 0.0


def test_shipped_envelope_is_the_results_copy_and_its_gaits_are_periodic():
    res = json.loads((ROOT / "benchmarks" / "results" / "envelope" / "envelope.json").read_text())
    env = shipped_envelope("monarch")
    assert env is not None and list(env.rows) == res["rows"]
    speeds = sorted({r["speed"] for r in res["rows"]})
    assert len(speeds) >= 13 and speeds[0] == 0.0 and speeds[-1] >= 3.0
    for ab in (True, False):
        for r in env.feasible(ab):
            assert r["periodic"] and r["orbit_residual"] <= 1e-8
            g = env.gait(r)
            assert g.x_f is None or g.x_f == pytest.approx((r["speed"] / g.f, 0.0, 0.0), abs=1e-12)
    # the speed task's reference gaits are the nearest shipped speed's optimum
    t = speed_task(1.1)
    near = min(env.feasible(True), key=lambda r: abs(r["speed"] - 1.1))
    assert t.J_ref == pytest.approx(near["J"])


def test_docs_envelope_block_is_current():
    """docs/envelope.md's results block is what benchmarks/envelope.py builds from the shipped results
    (regenerate: python benchmarks/envelope.py --write-docs)."""

    from flapgym.report.envelope import BEGIN, END

    mod = load_script("benchmarks/envelope.py", "envelope_bench")
    text = (ROOT / "docs" / "envelope.md").read_text()
    assert BEGIN in text and END in text
    current = text.split(BEGIN, 1)[1].split(END, 1)[0].strip("\n")
    assert current == mod.block(), "docs/envelope.md is stale: run python benchmarks/envelope.py --write-docs"


def test_gait_at_lookup_and_interpolation():
    env = shipped_envelope("monarch")
    rows = env.feasible(True)
    a, b = rows[2], rows[3]
    ga, gb = env.gait(a), env.gait(b)
    assert env.gait_at(a["speed"], True, "interpolate") == ga  # on the grid: the optimum itself
    near = env.gait_at(a["speed"] + 0.4 * (b["speed"] - a["speed"]), True, "nearest")
    assert near == ga
    mid = env.gait_at(0.5 * (a["speed"] + b["speed"]), True, "interpolate")
    np.testing.assert_allclose(mid.params(), 0.5 * (ga.params() + gb.params()), rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(mid.v0, 0.5 * (np.asarray(ga.v0) + np.asarray(gb.v0)), rtol=1e-15, atol=1e-15)
    assert mid.violations(10.2247) == []  # the box and the nonlinear constraints are convex
    with pytest.raises(FlapgymValueError, match="speed must be a finite speed >= 0"):
        env.gait_at(-1.0)
    with pytest.raises(FlapgymValueError, match="how must be"):
        env.gait_at(1.0, True, "spline")


def test_environments_refuse_a_speed_task():
    import gymnasium as gym

    import flapgym.envs  # noqa: F401

    with pytest.raises(FlapgymValueError, match="a speed task"):
        gym.make("flapgym/MonarchHover-v0", task=speed_task(1.0).to_dict())
