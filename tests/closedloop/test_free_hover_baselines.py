"""The free hover's classical baselines (benchmarks/free_hover.py): the free-thorax LQR on the
shipped trim, flown through flapgym/MonarchFreeHover-v0 from its float32 observation, has the
closed-loop multipliers it predicts (within 1e-3), and it holds the trim where open loop tumbles."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from _scripts import load_script

ROOT = Path(__file__).resolve().parents[2]


def _bench():
    return load_script("benchmarks/free_hover.py", "free_hover_bench")


@pytest.fixture(scope="module")
def design():
    from flapgym.baselines.lqr import FREE_ENV_INPUTS, design_lqr
    from flapgym.envs.free_hover import FREE_TRIM_TASK
    from flapgym.envs.gust import optimizer_gait

    return design_lqr("monarch", optimizer_gait(FREE_TRIM_TASK), inputs=FREE_ENV_INPUTS, body="free")


def test_trim_is_open_loop_unstable_and_lqr_stabilises_it(design):
    assert np.abs(design.open_loop_multipliers).max() > 1.5
    assert np.abs(design.predicted_multipliers).max() < 0.9


def test_measured_multipliers_in_the_env_match_the_prediction(design):
    from flapgym.baselines.lqr import _max_match

    meas = _bench().measured_multipliers(design, 1e-3)
    assert _max_match(design.predicted_multipliers, meas) < 1e-3


def test_lqr_holds_where_open_loop_tumbles(design):
    from flapgym.evaluation.robustness import OpenLoopController

    b = _bench()
    ol = b.survival(OpenLoopController, 8, steps=40)
    lq = b.survival(design.controller, 8, steps=40)
    assert all(x < 40 for x in ol)  # every open-loop episode terminates (tilt or envelope)
    assert lq == [40] * 8


def test_lqr_refuses_the_wrong_body(design):
    import gymnasium as gym

    from flapgym.errors import FlapgymValueError

    with pytest.raises(FlapgymValueError, match="body='free'"):
        design.controller(gym.make("flapgym/MonarchHover-v0"))


def test_robustness_protocol_on_the_free_gust_task_reports_the_attitude():
    from flapgym.evaluation.robustness import RobustnessResult, evaluate

    kw = {"kick_window": (2, 8), "rate_kick_window": (2, 8), "kick_speed": (0.02, 0.05), "rate_kick_speed": (0.2, 0.5)}
    ol = evaluate("open-loop", "flapgym/MonarchFreeHoverGust-v0", trials=3, seed=7, steps=30, env_kwargs=kw)
    lq = evaluate("lqr", "flapgym/MonarchFreeHoverGust-v0", trials=3, seed=7, steps=30, env_kwargs=kw)
    so, sl = ol.summary(bootstrap=50), lq.summary(bootstrap=50)
    assert so["terminated"] == 3 and sl["terminated"] == 0
    assert sl["attitude_error_rms_deg"] < so["attitude_error_rms_deg"]
    # the RMS is of every recorded boundary's attitude error, in degrees
    a = lq.attitude_error[np.isfinite(lq.attitude_error)]
    assert abs(sl["attitude_error_rms_deg"] - np.degrees(np.sqrt(np.mean(a ** 2)))) < 1e-12
    pooled = RobustnessResult.concat([lq, lq])
    assert pooled.attitude_error.shape == (6, 30)


def test_cli_prints_the_attitude_column_on_a_free_env(capsys):
    from flapgym.cli import main

    rc = main(["robustness", "--env", "flapgym/MonarchFreeHoverGust-v0", "--controller", "open-loop", "--trials", "2",
               "--num-envs", "2"])
    out = capsys.readouterr().out
    assert rc == 0 and "attitude rms (deg)" in out and "rate settle (wb)" in out
    row = [ln for ln in out.splitlines() if ln.strip().startswith("open-loop")][0]
    assert float(row.split()[-1]) > 5.0  # open loop tumbles: tens of degrees
    assert row.split()[-2] == "nan"  # and never succeeds, so it has no rate settle


def test_table_rows_resume_from_their_records_and_pool_with_concat(tmp_path, monkeypatch):
    """benchmarks/free_hover.py --table: a row's seeds are flown once, their records read back
    bit for bit (a rerun flies nothing), and the row is the pooled RobustnessResult's summary."""
    from flapgym.evaluation import robustness

    b = _bench()
    monkeypatch.setattr(b, "TABLE_DIR", tmp_path)
    row = b.table_row("open-loop", "hard", [10, 11], 2, {})
    parts = [b.load_result(tmp_path / "hard" / "open-loop" / f"seed-{s}.npz") for s in (10, 11)]
    assert [p.seeds for p in parts] == [[10], [11]] and parts[0].rate_error.shape == (2, 120)
    pooled = robustness.RobustnessResult.concat(parts).summary()
    assert json.dumps({k: row[k] for k in pooled}) == json.dumps(pooled)
    assert row["trials"] == 4 and row["seeds"] == [10, 11] and row["terminated"] == 4  # open loop tumbles

    def no_flying(*a, **k):
        raise AssertionError("a finished seed was flown again")

    monkeypatch.setattr(robustness, "evaluate", no_flying)
    again = b.table_row("open-loop", "hard", [10, 11], 2, {})
    assert json.dumps(again) == json.dumps(row)


def test_shipped_table_is_the_benchmark_rows():
    """flapgym/data/closed_loop/free_hover_table.json (what the report shows) holds the rows of
    benchmarks/results/closed_loop/free_hover_table/ (what docs/closed_loop.md shows)."""
    from flapgym.report.closed_loop import TABLE_KEYS, shipped_free_hover_table

    b = _bench()
    d = shipped_free_hover_table()
    want = [{"regime": r["regime"], **{k: r.get(k) for k in TABLE_KEYS}, "cpu_s": r["cpu_s"]} for r in b.table_rows()]
    assert d is not None and d["rows"] == want
