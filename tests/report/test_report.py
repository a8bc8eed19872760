"""Issue 8: `flapgym reproduce --quick` and its report.json against the paper's published values
(the tolerances of the earlier issues), not against flapgym's own output."""

import json

import pytest

from flapgym.report.reproduce import reproduce

PAPER_J = {"monarch-hover": (0.0298, 0.003), "monarch-hover-fixed-abdomen": (0.0313, 0.003),
           "monarch-climb": (0.5870, 0.003), "monarch-climb-fixed-abdomen": (0.5899, 0.003),
           "hawkmoth-hover": (0.1282, 0.005), "bumblebee-hover": (9.436e-4, 0.005), "fruitfly-hover": (1.018e-6, 0.005)}
PAPER_EXP = {"monarch-hover": (-8.4355, -12.8449, -2.7314), "monarch-hover-fixed-abdomen": (-8.1835, -12.9912, -2.7176),
             "monarch-climb": (-7.2374, -18.1747, -10.7911), "monarch-climb-fixed-abdomen": (-6.6876, -19.1890, -11.1126)}


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    reproduce(out, quick=True, progress=False)
    return out, json.loads((out / "report.json").read_text())


def test_report_files(report):
    out, r = report
    md = (out / "report.md").read_text()
    for title in ("Table 1", "Flight trajectories", "Energy and power", "Spring-damper", "Floquet", "Other insects",
                  "live monarch", "snapshots", "Is the abdomen passive?", "Differences from the paper"):
        assert title in md, title
    for sec, figs in r["figures"].items():
        for f in figs:
            assert (out / f).stat().st_size > 5000, f


def test_table_J_against_paper(report):
    t = report[1]["sections"]["table1"]
    for name, (J, tol) in PAPER_J.items():
        assert abs(t[name]["J_published_gait"] - J) <= tol * J


def test_spring_damper_and_power_against_paper(report):
    s = report[1]["sections"]
    for case, p in {"hover": (7.5026e-5, 1.3595e-7, 5.1370e-5), "climb": (7.9354e-5, -5.2353e-7, 4.7894e-5)}.items():
        d = s["spring_damper"][case]
        for got, want in zip((d["k"], d["c"], d["tau_0"]), p):
            assert abs(got - want) <= 0.01 * abs(want)
    assert abs(s["energy_power"]["hover"]["power_reduction_pct"] - 6.1) <= 0.2
    assert abs(s["energy_power"]["climb"]["power_reduction_pct"] - 1.2) <= 0.2


def test_floquet_exponents_against_paper(report):
    f = report[1]["sections"]["floquet"]
    for name, paper in PAPER_EXP.items():
        for got, want in zip(f[name]["exponents_published_gait"], paper):
            assert abs(got - want) <= 0.03 * abs(want), (name, got, want)


def test_live_monarch_against_paper(report):
    lv = report[1]["sections"]["live"]
    assert abs(lv["beta_deg"] - 25.42) <= 0.5 and abs(lv["f_hz"] - 10.2) <= 0.1
    for got, want in zip(lv["multipliers_published_coefficients"], (0.2117, 0.1421, 0.2991)):
        assert abs(got - want) <= 0.05 * want
    assert lv["mean_velocity_model"][0] > lv["mean_velocity_measured"][0]       # flies faster
    assert lv["mean_velocity_model"][2] < lv["mean_velocity_measured"][2]       # climbs faster (z down)


def test_insects_and_passive_sections(report):
    s = report[1]["sections"]
    assert all(row["stable"] for row in s["insects"]["insects"])
    assert s["passive"]["hover"]["settled"] and not s["passive"]["climb"]["settled"]
