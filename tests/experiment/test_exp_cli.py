"""``flapgym experiment``: JSON keys of the issue, figures only inside --out, clear errors."""

from __future__ import annotations

import json

import pytest

from flapgym import paper
from flapgym.cli import main
from flapgym.experiment.kinematics import ANGLE_NAMES, ExperimentalKinematics


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("exp") / "figs"
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = main(["experiment", "--json", "--out", str(out)])
    return rc, json.loads(buf.getvalue()), out


def test_json_has_the_issue_keys(cli_run):
    rc, d, _ = cli_run
    assert rc == 0
    for k in ("beta_deg", "f_hz", "fourier", "multipliers_published", "multipliers_fitted",
              "mean_velocity_model", "mean_velocity_measured"):
        assert k in d, k
    for name in ANGLE_NAMES:
        assert set(d["fourier"][name]) >= {"A0", "AN", "BN"}
    assert len(d["fourier"]["phi"]["AN"]) == 5 and len(d["fourier"]["psi"]["BN"]) == 1
    for k in ("multipliers_published", "multipliers_fitted"):
        assert len(d[k]) == 3 and all(len(z) == 2 for z in d[k])
    assert len(d["mean_velocity_model"]) == 3 and len(d["mean_velocity_measured"]) == 3


def test_json_numbers(cli_run):
    _, d, _ = cli_run
    assert abs(d["beta_deg"] - paper.LIVE_BETA_DEG) < 0.5
    assert abs(d["f_hz"] - paper.LIVE_F_HZ) < 0.1
    assert d["mean_velocity_model"][0] > d["mean_velocity_measured"][0]
    assert d["mean_velocity_model"][2] < d["mean_velocity_measured"][2]  # climbs faster (z down)
    for (re, im), want in zip(d["multipliers_published"], paper.LIVE_MULTIPLIERS):
        assert re == pytest.approx(want, rel=0.05) and abs(im) < 1e-9


def test_out_dir_files(cli_run):
    _, d, out = cli_run
    names = sorted(p.name for p in out.iterdir())
    assert names == ["experiment.json", "fig4_wing_kinematics.png", "fig5_model_vs_experiment.png",
                     "fitted_kinematics.json"]
    for p in out.glob("*.png"):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    k = ExperimentalKinematics.from_dict(json.loads((out / "fitted_kinematics.json").read_text()))
    assert k.f == pytest.approx(d["f_hz"])


def test_text_output(capsys):
    assert main(["experiment"]) == 0
    s = capsys.readouterr().out
    assert "stroke plane beta" in s and "Floquet multipliers" in s and "mean velocity" in s


def test_bad_file_exits_2_with_message(tmp_path, shipped_text, capsys):
    lines = shipped_text.splitlines()
    lines[6] = lines[6].replace(",", ",oops", 1)  # first data cell after frame becomes non-numeric
    p = tmp_path / "bad.csv"
    p.write_text("\n".join(lines) + "\n")
    assert main(["experiment", "--data", str(p)]) == 2
    err = capsys.readouterr().err
    assert "flapgym experiment: error:" in err and "non-numeric cell" in err and "time_s" in err


def test_missing_file_exits_2(tmp_path, capsys):
    assert main(["experiment", "--data", str(tmp_path / "none.csv")]) == 2
    assert "cannot read" in capsys.readouterr().err
