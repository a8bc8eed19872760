"""Cold-start CPU times: what a fresh install, container or CI job pays before its first step.

    python benchmarks/bench_coldstart.py                 # this tree
    python benchmarks/bench_coldstart.py --tree /other   # another checkout, same machine
    python benchmarks/bench_coldstart.py --tree /before --tree .   # side by side in one run
    python benchmarks/bench_coldstart.py --jit           # this tree without its ahead-of-time kernels

Each figure is the CPU time (user + system, ``resource.getrusage`` of the child) of a fresh
Python subprocess with ``NUMBA_CACHE_DIR`` pointed at a new empty folder, so nothing is
loaded from a compile cache:

- ``env``: import flapgym + gymnasium, ``make("flapgym/MonarchHover-v0")``, reset, one step;
- ``vector``: in the same process after ``env``, ``make_vec(..., num_envs=4)``, reset, one
  step (the batched kernel), reported as the extra CPU;
- ``simulate``: ``flapgym simulate --gait monarch-hover`` (the CLI);
- ``floquet``: ``flapgym floquet --gait monarch-hover`` (the variational model, Floquet);
- ``passive``: ``flapgym passive`` (the passive-abdomen model, 30 wingbeats);
- ``warm``: ``env`` again with the cache the first run filled;
- ``copy``: with that warm cache, the first step of a ``copy.deepcopy`` of a stepped env and of
  a pickled-and-unpickled one (no compile: both reuse the loaded kernels).

A tree installed with pip has the kernels compiled ahead of time (flapgym/sim/_aot.py; the
line ``ahead-of-time kernels`` says whether they are in use);
``--jit`` sets ``FLAPGYM_AOT=0`` in the children, which measures the just-in-time path of the
same tree. CPU seconds, not wall time: the machine may be shared. Prints one JSON object last.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

_ENV = r"""
import resource, sys, json
def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF); return r.ru_utime + r.ru_stime
import gymnasium as gym, flapgym
env = gym.make("flapgym/MonarchHover-v0"); env.reset(seed=0); env.step(env.action_space.sample())
out = {"env": cpu()}
if "vector" in sys.argv:
    v = gym.make_vec("flapgym/MonarchHover-v0", num_envs=4); v.reset(seed=0); v.step(v.action_space.sample())
    out["vector"] = cpu() - out["env"]
if "copy" in sys.argv:
    import copy, pickle
    e = gym.make("flapgym/MonarchHover-v0").unwrapped; e.reset(seed=0); e.step(e.action_space.sample())
    for how in ("deepcopy", "pickle"):
        c = copy.deepcopy(e) if how == "deepcopy" else pickle.loads(pickle.dumps(e))
        t0 = cpu(); c.step(c.action_space.sample()); out[how] = cpu() - t0
try:
    from flapgym.sim import _aot
    out["aot"] = _aot.status()
except ImportError:
    out["aot"] = "none in this tree"
print("RESULT " + json.dumps(out))
"""


def _child(args: list[str], cache: str, tree: Path, jit: bool = False) -> tuple[float, dict]:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=str(tree))
    if jit:
        env["FLAPGYM_AOT"] = "0"
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run([sys.executable, *args], env=env, capture_output=True, text=True, cwd=tempfile.gettempdir())
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed:\n{p.stderr[-3000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    res = {}
    for line in p.stdout.splitlines():
        if line.startswith("RESULT "):
            res = json.loads(line[7:])
    return cpu, res


def measure(tree: Path = ROOT, jit: bool = False) -> dict:
    out: dict = {}
    with tempfile.TemporaryDirectory(prefix="flapgym-cold-") as tmp:
        c1 = os.path.join(tmp, "env")
        total, r = _child(["-c", _ENV, "vector"], c1, tree, jit)
        out["env"] = r["env"]
        out["vector"] = r["vector"]
        out["env_process_total"] = total
        out["aot"] = r["aot"]
        _, r = _child(["-c", _ENV, "copy"], c1, tree, jit)
        out["warm_env"] = r["env"]
        out["deepcopy_first_step"] = r["deepcopy"]
        out["unpickled_first_step"] = r["pickle"]
        out["simulate"], _ = _child(["-m", "flapgym", "simulate", "--gait", "monarch-hover"],
                                    os.path.join(tmp, "sim"), tree, jit)
        out["floquet"], _ = _child(["-m", "flapgym", "floquet", "--gait", "monarch-hover"],
                                   os.path.join(tmp, "floquet"), tree, jit)
        out["passive"], _ = _child(["-m", "flapgym", "passive"], os.path.join(tmp, "passive"), tree, jit)
    return out


_ROWS = (
    ("env", "import + make + reset + first step, MonarchHover-v0", 1),
    ("vector", "+ first step of the batched vector env (4 envs)", 1),
    ("simulate", "flapgym simulate --gait monarch-hover", 1),
    ("floquet", "flapgym floquet --gait monarch-hover", 1),
    ("passive", "flapgym passive", 1),
    ("warm_env", "warm cache: import + make + reset + first step", 1),
    ("deepcopy_first_step", "warm cache: first step of a deep-copied env", 2),
    ("unpickled_first_step", "warm cache: first step of an unpickled env", 2),
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tree", type=Path, action="append", default=None,
                    help="flapgym checkout to measure (default: this one); repeat it to measure several "
                         "trees side by side in one run, one after the other")
    ap.add_argument("--jit", action="store_true", help="FLAPGYM_AOT=0: without the ahead-of-time kernels")
    a = ap.parse_args()
    trees = [t.resolve() for t in (a.tree or [ROOT])]
    res = [measure(t, a.jit) for t in trees]
    print("cold start, CPU seconds (fresh NUMBA_CACHE_DIR per run):")
    for i, (t, r) in enumerate(zip(trees, res)):
        print(f"  [{i}] {t}; ahead-of-time kernels: {r['aot']}")
    print(f"  {'':54s}" + "".join(f"{f'[{i}]':>9s}" for i in range(len(trees))))
    for key, label, digits in _ROWS:
        print(f"  {label:54s}" + "".join(f"{r[key]:9.{digits}f}" for r in res))
    print(json.dumps(res[0] if len(res) == 1 else dict(zip(map(str, trees), res))))


if __name__ == "__main__":
    main()
