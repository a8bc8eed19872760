"""benchmarks/rl_protocol.py: the protocol's commands (report seeds, budget, shipped default
algorithm) and a quick end-to-end run that builds the table and writes it into the docs' block."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "benchmarks" / "rl_protocol.py"


def test_dry_run_lists_the_protocol_commands(tmp_path):
    p = subprocess.run([sys.executable, str(SCRIPT), "--out", str(tmp_path / "p"), "--dry-run"],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    trains = [x for x in lines if "agents/train.py" in x]
    compares = [x for x in lines if "agents/compare.py" in x]
    assert len(trains) == len(compares) == 9 and "agents/summarize.py" in lines[-1]
    for s in (100, 101, 102):
        assert sum(f"--seed {s} " in x for x in trains) == 3
    assert all("--budget-min 30" in x and "--algo" not in x for x in trains)
    assert sum("monarch-hover-fixed-abdomen.yaml" in x for x in compares) == 3
    assert not (tmp_path / "p").exists()  # a dry run writes nothing


def test_quick_protocol_builds_the_table_and_writes_the_docs_block(tmp_path):
    pytest.importorskip("stable_baselines3")
    doc = tmp_path / "doc.md"
    doc.write_text("intro\n<!-- rl-protocol:begin -->\nPLACEHOLDER\n<!-- rl-protocol:end -->\nafter\n")
    cmd = [sys.executable, str(SCRIPT), "--out", str(tmp_path / "p"), "--quick", "--cases", "hover",
           "--seeds", "100", "--write-docs", "--docs", str(doc)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    res = json.loads((tmp_path / "p" / "protocol.json").read_text())
    run = res["cases"]["hover"]["runs"][0]
    cmp = json.loads((tmp_path / "p" / "cmp" / "hover-s100" / "compare.json").read_text())
    assert run["seed"] == 100 and run["J_ratio"] == cmp["J_ratio_learned_to_yardstick"]
    assert run["meets_bar"] == (run["J_ratio"] <= 1.02 and run["dv_max"] <= 1e-4 and run["drift"] <= 1e-5
                                and run["distance"] <= 0.02)
    text = doc.read_text()
    assert text.startswith("intro\n<!-- rl-protocol:begin -->\n| case |") and text.endswith("<!-- rl-protocol:end -->\nafter\n")
    assert "PLACEHOLDER" not in text and "not results" in text
    assert (tmp_path / "p" / "summary" / "summary.md").exists()

    # a rerun keeps the finished job (no training, no compare) and rebuilds the same table
    first = (tmp_path / "p" / "protocol.json").read_text()
    log = tmp_path / "p" / "runs" / "hover-s100" / "train.log"
    stamp = log.stat().st_mtime_ns
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    assert "finished before, kept" in p.stdout and "train:" not in p.stdout
    assert log.stat().st_mtime_ns == stamp and (tmp_path / "p" / "protocol.json").read_text() == first

    # kept only while it is what the job would run now: another shipped default runs again
    import importlib.util

    spec = importlib.util.spec_from_file_location("rl_protocol_under_test", SCRIPT)
    P = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(P)
    job = P.commands(tmp_path / "p", ["hover"], [100], 30, True)[0]
    exp = P.expected_config(job, True)
    assert P.finished(job, None, exp)
    assert not P.finished(job, 30.0, exp)  # another budget
    assert not P.finished(job, None, {**exp, "algo": "ars"})
    assert not P.finished(job, None, {**exp, "hyperparams": {**exp["hyperparams"], "learning_rate": 1.0}})
    assert not P.finished(job, None, {**exp, "env_kwargs": {"abdomen": False}})
