"""End-to-end smoke test of the agents pipeline (issue 6, must-show 5): train a few
hundred steps, evaluate, compare; reproducibility and resume."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "agents"))


def train(out, steps=300, seed=0, extra=()):
    import train as T

    return T.main(["--env", "flapgym/MonarchHover-v0", "--algo", "sac", "--timesteps", str(steps), "--seed", str(seed),
                   "--out", str(out), "--eval-freq", "200", "--eval-episodes", "1", "--checkpoint-freq", "200",
                   "--quiet", "--conf", str(ROOT / "configs" / "agents" / "smoke.yml"), *extra])


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("sac")
    assert train(out) == 0
    return out


def test_train_writes_everything_inside_out(run):
    for f in ("config.yml", "final_model.zip", "best_by_reward/best_model.zip", "train_summary.json",
              "evaluations.npz", "steady_evals.jsonl"):
        assert (run / f).exists(), f
    assert list((run / "checkpoints").glob("model_*_steps.zip"))


def test_best_model_is_the_lowest_steady_J_among_periodic_evaluations(tmp_path):
    """With tolerances that pass every evaluation, best_model.zip is the evaluation with the
    lowest steady J, and evaluating it again gives that J (the rollout is deterministic)."""
    import evaluate as E

    out = tmp_path / "sel"
    train(out, steps=400, extra=("--select-dv", "1e9", "--select-drift", "1e9", "--steady-wingbeats", "12",
                                 "--env-kwargs", '{"max_speed": 1e3, "max_position_error": 1e3}'))
    recs = [json.loads(x) for x in (out / "steady_evals.jsonl").read_text().splitlines()]
    assert [r["timesteps"] for r in recs] == [200, 400]
    ok = [r for r in recs if r["periodic"]]
    assert ok, recs
    best = min(ok, key=lambda r: r["J_mean"])
    assert [r["best"] for r in recs].count(True) >= 1 and best["best"]
    s = json.loads((out / "train_summary.json").read_text())
    assert s["best_model"]["J_mean"] == best["J_mean"] and s["best_model"]["timesteps"] == best["timesteps"]
    model, cfg = E.load_run(out)
    again = E.steady_figures(E.rollout(model, E.make_env(cfg, 12), seed=0))
    assert again["J_mean"] == pytest.approx(best["J_mean"], rel=1e-12)


def test_no_best_model_until_an_evaluation_is_periodic(tmp_path):
    out = tmp_path / "strict"
    train(out, steps=200, extra=("--select-dv", "1e-12", "--select-drift", "1e-12", "--steady-wingbeats", "12"))
    recs = [json.loads(x) for x in (out / "steady_evals.jsonl").read_text().splitlines()]
    assert len(recs) == 1 and not recs[0]["periodic"] and not recs[0]["best"]
    assert not (out / "best_model.zip").exists()
    assert json.loads((out / "train_summary.json").read_text())["best_model"] is None


def test_evaluate_and_compare_end_to_end(run, tmp_path):
    import compare as C

    res = C.compare(run, tmp_path / "cmp", wingbeats=8, polish_maxiter=10)
    md = (tmp_path / "cmp" / "compare.md").read_text()
    assert "J (eq 19, 1001 samples)" in md and "closed-loop multipliers" in md
    assert "local search (SLSQP, flapgym.baselines) started from the learned gait" in md
    assert res["polish_from_learned"]["status"] in ("ok", "timeout", "failed")
    for f in res["figures"]:
        assert (tmp_path / "cmp" / f).stat().st_size > 5000
    assert np.isfinite(res["learned"]["J"]) and np.isfinite(res["yardstick"]["J"])
    assert abs(res["yardstick"]["J"] - 0.0298) < 0.003 * 0.0298 * 2


def test_summarize_tables_the_runs_and_answers_the_abdomen_question(run, tmp_path):
    """agents/summarize.py over a hover run with and one without the abdomen: one table per
    group and the abdomen statement, its savings computed from the compare outputs."""
    import compare as C
    import summarize as S

    noab = tmp_path / "noab"
    assert train(noab, steps=300, extra=("--env-kwargs", '{"abdomen": false}')) == 0
    a = C.compare(run, tmp_path / "cmp-a", wingbeats=8, polish_maxiter=0)
    b = C.compare(noab, tmp_path / "cmp-b", wingbeats=8, polish_maxiter=0)
    assert a["abdomen"] and not b["abdomen"] and a["seed"] == 0
    res = S.summarize([tmp_path / "cmp-a", tmp_path / "cmp-b"], tmp_path / "sum")
    md = (tmp_path / "sum" / "summary.md").read_text()
    assert "abdomen undulating (1 run)" in md and "abdomen fixed (1 run)" in md
    assert "Do the learned gaits show the abdomen's benefit?" in md
    ab = res["abdomen"]
    assert ab["J_saving"] == [pytest.approx(1 - a["learned"]["J"] / b["learned"]["J"], rel=1e-12)]
    assert ab["optimizer_J_saving"] == pytest.approx(1 - 0.0298 / 0.0313, abs=0.003)  # the published pair
    assert ab["shows_benefit"]["J"] == (a["learned"]["J"] < b["learned"]["J"])
    with pytest.raises(SystemExit, match="no compare.json"):
        S.summarize([tmp_path], tmp_path / "sum2")


def test_training_is_reproducible_for_a_seed(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    train(a, steps=250, seed=3)
    train(b, steps=250, seed=3)
    ea, eb = np.load(a / "evaluations.npz"), np.load(b / "evaluations.npz")
    assert np.array_equal(ea["results"], eb["results"])


def test_resume_continues_from_last_checkpoint(tmp_path):
    out = tmp_path / "r"
    train(out, steps=200)
    assert train(out, steps=400, extra=("--resume",)) == 0
    s = json.loads((out / "train_summary.json").read_text())
    assert s["resumed_from"] == "model_200_steps.zip" and s["timesteps"] >= 400


def test_rl_zoo3_reads_the_shipped_config(tmp_path):
    pytest.importorskip("rl_zoo3")
    p = subprocess.run([sys.executable, "-m", "rl_zoo3.train", "--algo", "sac", "--env", "flapgym/MonarchHover-v0",
                        "--gym-packages", "flapgym", "--conf-file", str(ROOT / "configs" / "agents" / "sac.yml"),
                        "-n", "200", "--log-folder", str(tmp_path / "zoo"), "--eval-freq", "-1", "--seed", "0",
                        "-params", "learning_starts:50"],
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
