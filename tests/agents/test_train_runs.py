"""Training runs that cannot be lost (issue 31): one run at a time holds --out, a resume of
another run is refused with the folder unchanged, logs are appended across resumes, and the
agent scripts answer bad input in one line (exit 2, no traceback, nothing written).

Every training here is a few hundred SAC steps on configs/agents/smoke.yml (seconds of CPU),
or is refused before any training."""

import hashlib
import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3")
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "agents"))
SMOKE = ROOT / "configs" / "agents" / "smoke.yml"
MAX_LINE = 300


def _conf_both(tmp_path: Path) -> Path:
    """smoke.yml's settings for hover and climb (so that only the env differs on a resume)."""
    body = SMOKE.read_text().split("\n", 2)[2]  # the settings under the hover key
    conf = tmp_path / "smoke2.yml"
    conf.write_text(f"flapgym/MonarchHover-v0:\n{body}\nflapgym/MonarchClimb-v0:\n{body}")
    return conf


def _args(out, steps=200, conf=SMOKE, env="flapgym/MonarchHover-v0", extra=()):
    return ["--env", env, "--algo", "sac", "--timesteps", str(steps), "--seed", "0", "--out", str(out),
            "--eval-freq", "200", "--eval-episodes", "1", "--checkpoint-freq", "200", "--steady-wingbeats", "12",
            "--quiet", "--conf", str(conf), *extra]


