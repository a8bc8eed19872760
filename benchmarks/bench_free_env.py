"""The free-flight batched env's speed against today's hover env, side by side on one core.

    NUMBA_NUM_THREADS=1 taskset -c 1 python benchmarks/bench_free_env.py [--rounds 5] [--steps 40]

Each round flies ``--steps`` wingbeats of ``gymnasium.make_vec(id, num_envs=64)`` (the batched
vector env: one simulator call per wingbeat for the 64 rows) for each id in turn, actions
near the id's nominal gait (its a = 0 plus U(-0.05, 0.05), so no episode ends early), and
counts the wingbeats per CPU second of this process (``time.process_time``, which other jobs
on the machine do not inflate). Rounds interleave the ids, so a change of the machine's load
hits both alike; the ratio of the medians is the figure. Written to
``benchmarks/results/closed_loop/free_env_speed.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

IDS = ("flapgym/MonarchHover-v0", "flapgym/MonarchFreeHover-v0", "flapgym/MonarchFreeHoverGust-v0")
OUT = Path(__file__).resolve().parent / "results" / "closed_loop" / "free_env_speed.json"


def _zero_action(venv) -> np.ndarray:
    eng = venv.unwrapped.engine if hasattr(venv, "unwrapped") else venv.engine
    return np.asarray(eng.map.to_action(eng.ref_gait), dtype=np.float32)


def main(argv=None) -> int:
    import gymnasium as gym

    import flapgym.envs  # noqa: F401

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--steps", type=int, default=40)
    p.add_argument("--num-envs", type=int, default=64)
    p.add_argument("--out", type=Path, default=OUT)
    a = p.parse_args(argv)
    envs = {i: gym.make_vec(i, num_envs=a.num_envs) for i in IDS}
    base = {i: _zero_action(e) for i, e in envs.items()}
    rng = np.random.default_rng(0)
    for i, e in envs.items():  # compile / warm up outside the timing
        e.reset(seed=0)
        e.step(np.tile(base[i], (a.num_envs, 1)))
    rates: dict[str, list[float]] = {i: [] for i in IDS}
    for r in range(a.rounds):
        for i, e in envs.items():
            e.reset(seed=r)
            acts = [np.clip(base[i] + rng.uniform(-0.05, 0.05, (a.num_envs, base[i].size)), -1, 1).astype(np.float32)
                    for _ in range(a.steps)]
            t0 = time.process_time()
            for act in acts:
                e.step(act)
            rates[i].append(a.steps * a.num_envs / (time.process_time() - t0))
    for e in envs.values():
        e.close()
    med = {i: float(np.median(v)) for i, v in rates.items()}
    res = {"num_envs": a.num_envs, "steps": a.steps, "rounds": a.rounds,
           "numba_threads": os.environ.get("NUMBA_NUM_THREADS"), "cpu_affinity": sorted(os.sched_getaffinity(0)),
           "machine": platform.processor() or platform.machine(),
           "wingbeats_per_cpu_s": rates, "median": med,
           "free_over_hover": med[IDS[1]] / med[IDS[0]], "free_gust_over_hover": med[IDS[2]] / med[IDS[0]]}
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(res, indent=2) + "\n")
    for i in IDS:
        print(f"{i:34s} {med[i]:8.0f} wingbeats per CPU s (median of {a.rounds} rounds)")
    print(f"free / hover: {res['free_over_hover']:.3f}; free gust / hover: {res['free_gust_over_hover']:.3f} "
          f"(cores {res['cpu_affinity']}, NUMBA_NUM_THREADS={res['numba_threads']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
