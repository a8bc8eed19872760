"""Compile CPU per kernel of a flapgym workload (numba's compile events, exclusive of callees).

    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/compile_profile.py env [vector]
    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/compile_profile.py simulate
    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/compile_profile.py floquet
    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/compile_profile.py passive

``env``: import, make, reset and one step of flapgym/MonarchHover-v0 (``vector``: then the
batched vector env's first step as well); ``simulate``: ``flapgym simulate --gait
monarch-hover``; ``floquet``: ``flapgym floquet --gait monarch-hover``; ``passive``:
``flapgym passive``. Point ``NUMBA_CACHE_DIR`` at a new empty folder, or nothing compiles. Prints
the process CPU time and, per compiled function, its exclusive compile CPU (its callees'
compiles subtracted) and how many versions of it were compiled (a count above 1 is a kernel
compiled once per argument type).
"""

import sys
import time
from collections import defaultdict

from numba.core import event

stack: list[list] = []  # [name, start CPU, CPU of nested compiles]
exclusive: dict[str, float] = defaultdict(float)
versions: dict[str, int] = defaultdict(int)


class CompileTimes(event.Listener):
    def on_start(self, ev):
        stack.append([ev.data["dispatcher"].py_func.__qualname__, time.process_time(), 0.0])

    def on_end(self, ev):
        name, t0, nested = stack.pop()
        d = time.process_time() - t0
        exclusive[name] += d - nested
        versions[name] += 1
        if stack:
            stack[-1][2] += d


event.register("numba:compile", CompileTimes())
t0 = time.process_time()
if sys.argv[1:2] == ["env"]:
    import gymnasium as gym

    import flapgym  # noqa: F401  (registers the ids)

    env = gym.make("flapgym/MonarchHover-v0")
    env.reset(seed=0)
    env.step(env.action_space.sample())
    if "vector" in sys.argv:
        v = gym.make_vec("flapgym/MonarchHover-v0", num_envs=4)
        v.reset(seed=0)
        v.step(v.action_space.sample())
elif sys.argv[1:2] in (["simulate"], ["floquet"], ["passive"]):
    from flapgym.cli import main

    main(sys.argv[1:2] + (["--gait", "monarch-hover"] if sys.argv[1] != "passive" else []))
else:
    raise SystemExit("usage: compile_profile.py env [vector] | simulate | floquet | passive")
print(f"TOTAL {time.process_time() - t0:.1f} s CPU; compile (exclusive) {sum(exclusive.values()):.1f}")
for name, s in sorted(exclusive.items(), key=lambda kv: -kv[1])[:40]:
    print(f"{s:7.2f} {versions[name]:3d} {name}")
