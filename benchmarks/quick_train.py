"""What the README's main command's short training reaches: the shipped default for a few minutes, on a few seeds.

    python benchmarks/quick_train.py --out runs/quick_train                  # seeds 0 1 2, 3 minutes each
    python benchmarks/quick_train.py --out runs/quick_train --dry-run        # the commands only

Each seed runs ``agents/train.py --env flapgym/MonarchHover-v0 --seed S --budget-min B``
(the README's main command with its seed and budget), one after the other, pinned to one core
(``taskset -c CORE``, ``NUMBA_NUM_THREADS=1``, ``nice -n 5``) so that seeds do not share a core.
Per seed, ``--results`` (default ``benchmarks/results/quick_train/``) receives ``seed-S.json``:
the command, the wingbeats trained, the best model's steady J, the optimizer gait's J and their
ratio, whether the best model met the selection (periodic, within 2 cm of the start), its
distance from the start, train.py's last line, the training's CPU and wall seconds and the load
average before and after. A seed whose file holds the same command is kept (an interrupted run
loses nothing finished; ``--fresh`` runs them again). Training output goes to ``--out``.
``benchmarks/docs_blocks.py`` turns the files into the README's quick-training sentence.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shlex
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results" / "quick_train"
ENV_ID = "flapgym/MonarchHover-v0"


def train_command(seed: int, budget_min: float, out: Path) -> list[str]:
    """The README's main training command for one seed (the user-facing part of the run)."""
    return ["python", "agents/train.py", "--env", ENV_ID, "--seed", str(seed), "--budget-min", f"{budget_min:g}",
            "--out", str(out / f"seed-{seed}"), "--quiet"]


def run_seed(seed: int, budget_min: float, out: Path, core: int) -> dict:
    cmd = train_command(seed, budget_min, out)
    full = ["nice", "-n", "5", "taskset", "-c", str(core), sys.executable, *cmd[1:]]
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    load0 = os.getloadavg()
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    r = subprocess.run(full, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.time() - t0
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        raise SystemExit(f"quick_train.py: error: seed {seed} failed ({r.returncode}):\n{r.stderr[-2000:]}")
    s = json.loads((ROOT / out / f"seed-{seed}" / "train_summary.json").read_text())
    b, ref = s["best_model"], s["optimizer"]
    return {
        "command": shlex.join(cmd), "run_as": f"NUMBA_NUM_THREADS=1 nice -n 5 taskset -c {core}",
        "env_id": ENV_ID, "seed": seed, "budget_min": budget_min, "algo": s["algo"], "timesteps": s["timesteps"],
        "best_model": b, "optimizer": ref, "J_ratio": b["J_mean"] / ref["J"],
        "periodic_on_target": bool(b["criteria_met"]), "distance_from_start_m": b["position_error_max"],
        "last_line": r.stdout.strip().splitlines()[-1], "cpu_s": (c1.ru_utime + c1.ru_stime) - (c0.ru_utime + c0.ru_stime),
        "wall_s": wall, "loadavg_before": load0[0], "loadavg_after": os.getloadavg()[0],
        "date": time.strftime("%Y-%m-%d %H:%M"), "machine": f"{platform.machine()}, {os.cpu_count()} cpus",
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, required=True, help="folder of the training runs")
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--budget-min", type=float, default=3.0, help="wall minutes per training (README: 3)")
    p.add_argument("--core", type=int, default=1, help="the core each training is pinned to")
    p.add_argument("--results", type=Path, default=RESULTS, help="folder of the per-seed JSON files")
    p.add_argument("--fresh", action="store_true", help="run seeds again whose results file exists")
    p.add_argument("--dry-run", action="store_true", help="print the commands, run nothing")
    a = p.parse_args(argv)
    if not a.budget_min > 0:
        p.error(f"--budget-min must be > 0, got {a.budget_min}")
    if a.dry_run:
        for s in a.seeds:
            print(shlex.join(train_command(s, a.budget_min, a.out)))
        return 0
    a.results.mkdir(parents=True, exist_ok=True)
    for s in a.seeds:
        f = a.results / f"seed-{s}.json"
        cmd = shlex.join(train_command(s, a.budget_min, a.out))
        if not a.fresh and f.exists() and json.loads(f.read_text()).get("command") == cmd:
            print(f"seed {s}: kept {f}", flush=True)
            continue
        res = run_seed(s, a.budget_min, a.out, a.core)
        f.write_text(json.dumps(res, indent=2) + "\n")
        print(f"seed {s}: {res['last_line']} ({res['timesteps']:,} wingbeats, {res['cpu_s']:.0f} s CPU)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
