"""The reinforcement-learning protocol of docs/agents.md, end to end: train, compare, summarize, table.

    python benchmarks/rl_protocol.py --out runs/protocol                 # the full protocol (hours)
    python benchmarks/rl_protocol.py --out runs/protocol --dry-run       # print the commands only
    python benchmarks/rl_protocol.py --out /tmp/p --quick                # a minute: tiny runs, same pipeline
    python benchmarks/rl_protocol.py --out runs/protocol --write-docs    # also put the table into the docs

Cases: hover (flapgym/MonarchHover-v0), hover with the abdomen fixed (``abdomen: false``) and
climb (flapgym/MonarchClimb-v0), each trained with the shipped default algorithm and config
(``agents/train.py`` without ``--algo``) for ``--budget-min`` minutes of wall time on the
report seeds 100, 101, 102 (not used for tuning), then ``agents/compare.py`` against the
optimizer's gait of the same problem (benchmarks/results/optimizer_gaits/) and
``agents/summarize.py`` over all of them (the abdomen question). The table (``protocol.md``,
``protocol.json`` in ``--out``) gives, per case, the median and spread over seeds of J /
optimizer on the learned gait's periodic orbit and whether the bar holds: J <= 1.02 x
(hover) or 1.03 x (the others), steady |dv| <= 1e-4 m/s, drift <= 1e-5 m per wingbeat and,
for hover, within 2 cm of the start. ``--write-docs`` replaces the block between
``<!-- rl-protocol:begin -->`` and ``<!-- rl-protocol:end -->`` of docs/agents.md with it (copy
``OUT/protocol.md``, ``protocol.json`` and ``summary/summary.md`` to benchmarks/results/rl_protocol/
too: ``benchmarks/docs_blocks.py`` regenerates the docs' blocks from there, and its test fails
on a block that differs). ``--jobs 2`` runs two trainings at a time, each pinned to its own core (taskset).
Everything is written inside ``--out``. A rerun with the same ``--out`` keeps every job that
had finished (its ``compare.json`` written, its training of the same budget and of the config
the job would resolve now: env, seed, the shipped default algorithm, its hyperparameters and
env keywords) and runs only the rest, so an interrupted protocol loses nothing it had finished and cases can be
run in separate sittings (``--cases hover`` now, the others later, then all for the table);
``--fresh`` runs everything again.
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
GAITS = ROOT / "benchmarks" / "results" / "optimizer_gaits"
SEEDS = (100, 101, 102)
# name: (env id, env kwargs, optimizer gait, J bar, position bar (m) or None)
CASES: dict[str, tuple[str, dict[str, Any], str, float, float | None]] = {
    "hover": ("flapgym/MonarchHover-v0", {}, "monarch-hover.yaml", 1.02, 0.02),
    "hover-noab": ("flapgym/MonarchHover-v0", {"abdomen": False}, "monarch-hover-fixed-abdomen.yaml", 1.03, None),
    "climb": ("flapgym/MonarchClimb-v0", {}, "monarch-climb.yaml", 1.03, None),
}
DV_BAR, DRIFT_BAR = 1e-4, 1e-5
BEGIN, END = "<!-- rl-protocol:begin -->", "<!-- rl-protocol:end -->"


def commands(out: Path, cases: list[str], seeds: list[int], budget_min: float, quick: bool) -> list[dict[str, Any]]:
    """One job per (case, seed): its train and compare command lines."""
    py = sys.executable
    jobs = []
    for case in cases:
        env_id, kw, gait, _, _ = CASES[case]
        for s in seeds:
            run, cmp = out / "runs" / f"{case}-s{s}", out / "cmp" / f"{case}-s{s}"
            train = [py, str(ROOT / "agents" / "train.py"), "--env", env_id, "--seed", str(s), "--out", str(run)]
            train += ["--budget-min", f"{budget_min:g}"] if not quick else [
                "--timesteps", "300", "--algo", "sac", "--conf", str(ROOT / "configs" / "agents" / "smoke.yml"), "--eval-freq", "150",
                "--eval-episodes", "1", "--steady-wingbeats", "12"]
            if kw:
                train += ["--env-kwargs", json.dumps(kw)]
            train += ["--quiet"]
            compare = [py, str(ROOT / "agents" / "compare.py"), "--rl", str(run), "--optimizer", str(GAITS / gait),
                       "--out", str(cmp)] + (["--wingbeats", "12", "--polish-maxiter", "0"] if quick else [])
            jobs.append({"case": case, "seed": s, "run": run, "cmp": cmp, "train": train, "compare": compare})
    return jobs


def _train_module():
    """agents/train.py as a module: the shipped default algorithm and its config, read the way
    the trainings read them (it imports neither torch nor SB3 at load)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("flapgym_agents_train", ROOT / "agents" / "train.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def expected_config(job: dict[str, Any], quick: bool, T=None) -> dict[str, Any]:
    """What the job's training resolves (``config.yml``'s env_id, algo, seed, hyperparams and
    env_kwargs) with the shipped default of today (``--quick``: SAC with smoke.yml)."""
    T = T or _train_module()
    env_id, kw = CASES[job["case"]][:2]
    algo = "sac" if quick else T.DEFAULT_ALGO
    hp = T.load_hyperparams(algo, env_id, ROOT / "configs" / "agents" / "smoke.yml" if quick else None)
    return {"env_id": env_id, "algo": algo, "seed": job["seed"], "hyperparams": hp,
            "env_kwargs": T.merged_env_kwargs(hp, kw)}


def finished(job: dict[str, Any], budget_min: float | None, expected: dict[str, Any]) -> bool:
    """Whether ``job`` ran to the end before with what it would run now: its compare.json
    exists, its training had the budget ``budget_min`` (None for the quick runs) and resolved
    the ``expected`` config (:func:`expected_config`: a changed shipped default runs again)."""
    try:
        ts = json.loads((job["run"] / "train_summary.json").read_text())
        cfg = yaml.safe_load((job["run"] / "config.yml").read_text())
        cmp = json.loads((job["cmp"] / "compare.json").read_text())
    except (OSError, ValueError, yaml.YAMLError):
        return False
    return (isinstance(cfg, dict) and all(cfg.get(k) == v for k, v in expected.items())
            and ts.get("budget_min") == budget_min and cmp.get("seed") == job["seed"])


def run_jobs(jobs: list[dict[str, Any]], n_jobs: int, log) -> None:
    """Each job's train then compare; ``n_jobs`` at a time, job i pinned to core i mod n_jobs."""
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    pin = shutil.which("taskset") if n_jobs > 1 else None
    if pin:
        env["NUMBA_NUM_THREADS"] = "1"  # one core each: the batched simulator's threads too
    pending = list(jobs)
    running: list[tuple[subprocess.Popen, dict[str, Any], str, int]] = []
    while pending or running:
        while pending and len(running) < n_jobs:
            slot = next(i for i in range(n_jobs) if i not in {r[3] for r in running})
            job = pending.pop(0)
            running.append((_start(job, "train", env, pin, slot, log), job, "train", slot))
        p, job, stage, slot = running.pop(0)
        rc = p.wait()
        if rc != 0:
            raise SystemExit(f"rl_protocol.py: error: {stage} of {job['case']} seed {job['seed']} exited {rc} "
                             f"(log: {job['cmp' if stage == 'compare' else 'run'] / (stage + '.log')})")
        if stage == "train":
            running.insert(0, (_start(job, "compare", env, pin, slot, log), job, "compare", slot))


def _start(job, stage, env, pin, slot, log) -> subprocess.Popen:
    folder = job["cmp"] if stage == "compare" else job["run"]
    folder.mkdir(parents=True, exist_ok=True)
    cmd = ([pin, "-c", str(slot)] if pin else []) + job[stage]
    log(f"[{job['case']} seed {job['seed']}] {stage}: {shlex.join(cmd)}")
    fh = open(folder / f"{stage}.log", "w")
    return subprocess.Popen(cmd, stdout=fh, stderr=subprocess.STDOUT, env=env, cwd=str(folder))


def table(jobs: list[dict[str, Any]]) -> tuple[str, dict[str, Any]]:
    """The protocol table (Markdown) and its data, from the jobs' compare.json files."""
    res: dict[str, Any] = {"cases": {}}
    md = ["| case | seeds | J / optimizer, median (spread) | bar | max abs(dv) (m/s) | drift per wingbeat (m) "
          "| distance from start (m) | steps | meets the bar |", "|---|---|---|---|---|---|---|---|---|"]
    for case in dict.fromkeys(j["case"] for j in jobs):
        _, _, gait, jbar, pbar = CASES[case]
        rows = []
        for j in (j for j in jobs if j["case"] == case):
            d = json.loads((j["cmp"] / "compare.json").read_text())
            s, ts = d["steady"], d.get("train_summary") or {}
            ok = (d["J_ratio_learned_to_yardstick"] <= jbar and s["dv_max"] <= DV_BAR
                  and s["position_drift_per_wingbeat_max"] <= DRIFT_BAR
                  and (pbar is None or s["position_error_max"] <= pbar))
            rows.append({"seed": j["seed"], "J_ratio": d["J_ratio_learned_to_yardstick"], "dv_max": s["dv_max"],
                         "drift": s["position_drift_per_wingbeat_max"], "distance": s["position_error_max"],
                         "steps": ts.get("timesteps"), "meets_bar": bool(ok),
                         "best_model_criteria_met": (ts.get("best_model") or {}).get("criteria_met")})
        r = np.array([x["J_ratio"] for x in rows])
        med = float(np.median(r))
        res["cases"][case] = {"optimizer_gait": gait, "J_bar": jbar, "position_bar": pbar, "runs": rows,
                              "J_ratio_median": med, "J_ratio_min": float(r.min()), "J_ratio_max": float(r.max()),
                              "median_meets_J_bar": med <= jbar}
        bar = f"J <= {jbar} x, abs(dv) <= {DV_BAR:g}, drift <= {DRIFT_BAR:g}" + (
            f", within {pbar:g} m" if pbar else "")
        steps = ", ".join("-" if x["steps"] is None else f"{x['steps']:,}" for x in rows)
        md.append(f"| {case} | {', '.join(str(x['seed']) for x in rows)} | {med:.4f} ({r.min():.4f}-{r.max():.4f}) "
                  f"| {bar} | {max(x['dv_max'] for x in rows):.1e} | {max(x['drift'] for x in rows):.1e} "
                  f"| {max(x['distance'] for x in rows):.3f} | {steps} "
                  f"| {sum(x['meets_bar'] for x in rows)} of {len(rows)} |")
    return "\n".join(md), res


def write_block(path: Path, block: str) -> None:
    """Replace the text between the protocol markers of ``path`` with ``block``."""
    from flapgym._files import replace_marked_block
    from flapgym.errors import FlapgymValueError

    try:
        replace_marked_block(path, BEGIN, END, block)
    except FlapgymValueError as e:
        raise SystemExit(f"rl_protocol.py: error: {e}") from None


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, required=True, help="output folder (everything is written inside it)")
    p.add_argument("--cases", nargs="+", choices=list(CASES), default=list(CASES))
    p.add_argument("--seeds", nargs="+", type=int, default=list(SEEDS), help="report seeds (default 100 101 102)")
    p.add_argument("--budget-min", type=float, default=30.0, help="wall minutes per training")
    p.add_argument("--jobs", type=int, default=1, help="trainings at a time, each pinned to its own core")
    p.add_argument("--quick", action="store_true", help="300-step trainings with configs/agents/smoke.yml (a test)")
    p.add_argument("--dry-run", action="store_true", help="print the commands, run nothing")
    p.add_argument("--fresh", action="store_true", help="run every job again, also those that had finished")
    p.add_argument("--write-docs", action="store_true", help="put the table into the docs' protocol blocks")
    p.add_argument("--docs", type=Path, nargs="+", default=[ROOT / "docs" / "agents.md"],
                   help="files whose protocol block --write-docs replaces")
    a = p.parse_args(argv)
    if a.budget_min <= 0 or a.jobs < 1:
        p.error("--budget-min must be > 0 and --jobs >= 1")
    jobs = commands(a.out, a.cases, a.seeds, a.budget_min, a.quick)
    if a.dry_run:
        for j in jobs:
            print(shlex.join(j["train"]))
            print(shlex.join(j["compare"]))
        print(shlex.join([sys.executable, str(ROOT / "agents" / "summarize.py"), "--cmp",
                          *[str(j["cmp"]) for j in jobs], "--out", str(a.out / "summary")]))
        return 0
    a.out.mkdir(parents=True, exist_ok=True)
    T = None if a.fresh else _train_module()
    todo = jobs if a.fresh else [j for j in jobs if not finished(j, None if a.quick else a.budget_min,
                                                                  expected_config(j, a.quick, T))]
    for j in jobs:
        if j not in todo:
            print(f"[{j['case']} seed {j['seed']}] finished before, kept: {j['cmp'] / 'compare.json'}", flush=True)
    run_jobs(todo, a.jobs, lambda m: print(m, flush=True))
    subprocess.run([sys.executable, str(ROOT / "agents" / "summarize.py"), "--cmp", *[str(j["cmp"]) for j in jobs],
                    "--out", str(a.out / "summary")], check=True, stdout=subprocess.DEVNULL)
    md, res = table(jobs)
    how = "300-step smoke trainings, not results" if a.quick else f"{a.budget_min:g} min each"
    only = "" if a.cases == list(CASES) else " --cases " + " ".join(a.cases)
    note = (f"Protocol: `python benchmarks/rl_protocol.py --out OUT{' --quick' if a.quick else ''}{only}` (seeds "
            f"{', '.join(map(str, a.seeds))}, {how}); per-run tables and the abdomen question: "
            f"`OUT/summary/summary.md`.")
    block = f"{md}\n\n{note}"
    (a.out / "protocol.md").write_text(block + "\n")
    res.update(seeds=a.seeds, budget_min=None if a.quick else a.budget_min, quick=a.quick)
    (a.out / "protocol.json").write_text(json.dumps(res, indent=2))
    if a.write_docs:
        for f in a.docs:
            write_block(f, block)
    print(block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
