"""The flapgym CLI: simulate, bench, errors (exit 2, no traceback)."""

import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

import flapgym
from flapgym.cli import main


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "flapgym", *args], capture_output=True, text=True, timeout=300)


def test_simulate_json_keys(capsys):
    assert main(["simulate", "--gait", "monarch-hover", "--periods", "2", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for k in ("x_T", "v_T", "J", "energy_integral", "torque_integral", "dx", "dv", "mean_power", "mean_energy",
              "spring_damper", "settings", "flapgym_version"):
        assert k in d
    assert d["J"] == pytest.approx(0.0298, rel=3e-3)
    assert set(d["spring_damper"]) >= {"k", "c", "tau_0"}
    assert d["settings"]["body_rate_frame"] == "paper" and d["settings"]["wing_centroid"] == "paper"
    assert d["periods"] == 2 and len(d["x_T"]) == 3


def test_simulate_no_abdomen_holds_theta_A(tmp_path, capsys):
    out = tmp_path / "s.npz"
    assert main(["simulate", "--gait", "monarch-hover", "--no-abdomen", "--out", str(out), "--json"]) == 0
    z = np.load(out)
    assert np.ptp(z["theta_A"]) == 0 and z["theta_A"][0] == pytest.approx(0.6806)
    assert np.all(z["tau_A_1"] == 0.0) or np.max(np.abs(z["tau_A_1"])) < 1e-20


def test_simulate_csv_and_plot(tmp_path):
    csv, png = tmp_path / "a" / "s.csv", tmp_path / "b" / "p.png"
    assert main(["simulate", "--gait", "hawkmoth-hover", "--out", str(csv), "--plot", str(png)]) == 0
    head = csv.read_text().splitlines()[0].split(",")
    assert head[:4] == ["t", "x1", "x2", "x3"] and png.stat().st_size > 10_000


def test_user_gait_and_insect_files(tmp_path, capsys):
    g = flapgym.load_gait("monarch-hover").to_dict()
    gp = tmp_path / "mine.yaml"
    gp.write_text(yaml.safe_dump(g))
    ip = tmp_path / "bug.yaml"
    ip.write_text((flapgym.model.insect._DATA / "monarch.yaml").read_text())
    assert main(["simulate", "--gait", str(gp), "--insect", str(ip), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["J"] == pytest.approx(0.0298, rel=3e-3)


@pytest.mark.parametrize("args,needle", [
    (["simulate", "--gait", "nonsense"], "valid names"),
    (["simulate", "--gait", "monarch-hover", "--insect", "bumblebee"], "contradicts"),
    (["simulate", "--gait", "monarch-hover", "--insect", "moth"], "valid names"),
    (["simulate", "--gait", "monarch-hover", "--periods", "0"], "--periods"),
    (["simulate", "--gait", "monarch-hover", "--out", "x.txt"], ".npz or .csv"),
])
def test_errors_exit_2_without_traceback(args, needle):
    p = run_cli(*args)
    assert p.returncode == 2 and needle in p.stderr and "Traceback" not in p.stderr


def test_bad_gait_file_exit_2(tmp_path):
    g = flapgym.load_gait("monarch-hover").to_dict()
    g["phi_K"] = 1.0
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(g))
    r = run_cli("simulate", "--gait", str(p))
    assert r.returncode == 2 and "phi_K" in r.stderr and "Traceback" not in r.stderr


def test_bench_json_runs():
    from flapgym.cli.bench import measure

    d = measure(repeats=1, seconds=0.05, batch=4)
    assert d["trajectory_per_s"] > 0 and d["trajectory_objective_per_s"] > 0 and d["batch_objective_per_s_1thread"] > 0


def test_import_does_not_import_torch():
    code = "import sys, flapgym; flapgym.simulate; import flapgym.sim.simulate; print('torch' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout.strip() == "False"
