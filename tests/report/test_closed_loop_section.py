"""The report's closed-loop section renders a `flapgym robustness --json` file as its table."""

import json

import pytest

from flapgym.errors import FlapgymValueError
from flapgym.report.reproduce import reproduce


def _summary(name, rate, rms):
    return {"env": "flapgym/MonarchHoverGust-v0", "controller": name, "trials": 320, "success_rate": rate,
            "success_ci": [rate - 0.05, min(1.0, rate + 0.05)], "settle_wingbeats_median": 5.0,
            "settle_s_median": 0.43, "position_error_rms": rms, "position_error_rms_ci": [0.9 * rms, 1.1 * rms],
            "position_error_mean": rms / 2, "position_error_mean_ci": [0.4 * rms, 0.6 * rms], "J_ratio": 1.0006,
            "J_ratio_ci": [1.0004, 1.0008]}


def test_closed_loop_section_tabulates_every_controller(tmp_path):
    f = tmp_path / "robustness.json"
    f.write_text(json.dumps({"results": {"open-loop": _summary("open-loop", 0.253125, 0.0160674),
                                         "lqr": _summary("lqr", 1.0, 0.00116)}, "plot": None}))
    r = reproduce(tmp_path / "report", only=["closed_loop"], closed_loop=f, progress=False)
    md = (tmp_path / "report" / "report.md").read_text()
    assert "| open-loop | 320 | 25.3% [20.3, 30.3] | 5 / 0.43 | 1.61 [1.45, 1.77] |" in md
    assert "| lqr | 320 | 100.0% [95.0, 100.0] |" in md
    data = r["sections"]["closed_loop"]
    assert data["included"] and data["controllers"]["lqr"]["position_error_rms"] == 0.00116


def test_without_a_file_the_section_says_how_to_include_one(tmp_path):
    r = reproduce(tmp_path / "report", only=["closed_loop"], progress=False)
    assert r["sections"]["closed_loop"]["included"] is False
    assert "--closed-loop FILE" in (tmp_path / "report" / "report.md").read_text()


@pytest.mark.parametrize("with_file", [False, True])
def test_the_free_hover_table_is_in_the_section_with_or_without_a_file(tmp_path, with_file):
    """The shipped two-regime table (flapgym/data/closed_loop/free_hover_table.json) is rendered
    as docs/closed_loop.md renders it, quick or full, with or without --closed-loop."""
    from flapgym.report.closed_loop import free_hover_table_markdown, shipped_free_hover_table

    f = None
    if with_file:
        f = tmp_path / "robustness.json"
        f.write_text(json.dumps({"results": {"lqr": _summary("lqr", 1.0, 0.00116)}, "plot": None}))
    r = reproduce(tmp_path / "report", only=["closed_loop"], closed_loop=f, progress=False)
    md = (tmp_path / "report" / "report.md").read_text()
    d = shipped_free_hover_table()
    assert d is not None and {row["regime"] for row in d["rows"]} == {"default", "hard"}
    assert free_hover_table_markdown(d["rows"], d["notes"]) in md
    assert r["sections"]["closed_loop"]["free_hover_table"]["rows"] == d["rows"]


def test_a_file_that_is_not_a_robustness_output_is_refused(tmp_path):
    f = tmp_path / "x.json"
    f.write_text(json.dumps({"something": 1}))
    with pytest.raises(FlapgymValueError, match="closed_loop .*not a robustness summary"):
        reproduce(tmp_path / "report", only=["closed_loop"], closed_loop=f, progress=False)
