"""Compile CPU per kernel of a flapgym workload (numba's compile events, exclusive of callees).

    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/compile_profile.py env [vector]
    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/compile_profile.py simulate

``env``: import, make, reset and one step of flapgym/MonarchHover-v0 (``vector``: then the
batched vector env's first step as well); ``simulate``: ``flapgym simulate --gait
monarch-hover``. Point ``NUMBA_CACHE_DIR`` at a new empty folder, or nothing compiles. Prints
the process CPU time and, per compiled function, its exclusive compile CPU (its callees'
compiles subtracted) and how many versions of it were compiled (a count above 1 is a kernel
compiled once per argument type).
"""
import sys, time, json, os
from collections import defaultdict
from numba.core import event as ev

stack = []
excl = defaultdict(float); incl = defaultdict(float); count = defaultdict(int)

class L(ev.Listener):
    def on_start(self, event):
        stack.append([event.data["dispatcher"].py_func.__qualname__ + str(event.data["args"])[:0], time.process_time(), 0.0])
    def on_end(self, event):
        name, t0, child = stack.pop()
        d = time.process_time() - t0
        excl[name] += d - child; incl[name] += d; count[name] += 1
        if stack: stack[-1][2] += d
ev.register("numba:compile", L())
t0 = time.process_time()
what = sys.argv[1]
if what == "env":
    import gymnasium as gym, flapgym
    env = gym.make("flapgym/MonarchHover-v0"); env.reset(seed=0); env.step(env.action_space.sample())
    t_env = time.process_time()
    if "vector" in sys.argv:
        v = gym.make_vec("flapgym/MonarchHover-v0", num_envs=4); v.reset(seed=0); v.step(v.action_space.sample())
elif what == "simulate":
    from flapgym.cli import main
    try: main(["simulate", "--gait", "monarch-hover"])
    except SystemExit: pass
tot = time.process_time() - t0
rows = sorted(excl.items(), key=lambda kv: -kv[1])
print(f"TOTAL {tot:.1f} s CPU; compile excl sum {sum(excl.values()):.1f}")
for k, v in rows[:40]:
    print(f"{v:7.2f} {count[k]:3d} {k}")