def _hashes(d: Path) -> dict[str, str]:
    return {str(p.relative_to(d)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(d.rglob("*")) if p.is_file()}


def _one_line(err: str, prog: str) -> str:
    err = err.strip()
    assert err.startswith(f"{prog}: error: ") and "\n" not in err and len(err) < MAX_LINE, err
    assert "Traceback" not in err
    return err


@pytest.fixture(scope="module")
def conf(tmp_path_factory):
    return _conf_both(tmp_path_factory.mktemp("conf"))


@pytest.fixture(scope="module")
def hover_run(tmp_path_factory, conf):
    import train as T

    out = tmp_path_factory.mktemp("runs") / "hover"
    assert T.main(_args(out, conf=conf)) == 0
    return out


def test_second_training_on_the_same_out_is_refused(tmp_path, capsys):
    """Two trainings on one --out: the second is refused with the first's pid, and the first's
    config is untouched (before: both exited 0 and progress.csv mixed their rows)."""
    import train as T

    out = tmp_path / "run"
    first = subprocess.Popen([sys.executable, str(ROOT / "agents" / "train.py"),
                              *_args(out, steps=100000, extra=("--eval-freq", "100000", "--checkpoint-freq", "100000"))],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        lock = out / ".flapgym.lock"
        t0 = time.monotonic()
        while time.monotonic() - t0 < 240 and not (lock.exists() and lock.read_text().strip()
                                                   and (out / "config.yml").exists()):
            assert first.poll() is None, first.stderr.read()[-2000:]
            time.sleep(0.2)
        before = (out / "config.yml").read_bytes()
        capsys.readouterr()
        assert T.main(_args(out, steps=300)) == 2
        err = _one_line(capsys.readouterr().err, "train.py")
        assert f"is in use by another agents/train.py run (pid {first.pid})" in err, err
        assert (out / "config.yml").read_bytes() == before
        assert first.poll() is None  # the first run goes on
    finally:
        first.kill()
        first.wait()
        first.stderr.close()


def test_resume_with_another_env_is_refused_and_changes_nothing(hover_run, conf, capsys):
    import train as T

    before = _hashes(hover_run)
    capsys.readouterr()
    assert T.main(_args(hover_run, steps=400, conf=conf, env="flapgym/MonarchClimb-v0", extra=("--resume",))) == 2
    err = _one_line(capsys.readouterr().err, "train.py")
    assert "env_id is 'flapgym/MonarchHover-v0' in the run, 'flapgym/MonarchClimb-v0' now" in err, err
    assert _hashes(hover_run) == before


@pytest.mark.parametrize("extra,words", [
    (("--algo", "td3", "--resume"), ["algo is 'sac' in the run, 'td3' now"]),
    (("--seed", "1", "--resume"), ["seed is 0 in the run, 1 now"]),
    (("--env-kwargs", '{"abdomen": false}', "--resume"), ["env_kwargs.abdomen is None in the run, False now"]),
    ((), ["already holds a training run", "--resume continues it"]),
])
def test_resume_refuses_another_algorithm_seed_or_keywords_and_a_fresh_run_on_a_run(hover_run, conf, capsys,
                                                                                   extra, words):
    """A run folder is never relabelled: the same refusal, the folder unchanged."""
    import train as T

    before = _hashes(hover_run)
    args = _args(hover_run, steps=400, conf=conf)  # a flag given again overrides it
    capsys.readouterr()
    assert T.main(args + list(extra)) == 2
    err = _one_line(capsys.readouterr().err, "train.py")
    for w in words:
        assert w in err, (w, err)
    assert _hashes(hover_run) == before


def test_resume_appends_to_the_logs(tmp_path, conf):
    """progress.csv, evaluations.npz and steady_evals.jsonl keep the first run's rows."""
    import numpy as np
    import train as T

    out = tmp_path / "r"
    assert T.main(_args(out, conf=conf)) == 0
    rows1 = (out / "logs" / "progress.csv").read_text().splitlines()
    evals1 = (out / "steady_evals.jsonl").read_text().splitlines()
    assert T.main(_args(out, steps=400, conf=conf, extra=("--resume",))) == 0
    rows2 = (out / "logs" / "progress.csv").read_text().splitlines()
    header1, header2 = rows1[0].split(","), rows2[0].split(",")
    assert header2[: len(header1)] == header1
    for a, b in zip(rows1[1:], rows2[1:]):  # the old rows, widened by any new columns
        assert b.split(",")[: len(header1)] == a.split(",")
    assert len(rows2) > len(rows1)
    assert (out / "steady_evals.jsonl").read_text().splitlines()[: len(evals1)] == evals1
    with np.load(out / "evaluations.npz") as z:
        assert z["timesteps"].tolist() == [200, 400]


# -- the agent scripts' bad input: one line, exit 2, nothing written ---------------------------------------

def _fake_runs(d: Path) -> dict[str, Path]:
    """Run folders that are wrong in one way each (no training needed)."""
    f: dict[str, Path] = {}

    def run(name: str, cfg: str | None, best: bytes | None = None, final: bytes | None = None) -> None:
        p = d / name
        p.mkdir()
        if cfg is not None:
            (p / "config.yml").write_text(cfg)
        if best is not None:
            (p / "best_model.zip").write_bytes(best)
        if final is not None:
            (p / "final_model.zip").write_bytes(final)
        f[name] = p

    good = "env_id: flapgym/MonarchHover-v0\nalgo: sac\nseed: 0\n"
    run("empty", None)
    run("corrupt", "env_id: [\n", best=b"PK")
    run("notrun", "hello: 1\n")
    run("truncated", good, best=b"PK\x03\x04" + b"\x00" * 100)
    run("nomodel", good)
    run("zipok", good)
    import zipfile

    with zipfile.ZipFile(f["zipok"] / "best_model.zip", "w") as z:  # a sound zip (not an SB3 model)
        z.writestr("data", "{}")
    (d / "afile").write_text("x")
    f["afile"] = d / "afile"
    (d / "nan.yaml").write_text("\n".join(f"{k}: {v}" for k, v in {
        **{k: 0.1 for k in ("f", "beta", "phi_m", "phi_K", "phi_0", "theta_m", "theta_C", "theta_0", "theta_a",
                            "psi_m", "psi_a", "psi_0", "theta_Bm", "theta_B0", "theta_Ba", "theta_Am", "theta_A0",
                            "theta_Aa")}, "psi_N": 2, "v0": "[0, 0, 0]"}.items()).replace("f: 0.1", "f: .nan") + "\n")
    f["nan"] = d / "nan.yaml"
    cmp = d / "cmp-corrupt"
    cmp.mkdir()
    (cmp / "compare.json").write_text("{not json")
    f["cmp_corrupt"] = cmp
    return f


AGENT_CASES = [
    # (script, argv, words)
    ("compare", ["--rl", "{missing}", "--out", "o"], ["--rl", "no such folder"]),
    ("compare", ["--rl", "{empty}", "--out", "o"], ["not a training run folder", "no config.yml"]),
    ("compare", ["--rl", "{afile}", "--out", "o"], ["--rl", "is a file"]),
    ("compare", ["--rl", "{truncated}", "--out", "o"], ["best_model.zip", "cannot be read", "truncated"]),
    ("compare", ["--rl", "{nomodel}", "--out", "o"], ["holds no model"]),
    ("compare", ["--rl", "{zipok}", "--optimizer", "{missing}.yaml", "--out", "o"], ["no such file"]),
    ("compare", ["--rl", "{zipok}", "--optimizer", "{nan}", "--out", "o"], ["gait.f must be finite"]),
    ("compare", ["--rl", "{truncated}", "--out", "{afile}"], ["cannot be read"]),  # the model first
    ("compare", ["--rl", "{zipok}", "--out", "{afile}"], ["--out", "not a directory"]),
    ("compare", ["--rl", "{truncated}", "--wingbeats", "0", "--out", "o"], ["--wingbeats", "[2, 10000]"]),
    ("compare", ["--rl", "{truncated}", "--polish-maxiter", "-1", "--out", "o"], ["--polish-maxiter", "[0, 10000]"]),
    ("evaluate", ["--run", "{truncated}"], ["best_model.zip", "cannot be read", "truncated"]),
    ("evaluate", ["--run", "{truncated}", "--wingbeats", "0"], ["--wingbeats", "[2, 10000]"]),
    ("evaluate", ["--run", "{truncated}", "--wingbeats", "-3"], ["--wingbeats", "[2, 10000]"]),
    ("evaluate", ["--run", "{truncated}", "--seed", "-1"], ["--seed", "[0, 4294967295]"]),
    ("evaluate", ["--run", "{corrupt}"], ["config.yml", "YAML syntax error", "line 2"]),
    ("evaluate", ["--run", "{notrun}"], ["not a training run config", "env_id"]),
    ("evaluate", ["--run", "{empty}"], ["not a training run folder"]),
    ("evaluate", ["--run", "{missing}"], ["no such folder"]),
    ("evaluate", ["--run", "{empty}", "--bogus"], ["unrecognized arguments: --bogus"]),
    ("summarize", ["--cmp", "{empty}", "--out", "o"], ["no compare.json"]),
    ("summarize", ["--cmp", "{cmp_corrupt}", "--out", "o"], ["compare.json", "JSON syntax error"]),
    ("summarize", ["--cmp", "{cmp_corrupt}", "--out", "{afile}"], ["--out", "not a directory"]),
    ("train", ["--seed", "-1", "--out", "o"], ["--seed", "[0, 4294967295]"]),
    ("train", ["--env", "CartPole-v1", "--out", "o"], ["not a flapgym environment", "MonarchHover,", "MonarchHoverGust}-v0"]),
    ("train", ["--env-kwargs", '{{"bogus": 1}}', "--algo", "sac", "--conf", str(SMOKE), "--out", "o"],
     ["--env-kwargs", "unknown argument(s) ['bogus']"]),
    ("train", ["--n-envs", "0", "--out", "o"], ["--n-envs", "[1, 1024]"]),
    ("train", ["--timesteps", "2.5", "--out", "o"], ["--timesteps", "invalid int"]),
    ("train", ["--resume", "--out", "{empty}"], ["--resume", "holds no training run"]),
    ("train", ["--out", "{afile}"], ["--out", "not a directory"]),
    ("train", ["--conf", "{corrupt}/config.yml", "--out", "o"], ["config.yml", "syntax error"]),
]


@pytest.fixture(scope="module")
def fake(tmp_path_factory):
    return _fake_runs(tmp_path_factory.mktemp("fake"))


def _tree(d: Path) -> list[str]:
    return sorted(str(p.relative_to(d)) for p in d.rglob("*"))


@pytest.mark.parametrize("script,argv,words", AGENT_CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(AGENT_CASES)])
def test_agent_scripts_answer_in_one_line(script, argv, words, fake, tmp_path, monkeypatch, capsys):
    mod = __import__(script)
    monkeypatch.chdir(tmp_path)
    names = {k: str(v) for k, v in fake.items()} | {"missing": str(tmp_path / "missing")}
    args = [a.format(**names) for a in argv]
    before = _tree(tmp_path), _tree(fake["empty"].parent)
    try:
        rc = mod.main(args)
    except SystemExit as e:  # argparse
        rc = e.code
    cap = capsys.readouterr()
    assert rc == 2, (rc, cap.err[-500:])
    err = _one_line(cap.err, f"{script}.py")
    for w in words:
        assert w in err, (w, err)
    assert cap.out == ""
    assert (_tree(tmp_path), _tree(fake["empty"].parent)) == before, "something was written"


def test_missing_best_model_is_said_and_recorded(hover_run, tmp_path, capsys):
    """Without best_model.zip, evaluate.py evaluates final_model.zip, says so on stderr and in the JSON."""
    import shutil

    import evaluate as E

    run = tmp_path / "nobest"
    shutil.copytree(hover_run, run)
    (run / "best_model.zip").unlink()
    res = E.evaluate(run, 12, out=tmp_path / "ev", floquet=False, closed_loop=False)
    assert "final_model.zip evaluated instead" in capsys.readouterr().err
    assert res["model_file"] == "final_model.zip" and "best_model.zip is missing" in res["model_note"]
    saved = json.loads((tmp_path / "ev" / "evaluation.json").read_text())
    assert saved["model_file"] == "final_model.zip" and saved["model_note"] == res["model_note"]
    res = E.evaluate(hover_run, 12, out=tmp_path / "ev2", floquet=False, closed_loop=False)
    assert res["model_file"] == "best_model.zip" and res["model_note"] is None
