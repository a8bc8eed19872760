"""Warm speed of several flapgym trees side by side in ONE process, interleaved (CPU time).

    taskset -c 1 python benchmarks/bench_inprocess.py --tree /work/base --tree . [--rounds 16]

Each tree's ``flapgym/`` is copied to a temporary folder as the package ``flapgym_<i>`` (its
absolute imports renamed), so all of them load into one interpreter; then, per gait and per
path, the trees' calls alternate in chunks of about 20 ms (order reversed every round) and the
median per-wingbeat CPU time of each is compared with the first tree's. Running them in one
process, a chunk apart, cancels the load changes that make separate runs on a shared machine
differ by 5-10 %; the rounds' spread is about 1-2 %. The paths are ``flapgym bench``'s: one
wingbeat (``traj``), one wingbeat with the 1001-sample objective (``obj``), and 16 rows
batched on one thread (``btraj``, ``bobj``).

A tree with ahead-of-time kernels (flapgym/sim/_aot.py) gets them compiled into its copy
(about a minute of CPU per tree, before any timing), as its install would: the copy's renamed
sources are what its stamp must match. ``--aot off`` runs every tree just in time.

Prints one line per gait: the first tree's time per call, then each other tree's speed
relative to it (above 1: faster).
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def _copy_as(tree: Path, name: str, dest: Path) -> None:
    src = tree / "flapgym"
    if not (src / "__init__.py").is_file():
        raise SystemExit(f"--tree {tree}: no flapgym package there")
    shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    subs = [(r"\bfrom flapgym(\.| )", rf"from {name}\1"), (r"\bimport flapgym\.", f"import {name}."),
            (r"\bimport flapgym\b(?!_)", f"import {name} as flapgym"), (r"([\"'])flapgym\.", rf"\1{name}.")]
    for py in (dest / name).rglob("*.py"):
        text = py.read_text()
        for pat, rep in subs:
            text = re.sub(pat, rep, text)
        py.write_text(text)


def _paths(name: str, gait: str, batch: int = 16) -> dict:
    pkg = importlib.import_module(name)
    sm = importlib.import_module(f"{name}.sim.simulate")
    gm = importlib.import_module(f"{name}.model.gait")
    g = pkg.load_gait(gait)
    insect = gm.gait_insect(gait) or "monarch"
    sim = sm.Simulator(insect)
    kin = g.kin()
    y0 = np.array([0.0, 0.0, 0.0, *g.v0])
    rng = np.random.default_rng(0)
    kins = np.tile(kin, (batch, 1))
    v0s = np.asarray(g.v0) + rng.normal(0, 1e-3, (batch, 3)) * [1, 0, 1]
    sb = sm.simulate_batch
    return {"traj": lambda: sim.wingbeat(kin, y0, outputs=False, n_samples=2, copy=False),
            "obj": lambda: sim.wingbeat(kin, y0, outputs=True, copy=False),
            "btraj": lambda: sb(insect, kins, v0s, objective=False, n_samples=2),
            "bobj": lambda: sb(insect, kins, v0s, objective=True)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--tree", action="append", type=Path, required=True, help="a checkout (repeat; the first is the reference)")
    p.add_argument("--rounds", type=int, default=16)
    p.add_argument("--gaits", default="monarch-hover,monarch-climb,hawkmoth-hover")
    p.add_argument("--paths", default="traj,obj,btraj,bobj")
    p.add_argument("--aot", choices=("build", "off"), default="build",
                   help="build: compile each tree's ahead-of-time kernels into its copy (if it has them); "
                        "off: every tree just in time (FLAPGYM_AOT=0)")
    a = p.parse_args(argv)
    if len(a.tree) < 2:
        raise SystemExit("--tree: give at least two trees")
    import numba

    numba.set_num_threads(1)
    tmp = Path(tempfile.mkdtemp(prefix="flapgym_sbs_"))
    try:
        names = []
        for i, t in enumerate(a.tree):
            names.append(f"flapgym_{i}")
            _copy_as(t.resolve(), names[-1], tmp)
            if a.aot == "build" and (tmp / names[-1] / "sim" / "_aot.py").is_file():
                subprocess.run([sys.executable, "-m", f"{names[-1]}.sim._aot"], check=True,
                               env=dict(os.environ, PYTHONPATH=str(tmp)))
        if a.aot == "off":
            os.environ["FLAPGYM_AOT"] = "0"
        sys.path.insert(0, str(tmp))
        print("trees:", ", ".join(f"{n} = {t}" for n, t in zip(names, a.tree)), flush=True)
        for n in names:
            if (tmp / n / "sim" / "_aot.py").is_file():
                print(f"  {n} ahead-of-time kernels:", importlib.import_module(f"{n}.sim._aot").status(), flush=True)
        for gait in a.gaits.split(","):
            calls = [_paths(n, gait) for n in names]
            line = []
            for k in a.paths.split(","):
                fs = [c[k] for c in calls]
                for f in fs:
                    f()  # compile
                t0 = time.process_time()
                fs[0]()
                n = max(1, int(0.02 / max(time.process_time() - t0, 1e-6)))
                times = [[] for _ in fs]
                for r in range(a.rounds):
                    for i in (range(len(fs)) if r % 2 == 0 else reversed(range(len(fs)))):
                        t0 = time.process_time()
                        for _ in range(n):
                            fs[i]()
                        times[i].append((time.process_time() - t0) / n)
                med = [float(np.median(x)) for x in times]
                line.append(f"{k} {med[0] * 1e6:.0f} us " + " ".join(f"{med[0] / m:.3f}" for m in med[1:]))
            print(f"{gait:15s}", " | ".join(line), flush=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
