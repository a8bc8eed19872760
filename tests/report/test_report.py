"""Issue 8: `flapgym reproduce --quick` and its report.json against the paper's published values
(the tolerances of the earlier issues), not against flapgym's own output."""

import json

import pytest

from flapgym import paper
from flapgym.report.reproduce import reproduce

#: relative tolerance of each Table 1/3 J (the monarch's 0.3%, the other insects' 0.5%)
J_TOL = {name: 0.003 if name.startswith("monarch") else 0.005 for name in paper.J}
TABLE1 = ("monarch-hover", "monarch-hover-fixed-abdomen", "monarch-climb", "monarch-climb-fixed-abdomen")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    reproduce(out, quick=True, progress=False)
    return out, json.loads((out / "report.json").read_text())


def test_report_files(report):
    out, r = report
    md = (out / "report.md").read_text()
    for title in ("Table 1", "Flight trajectories", "Energy and power", "Spring-damper", "Floquet", "Other insects",
                  "live monarch", "snapshots", "Is the abdomen passive?", "Free flight", "Differences from the paper"):
        assert title in md, title
    for sec, figs in r["figures"].items():
        for f in figs:
            assert (out / f).stat().st_size > 5000, f


def test_table_J_against_paper(report):
    t = report[1]["sections"]["table1"]
    for name, J in paper.J.items():
        assert abs(t[name]["J_published_gait"] - J) <= J_TOL[name] * J


def test_spring_damper_and_power_against_paper(report):
    s = report[1]["sections"]
    for case, p in paper.SPRING_DAMPER.items():
        d = s["spring_damper"][case]
        for got, want in zip((d["k"], d["c"], d["tau_0"]), p):
            assert abs(got - want) <= 0.01 * abs(want)
    for case, (power_pct, _) in paper.REDUCTIONS.items():
        assert abs(s["energy_power"][case]["power_reduction_pct"] - power_pct) <= 0.2


def test_floquet_exponents_against_paper(report):
    f = report[1]["sections"]["floquet"]
    for name in TABLE1:
        for got, want in zip(f[name]["exponents_published_gait"], paper.EXPONENTS[name]):
            assert abs(got - want) <= 0.03 * abs(want), (name, got, want)


def test_live_monarch_against_paper(report):
    lv = report[1]["sections"]["live"]
    assert abs(lv["beta_deg"] - paper.LIVE_BETA_DEG) <= 0.5 and abs(lv["f_hz"] - paper.LIVE_F_HZ) <= 0.1
    for got, want in zip(lv["multipliers_published_coefficients"], paper.LIVE_MULTIPLIERS):
        assert abs(got - want) <= 0.05 * want
    assert lv["mean_velocity_model"][0] > lv["mean_velocity_measured"][0]       # flies faster
    assert lv["mean_velocity_model"][2] < lv["mean_velocity_measured"][2]       # climbs faster (z down)


def test_insects_and_passive_sections(report):
    s = report[1]["sections"]
    assert all(row["stable"] for row in s["insects"]["insects"])
    assert s["passive"]["hover"]["settled"] and not s["passive"]["climb"]["settled"]
