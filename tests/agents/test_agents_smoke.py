"""End-to-end smoke test of the agents pipeline: train a few hundred steps, evaluate,
compare; best-model selection, reproducibility, checkpoints and resume, clean failures."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml

import numpy as np
import pytest
from _packaging import skip_without_rl_zoo3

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
    train(out, steps=400, extra=("--select-dv", "1e9", "--select-drift", "1e9", "--select-position", "1e9",
                                 "--steady-wingbeats", "12",
                                 "--env-kwargs", '{"max_speed": 1e3, "max_position_error": 1e3}'))
    recs = [json.loads(x) for x in (out / "steady_evals.jsonl").read_text().splitlines()]
    assert [(r["timesteps"], r["final"]) for r in recs] == [(200, False), (400, False), (400, True)]
    # the final evaluation is of the policy after the last gradient update, so it competes too
    ok = [r for r in recs if r["periodic"]]
    assert ok, recs
    best = min(ok, key=lambda r: r["J_mean"])
    assert [r["best"] for r in recs].count(True) >= 1 and best["best"]
    s = json.loads((out / "train_summary.json").read_text())
    assert s["best_model"]["J_mean"] == best["J_mean"] and s["best_model"]["timesteps"] == best["timesteps"]
    model, cfg = E.load_run(out)
    again = E.steady_figures(E.rollout(model, E.make_env(cfg, 12), seed=0))
    assert again["J_mean"] == pytest.approx(best["J_mean"], rel=1e-12)


def test_without_a_qualifying_evaluation_the_final_policy_is_the_best_model_and_says_so(tmp_path):
    """Periodic but not holding the start (--select-position tiny): nothing qualifies, so
    best_model.zip is the final policy, marked criteria_met false, and the final evaluation
    (logged with final true) is reported beside it."""
    out = tmp_path / "strict"
    assert train(out, steps=200, extra=("--select-dv", "1e9", "--select-drift", "1e9", "--select-position", "1e-12",
                                        "--steady-wingbeats", "12",
                                        "--env-kwargs", '{"max_speed": 1e3, "max_position_error": 1e3}')) == 0
    recs = [json.loads(x) for x in (out / "steady_evals.jsonl").read_text().splitlines()]
    assert [(r["timesteps"], r["final"]) for r in recs] == [(200, False), (200, True)]
    assert recs[0]["periodic"] and not recs[0]["holds_start"] and not recs[0]["best"]
    assert recs[1]["best"] and not recs[1]["criteria_met"]
    s = json.loads((out / "train_summary.json").read_text())
    assert s["best_model"]["criteria_met"] is False and s["best_model"]["timesteps"] == 200
    assert s["final_model"]["J_mean"] == s["best_model"]["J_mean"] == recs[1]["J_mean"]
    assert (out / "best_model.zip").exists()


def test_position_criterion_selects_among_periodic_evaluations(tmp_path):
    """With a position tolerance between the two evaluations' steady distances from the
    start, only the nearer one can be the best model."""
    out = tmp_path / "pos"
    kw = ("--select-dv", "1e9", "--select-drift", "1e9", "--steady-wingbeats", "12",
          "--env-kwargs", '{"max_speed": 1e3, "max_position_error": 1e3}')
    train(out, steps=400, extra=kw)
    recs = [json.loads(x) for x in (out / "steady_evals.jsonl").read_text().splitlines()][:2]
    near, far = sorted(recs, key=lambda r: r["position_error_max"])
    assert near["position_error_max"] < far["position_error_max"]
    tol = 0.5 * (near["position_error_max"] + far["position_error_max"])
    out2 = tmp_path / "pos2"
    train(out2, steps=400, extra=kw + ("--select-position", str(tol)))
    recs2 = [json.loads(x) for x in (out2 / "steady_evals.jsonl").read_text().splitlines()]
    assert [r["J_mean"] for r in recs2[:2]] == [r["J_mean"] for r in recs]  # same seed, same policies
    assert [r["holds_start"] for r in recs2] == [r["position_error_max"] <= tol for r in recs2]
    assert not recs2[recs.index(far)]["best"]
    expect = min((r for r in recs2 if r["holds_start"]), key=lambda r: r["J_mean"])
    s = json.loads((out2 / "train_summary.json").read_text())
    assert s["best_model"]["J_mean"] == expect["J_mean"] and s["best_model"]["criteria_met"]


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
    # the final model's figures beside the best model's
    assert set(res["steady_final_model"]) == set(res["steady"])


def test_compare_learned_gait_file_is_on_its_periodic_orbit(run, tmp_path):
    """learned_gait.yaml carries the v0 of the gait's own periodic orbit: one simulated
    wingbeat from it returns to that velocity (the closed-loop start velocity does not)."""
    import compare as C

    import flapgym
    from flapgym.model.gait import load_gait

    res = C.compare(run, tmp_path / "cmp", wingbeats=8, polish_maxiter=0)
    orbit = res["learned_gait_orbit"]
    assert orbit["converged"], orbit
    g = load_gait(tmp_path / "cmp" / "learned_gait.yaml")
    assert np.allclose(g.v0, orbit["v0"], rtol=0, atol=0)
    # at flapgym simulate's default accuracy (rtol 2e-7) the optimizer's own gait returns to
    # within 3e-7 m/s; the task's periodicity bar is 1e-4 m/s
    r = flapgym.simulate("monarch", g, check_bounds=False)
    assert np.linalg.norm(r.dv) < 1e-5
    r_cl = flapgym.simulate("monarch", g, v0=orbit["v_closed_loop"], check_bounds=False)
    assert np.linalg.norm(r_cl.dv) > 10 * np.linalg.norm(r.dv)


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
    from flapgym.errors import FlapgymValueError

    with pytest.raises(FlapgymValueError, match="no compare.json"):
        S.summarize([tmp_path], tmp_path / "sum2")
    assert not (tmp_path / "sum2").exists()  # inputs read before anything is written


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
    assert s["resumed_from"] == "model_200_steps.zip" and s["timesteps"] == 400


def test_resume_falls_back_past_a_truncated_checkpoint(tmp_path, capsys):
    out = tmp_path / "t"
    train(out, steps=250, extra=("--checkpoint-freq", "100"))
    ck = out / "checkpoints"
    assert sorted(p.name for p in ck.glob("model_*_steps.zip")) == ["model_200_steps.zip", "model_250_steps.zip"]
    newest = ck / "model_250_steps.zip"
    newest.write_bytes(newest.read_bytes()[:1000])  # what a kill during a non-atomic save leaves
    capsys.readouterr()
    assert train(out, steps=300, extra=("--resume",)) == 0
    text = capsys.readouterr().out
    assert "model_250_steps.zip is unreadable" in text and "resuming from model_200_steps.zip" in text
    s = json.loads((out / "train_summary.json").read_text())
    assert s["resumed_from"] == "model_200_steps.zip" and s["timesteps"] == 300
    assert not list(ck.glob(".*tmp"))  # no temporary file left behind


def _script(*args, env=None, **kw):
    return subprocess.Popen([sys.executable, str(ROOT / "agents" / "train.py"), *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env={**os.environ, **(env or {})}, **kw)


def test_quick_run_writes_nothing_outside_out_and_explains_itself(tmp_path):
    """TMPDIR points at an empty folder: after the run it is still empty (SB3's logger and
    torch's caches go inside --out); the output says when learning starts and names a best model."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    p = _script("--env", "flapgym/MonarchHover-v0", "--algo", "sac", "--timesteps", "150", "--out", str(tmp_path / "q"), "--conf",
                str(ROOT / "configs" / "agents" / "smoke.yml"), "--quiet", env={"TMPDIR": str(tmp)}, cwd=tmp_path)
    so, se = p.communicate(timeout=300)
    assert p.returncode == 0, se[-2000:]
    assert list(tmp.iterdir()) == []
    assert sorted(x.name for x in tmp_path.iterdir()) == ["q", "tmp"]
    assert "learning starts" in so and "best_model.zip: step 150" in so
    assert json.loads((tmp_path / "q" / "train_summary.json").read_text())["best_model"]["timesteps"] == 150


