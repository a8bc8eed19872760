"""``flapgym floquet`` (issue 4 CLI)."""

from __future__ import annotations

import json

import pytest

from flapgym.cli import main


def _json(capsys, argv):
    code = main(argv)
    out = capsys.readouterr().out
    return code, json.loads(out)


def test_json_keys(capsys):
    code, d = _json(capsys, ["floquet", "--gait", "monarch-climb", "--find-orbit", "--json"])
    assert code == 0
    for k in ("multipliers", "velocity_multipliers", "exponents", "slowest_exponent", "stable", "v0",
              "orbit_residual", "settings", "status", "message", "monodromy", "method"):
        assert k in d
    assert len(d["multipliers"]) == 6 and len(d["velocity_multipliers"]) == 3
    assert d["multipliers"][:3] == [[1.0, 0.0]] * 3
    assert d["stable"] is True and d["settings"]["find_orbit"] is True
    assert d["orbit"]["converged"] and d["orbit"]["residual"] < 1e-10


def test_fd_and_no_abdomen(capsys):
    code, d = _json(capsys, ["floquet", "--gait", "monarch-hover", "--no-abdomen", "--method", "fd", "--json"])
    assert code == 0 and d["method"] == "fd" and d["settings"]["abdomen"] is False


def test_compare_insects(capsys, tmp_path):
    code, d = _json(capsys, ["floquet", "--compare-insects", "--json", "--plot", str(tmp_path)])
    assert code == 0
    assert [r["insect"] for r in d["insects"]] == ["monarch", "hawkmoth", "bumblebee", "fruitfly"]
    for r in d["insects"]:
        assert r["slowest_exponent"] < 0 and len(r["velocity_multipliers"]) == 3
    assert [p.split("/")[-1] for p in d["plots"]] == ["fig14_compare_insects.png"]
    assert sorted(x.name for x in tmp_path.iterdir()) == ["fig14_compare_insects.png"]


def test_text_and_plot(capsys, tmp_path):
    assert main(["floquet", "--plot", str(tmp_path / "figs")]) == 0
    out = capsys.readouterr().out
    assert "slowest exponent" in out and "stable" in out
    assert [x.name for x in (tmp_path / "figs").iterdir()] == ["floquet_modes_monarch-hover.png"]


def test_bad_input_exit_code(capsys):
    assert main(["floquet", "--gait", "no-such-gait"]) == 2
    assert "unknown gait" in capsys.readouterr().err
    assert main(["floquet", "--compare-insects", "--gait", "monarch-hover"]) == 2


def test_free_body_json_states_model_and_frame(capsys):
    code, d = _json(capsys, ["floquet", "--body", "free", "--rtol", "1e-9", "--json"])
    assert code == 0 and d["body"] == "free" and d["body_rate_frame"] == "paper" and d["thorax_row"] == "paper"
    assert len(d["multipliers"]) == 9 and len(d["labels"]) == 9 and len(d["monodromy"]) == 12
    assert set(d["labels"]) <= {"surge", "heave", "pitch", "sideslip", "roll", "yaw"}
    assert d["moduli"] == sorted(d["moduli"], reverse=True)
    assert main(["floquet", "--body", "free", "--find-orbit"]) == 2
    assert "--body free" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["floquet", "--body", "loose"])
    assert e.value.code == 2
