"""Speed of the Gymnasium environments, and the accuracy of their objective.

    python benchmarks/bench_envs.py            # single env and make_vec(64), MonarchHover-v0
    python benchmarks/bench_envs.py --accuracy # also J of the env settings vs the 1001-sample reference

Prints env steps per second (one step = one wingbeat) for

- one env made with ``gymnasium.make`` (all of Gymnasium's wrappers), random actions,
  resetting when an episode ends;
- the same near the paper's hover gait (small random perturbations of it: long episodes);
- ``gymnasium.make_vec(id, num_envs=64)`` (the batched vector env: one multi-threaded
  simulator call per step), random actions, total env-steps per second.

Targets (issue 5): single >= 1000 steps/s, make_vec(64) >= 2000 env-steps/s on a 2-core
machine. The figures depend on the load of the machine; the script prints the load average
and, in brackets, steps per CPU-second of this process (less sensitive to other jobs: on an
idle machine a single env runs at about that rate, and the vector env at up to cpus times it).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def bench_single(env_id: str, seconds: float, policy: str, **kw) -> float:
    import gymnasium as gym

    env = gym.make(env_id, **kw)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    a_ref = env.unwrapped.gait_to_action(env.unwrapped.engine.ref_gait)
    k = env.action_space.shape[0]

    def act():
        if policy == "random":
            return rng.uniform(-1, 1, k).astype(np.float32)
        return np.clip(a_ref + 0.01 * rng.standard_normal(k), -1, 1).astype(np.float32)

    for _ in range(20):  # warm up (compilation is cached, but the first calls load it)
        _, _, term, trunc, _ = env.step(act())
        if term or trunc:
            env.reset()
    n = 0
    t0, c0 = time.perf_counter(), time.process_time()
    while time.perf_counter() - t0 < seconds:
        for _ in range(50):
            _, _, term, trunc, _ = env.step(act())
            n += 1
            if term or trunc:
                env.reset()
    return n / (time.perf_counter() - t0), n / (time.process_time() - c0)


def bench_vec(env_id: str, num_envs: int, seconds: float, **kw) -> float:
    import gymnasium as gym

    venv = gym.make_vec(env_id, num_envs=num_envs, **kw)
    venv.reset(seed=0)
    rng = np.random.default_rng(0)
    shape = venv.action_space.shape
    for _ in range(3):
        venv.step(rng.uniform(-1, 1, shape).astype(np.float32))
    n = 0
    t0, c0 = time.perf_counter(), time.process_time()
    while time.perf_counter() - t0 < seconds:
        venv.step(rng.uniform(-1, 1, shape).astype(np.float32))
        n += num_envs
    return n / (time.perf_counter() - t0), n / (time.process_time() - c0)


def accuracy(task: str, n: int = 200) -> np.ndarray:
    """Relative J error of the env's settings vs the reference, over n random-policy wingbeats."""
    from flapgym.envs.engine import FlightEngine
    from flapgym.sim.simulate import REFERENCE_SAMPLES, Simulator

    eng = FlightEngine(task, 1)
    rng = np.random.default_rng(7)
    eng.reset_rows([0], [rng])
    ref = Simulator(eng.insect)
    errs = []
    while len(errs) < n:
        out = eng.step(rng.uniform(-1, 1, (1, eng.action_dim)))
        r = ref.wingbeat(eng.last_kins[0], eng.last_y0[0], n_samples=REFERENCE_SAMPLES)
        errs.append(abs(out["info"]["J"][0] / r["J"] - 1))
        if out["terminated"][0]:
            eng.reset_rows([0], [rng])
    return np.array(errs)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--id", default="flapgym/MonarchHover-v0")
    p.add_argument("--seconds", type=float, default=5.0)
    p.add_argument("--num-envs", type=int, default=64)
    p.add_argument("--accuracy", action="store_true")
    p.add_argument("--sim-rtol", type=float, default=None, help="override the env's integrator tolerance")
    p.add_argument("--n-samples", type=int, default=None, help="override the env's samples per wingbeat")
    args = p.parse_args()
    import flapgym.envs  # noqa: F401
    from flapgym.envs.engine import DEFAULT_N_SAMPLES, DEFAULT_SIM_RTOL

    kw = {}
    if args.sim_rtol is not None:
        kw["sim_rtol"] = args.sim_rtol
    if args.n_samples is not None:
        kw["n_samples"] = args.n_samples
    import numba

    print(f"{args.id}: sim_rtol {kw.get('sim_rtol', DEFAULT_SIM_RTOL):g}, n_samples {kw.get('n_samples', DEFAULT_N_SAMPLES)}, "
          f"numba threads {numba.config.NUMBA_NUM_THREADS}, cpus {os.cpu_count()}, load average {os.getloadavg()[0]:.2f}")
    s, sc = bench_single(args.id, args.seconds, "random", **kw)
    print(f"single env (gymnasium.make), random actions:        {s:8.0f} steps/s   ({sc:.0f} per CPU-second)")
    s2, sc2 = bench_single(args.id, args.seconds, "near-gait", **kw)
    print(f"single env (gymnasium.make), near the paper's gait: {s2:8.0f} steps/s   ({sc2:.0f} per CPU-second)")
    v, vc = bench_vec(args.id, args.num_envs, args.seconds, **kw)
    print(f"make_vec(num_envs={args.num_envs}), random actions:          {v:8.0f} env-steps/s ({vc:.0f} per CPU-second, all threads)")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    if args.accuracy:
        for task in ("monarch-hover", "fruitfly-hover"):
            e = accuracy(task)
            print(f"J vs 1001-sample rtol-2e-7 reference, {task}, {e.size} random-policy wingbeats: "
                  f"median {np.median(e):.1e}, max {e.max():.1e}")


if __name__ == "__main__":
    main()
