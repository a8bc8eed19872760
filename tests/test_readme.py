"""The README as a user reads it: its Python example runs, its install is the one CI runs,
its main command trains the shipped default, and it stays short."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README, re.S)


def test_readme_is_short():
    assert len(README.splitlines()) < 160


def test_python_example_runs(tmp_path):
    (code,) = _blocks("python")
    assert len(code.strip().splitlines()) <= 18
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    first = r.stdout.splitlines()[0].split()
    assert abs(float(first[0]) / 0.0298 - 1) < 0.002  # the paper's hover J (Table 1)
    assert abs(float(r.stdout.splitlines()[1].split()[0]) / 0.0313 - 1) < 0.002  # fixed abdomen
    assert list(tmp_path.iterdir()) == []  # writes nothing


def test_ci_installs_and_tests_as_the_readme_says():
    """.ci/run: the README's test command, step for step (it adds only timing and --durations)."""
    ci = (ROOT / ".ci" / "run").read_text()
    tests = next(b for b in _blocks("bash") if "pytest" in b).strip()
    steps = [s.strip() for s in tests.split("&&")]
    assert steps[0] == "python3 -m venv .venv" and steps[1] == ". .venv/bin/activate"
    for s in steps[2:]:
        pip = s.replace("pip install", "pip install --quiet", 1) if s.startswith("pip install") else s
        assert pip in ci or s in ci, s


def test_main_command_trains_the_shipped_default_briefly():
    main = next(b for b in _blocks("bash") if "agents/train.py" in b)
    train = main.split("&&")[-1]
    assert "--algo" not in train and "--budget-min 3" in train  # the default algorithm (ARS)
    assert 'pip install ".[rl,plot]"' in main  # rl brings sb3-contrib (pyproject; tests/envs/test_wheel_install.py)


def test_rl_extra_brings_every_algorithm_of_the_shipped_configs():
    """The `rl` extra (the README's main install) has SB3 and sb3-contrib with the same floor:
    train.py's default (ARS) and the tqc config need sb3-contrib, whose releases follow SB3's."""
    import tomllib

    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    rl = {re.split(r"[<>=~!]", r)[0]: r for r in extras["rl"]}
    assert rl["sb3-contrib"].removeprefix("sb3-contrib") == rl["stable-baselines3"].removeprefix("stable-baselines3")
    sys.path.insert(0, str(ROOT / "agents"))
    try:
        import train
    finally:
        sys.path.remove(str(ROOT / "agents"))
    contrib = {"ars", "tqc", "crossq"}  # flapgym.rl.algos.algo_class imports these from sb3_contrib
    shipped = {p.stem for p in (ROOT / "configs" / "agents").glob("*.yml")} & set(train.ALGOS)
    assert train.DEFAULT_ALGO in contrib and shipped & contrib