def test_killed_run_resumes_from_its_checkpoint(tmp_path):
    out = tmp_path / "k"
    p = _script("--algo", "sac", "--timesteps", "100000", "--out", str(out), "--conf", str(ROOT / "configs" / "agents" / "smoke.yml"),
                "--quiet", "--checkpoint-freq", "150", "--eval-freq", "100000")
    t0 = time.time()
    while not list((out / "checkpoints").glob("model_*_steps.zip")) and time.time() - t0 < 240:
        time.sleep(0.2)
    p.send_signal(signal.SIGKILL)
    p.communicate(timeout=30)  # waits and closes the pipes
    done = max(int(x.name.split("_")[1]) for x in (out / "checkpoints").glob("model_*_steps.zip"))
    assert done >= 150
    rows = [r for r in (out / "logs" / "progress.csv").read_text().splitlines() if r.strip()]
    assert train(out, steps=done + 50, extra=("--resume",)) == 0
    s = json.loads((out / "train_summary.json").read_text())
    assert s["resumed_from"] == f"model_{done}_steps.zip" and s["timesteps"] == done + 50
    # every progress row written before the kill is kept (the last may have been cut by it)
    after = (out / "logs" / "progress.csv").read_text().splitlines()
    n = len(rows[0].split(","))
    assert [",".join(r.split(",")[:n]) for r in after[1 : len(rows) - 1]] == rows[1:-1]
    assert len(after) > len(rows)


