"""``flapgym bench``: wingbeats per second of the compiled simulator (medians over repeats)."""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

__all__ = ["register", "run", "measure", "measure_free"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="simulator speed: wingbeats per second (one core, and the batch on all cores)",
                       description="Median wingbeats per second over repeats: trajectory only, trajectory plus "
                                   "the 1001-sample reference objective, and the batched path.")
    p.add_argument("--gait", default="monarch-hover", help="shipped gait or gait file to fly (default monarch-hover)")
    p.add_argument("--repeats", type=int, default=7, help="timing repeats, 1 to 1000 (default 7)")
    p.add_argument("--seconds", type=float, default=0.4, help="time per repeat, > 0 to 60 s (default 0.4 s)")
    p.add_argument("--batch", type=int, default=64, help="gaits per batched call, 1 to 4096 (default 64)")
    p.add_argument("--body", default="prescribed",
                   help="prescribed (default: the figures above) or free: CPU seconds per wingbeat of the free "
                        "thorax beside the prescribed one on the same gait, one thread (docs/model.md, Free thorax)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _rate(fn, n_per_call: int, repeats: int, seconds: float, clock=time.perf_counter) -> float:
    """Median calls x ``n_per_call`` per second of ``clock`` (wall by default; ``time.process_time``
    for CPU) over ``repeats`` timed runs of about ``seconds`` each."""
    fn()  # warm (compilation, buffers)
    rates = []
    for _ in range(repeats):
        k = 0
        t0 = clock()
        while True:
            fn()
            k += 1
            dt = clock() - t0
            if dt >= seconds:
                break
        rates.append(k * n_per_call / dt)
    return statistics.median(rates)


def measure(gait: str = "monarch-hover", repeats: int = 7, seconds: float = 0.4, batch: int = 64) -> dict:
    """Median wingbeats/s; single paths and the batch on one thread, the batch also on all cores."""
    import numba

    import flapgym
    from flapgym.model.gait import gait_insect
    from flapgym.sim.simulate import Simulator, simulate_batch

    g = flapgym.load_gait(gait)
    insect = gait_insect(gait) or "monarch"
    sim = Simulator(insect)
    kin = g.kin()
    y0 = np.array([0.0, 0.0, 0.0, *g.v0])
    rng = np.random.default_rng(0)
    # the batch: the same gait with slightly different initial velocities (so no row is cached)
    kins = np.tile(kin, (batch, 1))
    v0s = np.asarray(g.v0) + rng.normal(0, 1e-3, (batch, 3)) * [1, 0, 1]
    out = {"gait": gait, "insect": insect, "machine": platform.machine(), "cpu_count": os.cpu_count()}
    prev = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        # trajectory only: x(T), v(T) (no sample grid); trajectory + objective: the 1001-sample grid
        out["trajectory_per_s"] = _rate(lambda: sim.wingbeat(kin, y0, outputs=False, n_samples=2, copy=False), 1, repeats, seconds)
        out["trajectory_objective_per_s"] = _rate(lambda: sim.wingbeat(kin, y0, outputs=True, copy=False), 1, repeats, seconds)
        out["batch_objective_per_s_1thread"] = _rate(
            lambda: simulate_batch(insect, kins, v0s, objective=True), batch, repeats, seconds)
        out["batch_trajectory_per_s_1thread"] = _rate(
            lambda: simulate_batch(insect, kins, v0s, objective=False, n_samples=2), batch, repeats, seconds)
        numba.set_num_threads(prev)
        out["batch_objective_per_s_all_cores"] = _rate(
            lambda: simulate_batch(insect, kins, v0s, objective=True), batch, repeats, seconds)
        out["threads_all_cores"] = prev
    finally:
        numba.set_num_threads(prev)
    r = flapgym.simulate(insect, g)
    out["rhs_evaluations_per_wingbeat"] = r.nfev
    out["flapgym_version"] = flapgym.__version__
    from flapgym.sim import _aot

    out["ahead_of_time_kernels"] = _aot.status()
    return out


def _cpu_per_call(fn, repeats: int, seconds: float) -> float:
    """Median CPU seconds (this process) per call of ``fn``."""
    return 1.0 / _rate(fn, 1, repeats, seconds, time.process_time)


def measure_free(gait: str = "monarch-hover", repeats: int = 7, seconds: float = 0.4) -> dict:
    """CPU seconds per wingbeat of the free thorax and of the prescribed model on the same gait,
    side by side in one process on one thread (``Simulator.run``, the same entry for both;
    the free flight from the gait's own initial thorax state), their repeats interleaved;
    their ratios (medians of the paired repeats')."""
    import numba

    import flapgym
    from flapgym.model.gait import gait_insect
    from flapgym.sim.free import initial_free_state
    from flapgym.sim.simulate import Simulator

    g = flapgym.load_gait(gait)
    insect = gait_insect(gait) or "monarch"
    sim = Simulator(insect)
    kin = g.kin()
    y0 = np.array([0.0, 0.0, 0.0, *g.v0])
    yf = initial_free_state(kin, v0=g.v0)
    out = {"gait": gait, "insect": insect, "machine": platform.machine(), "timer": "CPU (process_time), 1 thread"}
    prev = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        for name, kw in (("trajectory", dict(objective=False, n_samples=2)), ("objective", dict(objective=True))):
            # the two models' repeats interleaved, so that a load change on a shared machine
            # falls on both; the ratio is the median of the paired repeats' ratios
            pres, free = [], []
            for _ in range(repeats):
                pres.append(_cpu_per_call(lambda: sim.run(kin, y0, model="prescribed", **kw), 1, seconds))
                free.append(_cpu_per_call(lambda: sim.run(kin, yf, model="free", **kw), 1, seconds))
            out[f"{name}_cpu_s_prescribed"] = statistics.median(pres)
            out[f"{name}_cpu_s_free"] = statistics.median(free)
            out[f"{name}_ratio"] = statistics.median(f / p for f, p in zip(free, pres))
    finally:
        numba.set_num_threads(prev)
    rp = sim.run(kin, y0, model="prescribed", objective=False)
    rf = sim.run(kin, yf, model="free", objective=False)
    out["steps_prescribed"], out["steps_free"] = int(rp.n_steps[0]), int(rf.n_steps[0])
    out["rhs_evaluations_prescribed"], out["rhs_evaluations_free"] = int(rp.nfev[0]), int(rf.nfev[0])
    out["flapgym_version"] = flapgym.__version__
    from flapgym.sim import _aot

    out["ahead_of_time_kernels"] = _aot.status()
    return out


def run(args: argparse.Namespace) -> int:
    from flapgym.cli import print_json
    from flapgym.cli._checks import check_float, check_int

    check_int("--repeats", args.repeats, 1, 1000)
    check_float("--seconds", args.seconds, 0.0, 60.0, lo_open=True)
    check_int("--batch", args.batch, 1, 4096)
    from flapgym.errors import FlapgymValueError
    from flapgym.sim.simulate import BODIES

    if args.body not in BODIES:
        raise FlapgymValueError(f"--body must be one of {', '.join(BODIES)}, got {args.body!r}")
    if args.body == "free":
        d = measure_free(args.gait, args.repeats, args.seconds)
        if args.json:
            print_json(d)
            return 0
        print(f"flapgym bench --body free: {d['gait']} ({d['insect']}), CPU seconds per wingbeat, one thread, "
              f"medians of {args.repeats} repeats")
        print(f"  {'':34s} {'prescribed':>12s} {'free':>12s} {'free/prescribed':>16s}")
        for name, label in (("trajectory", "trajectory only"), ("objective", "trajectory + 1001-sample objective")):
            print(f"  {label:34s} {d[name + '_cpu_s_prescribed']:12.3e} {d[name + '_cpu_s_free']:12.3e} "
                  f"{d[name + '_ratio']:16.2f}")
        print(f"  steps per wingbeat {d['steps_prescribed']} / {d['steps_free']}, right-hand sides "
              f"{d['rhs_evaluations_prescribed']} / {d['rhs_evaluations_free']}")
        print(f"  ahead-of-time kernels (prescribed model): {d['ahead_of_time_kernels']}")
        return 0
    d = measure(args.gait, args.repeats, args.seconds, args.batch)
    if args.json:
        print_json(d)
        return 0
    print(f"flapgym bench: {d['gait']} ({d['insect']}), medians of {args.repeats} repeats, one core unless stated")
    print(f"  trajectory only                       {d['trajectory_per_s']:10.0f} wingbeats/s")
    print(f"  trajectory + 1001-sample objective    {d['trajectory_objective_per_s']:10.0f} wingbeats/s")
    print(f"  batched ({args.batch}), trajectory           {d['batch_trajectory_per_s_1thread']:10.0f} wingbeats/s")
    print(f"  batched ({args.batch}), objective            {d['batch_objective_per_s_1thread']:10.0f} wingbeats/s")
    print(f"  batched ({args.batch}), objective, {d['threads_all_cores']} threads  {d['batch_objective_per_s_all_cores']:10.0f} wingbeats/s")
    print(f"  right-hand-side evaluations per wingbeat: {d['rhs_evaluations_per_wingbeat']}")
    print(f"  ahead-of-time kernels: {d['ahead_of_time_kernels']}")
    return 0