@pytest.mark.parametrize("args,msg", [
    (["--env", "flapgym/Nope-v0"], "--env 'flapgym/Nope-v0'"),
    (["--timesteps", "0"], "--timesteps must be > 0"),
    (["--env-kwargs", "[1]"], "--env-kwargs must be a JSON object"),
    (["--validation-episodes", "-1"], "--validation-episodes"),
    (["--validation-freq", "0"], "--validation-freq must be >= 1"),
])
def test_bad_arguments_exit_2_with_one_line(tmp_path, capsys, args, msg):
    import train as T

    assert T.main(["--out", str(tmp_path / "o"), "--quiet", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("train.py: error: ") and msg in err and err.count("\n") == 1
    assert not (tmp_path / "o" / "config.yml").exists()


def test_unwritable_out_exits_2_with_one_line(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    p = _script("--out", str(blocker / "sub"), "--quiet")
    so, se = p.communicate(timeout=120)
    assert p.returncode == 2 and se.startswith("train.py: error: --out") and se.count("\n") == 1, se


def test_default_algorithm_is_the_shipped_ars_config_on_the_batched_env():
    import train as T

    a = T.parse_args(["--env", "flapgym/MonarchHover-v0", "--seed", "100", "--budget-min", "30", "--out", "x"])
    assert a.algo == "ars" and a.budget_min == 30
    for env_id in ("flapgym/MonarchHover-v0", "flapgym/MonarchClimb-v0"):
        hp = T.load_hyperparams(a.algo, env_id)
        # a row of the batched env per candidate episode, from the middle of the action range
        assert hp["n_envs"] == T.population_rows("ars", hp) == 16 and hp["zero_policy"] is True
    hp = T.load_hyperparams("sac", a.env)
    assert hp["callback"][0]["flapgym.rl.SACAnneal"]["steps"] == 60000


def test_rl_zoo3_reads_the_shipped_config(tmp_path):
    skip_without_rl_zoo3()
    p = subprocess.run([sys.executable, "-m", "rl_zoo3.train", "--algo", "sac", "--env", "flapgym/MonarchHover-v0",
                        "--gym-packages", "flapgym", "--conf-file", str(ROOT / "configs" / "agents" / "sac.yml"),
                        "-n", "200", "--log-folder", str(tmp_path / "zoo"), "--eval-freq", "-1", "--seed", "0",
                        "-params", "learning_starts:50"],
                       env={**os.environ, "OMP_NUM_THREADS": "1"},
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]


def test_ars_with_a_row_per_candidate_trains_on_the_batched_env(tmp_path):
    # n_envs = 2 n_delta n_eval_episodes: the population flies as rows of the batched vector
    # env (flapgym.rl.algos): every step a wingbeat of all 4 rows (iterations end when the
    # last candidate's episode does, falls included), and a best model
    pytest.importorskip("sb3_contrib")
    import train as T

    conf = tmp_path / "ars.yml"
    conf.write_text("flapgym/MonarchHover-v0:\n  policy: LinearPolicy\n  n_envs: 4\n  n_delta: 2\n  n_top: 2\n"
                    "  n_eval_episodes: 1\n  zero_policy: true\n  policy_kwargs: {with_bias: true}\n"
                    "  env_kwargs: {position_weight: 0.05, abdomen: true}\n")
    out = tmp_path / "ars"
    assert T.main(["--env", "flapgym/MonarchHover-v0", "--algo", "ars", "--timesteps", "400", "--seed", "0",
                   "--out", str(out), "--eval-freq", "200", "--steady-wingbeats", "11", "--checkpoint-freq", "200",
                   "--quiet", "--conf", str(conf)]) == 0
    cfg = yaml.safe_load((out / "config.yml").read_text())
    assert cfg["vec_env"] == "batched" and cfg["env_kwargs"] == {"position_weight": 0.05, "abdomen": True}
    s = json.loads((out / "train_summary.json").read_text())
    assert s["timesteps"] >= 400 and s["timesteps"] % 4 == 0 and s["best_model"]["timesteps"] is not None


def test_config_env_kwargs_under_the_command_line_ones():
    # rl-zoo3's env_kwargs key: the config's keywords, --env-kwargs key by key over them
    import train as T

    hp = {"env_kwargs": {"position_weight": 0.05, "abdomen": True}, "n_envs": 16}
    assert T.merged_env_kwargs(hp, {"abdomen": False}) == {"position_weight": 0.05, "abdomen": False}
    assert T.merged_env_kwargs({}, {"abdomen": False}) == {"abdomen": False}
    assert "env_kwargs" in T._ZOO_ONLY  # never handed to the algorithm's constructor
    with pytest.raises(T.TrainError, match="env_kwargs in the hyperparameter file must be a mapping"):
        T.merged_env_kwargs({"env_kwargs": [1]}, {})
