"""The free hover's MPC expert (:mod:`flapgym.baselines.mpc`) against the LQR and open loop.

1. ``--timing``: CPU seconds per wingbeat per trial of the MPC and of the LQR, side by side in one
   process (``--timing-trials`` rows of ``flapgym/MonarchFreeHoverGust-v0`` flown together for
   ``--timing-wingbeats`` wingbeats after a first one that warms the caches): the controller's
   ``predict`` alone and with the env's step. Run it pinned to one core
   (``taskset -c 0``) so that the simulator's threads share it.
2. ``--trials N`` (default 64): the robustness protocol (:mod:`flapgym.evaluation.robustness`) on
   ``flapgym/MonarchFreeHoverGust-v0``, seed ``--seed`` (0), for open loop, the LQR and the MPC:
   success with its 95 % Wilson interval, position and attitude RMS, settle, J over the trim's.
   Each controller's summary is written as soon as it is done
   (``benchmarks/results/closed_loop/free_mpc_<controller>.json``); a rerun skips the controllers
   whose file already holds the same trials, seed and settings (an interrupted run loses nothing
   finished). The comparison, the timing and the failures' cause (the late |dv| exceedances) go to
   ``benchmarks/results/closed_loop/free_mpc.json``::

    PYTHONPATH=$PWD taskset -c 0 nice -n 5 python benchmarks/free_mpc.py --timing --trials 64
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

ENV = "flapgym/MonarchFreeHoverGust-v0"
OUT = Path(__file__).resolve().parent / "results" / "closed_loop"
CONTROLLERS = ("open-loop", "lqr", "mpc")


def timing(trials: int, wingbeats: int) -> dict:
    """CPU s per wingbeat per trial of the LQR's and the MPC's predict, alone and with the env step."""
    import gymnasium as gym

    import flapgym.envs  # noqa: F401
    from flapgym.baselines.mpc import MPCController

    venv = gym.make_vec(ENV, num_envs=trials)
    mpc = MPCController(venv)
    out = {"trials": trials, "wingbeats": wingbeats, "mpc_iterations": mpc.iterations,
           "sim_rows_per_trial_per_wingbeat": 2 * (1 + mpc.cols.size) * mpc.iterations}
    for name, ctrl in (("lqr", mpc.lqr), ("mpc", mpc)):
        obs, _ = venv.reset(seed=list(range(trials)))
        a, _ = ctrl.predict(obs, episode_start=np.ones(trials, bool))
        obs, *_ = venv.step(a)
        t_pred = 0.0
        t0 = time.process_time()
        for _ in range(wingbeats):
            t1 = time.process_time()
            a, _ = ctrl.predict(obs, episode_start=np.zeros(trials, bool))
            t_pred += time.process_time() - t1
            obs, *_ = venv.step(a)
        total = time.process_time() - t0
        out[name] = {"predict_cpu_s_per_wingbeat_per_trial": t_pred / wingbeats / trials,
                     "with_env_step_cpu_s_per_wingbeat_per_trial": total / wingbeats / trials}
    venv.close()
    out["ratio_with_env_step"] = (out["mpc"]["with_env_step_cpu_s_per_wingbeat_per_trial"]
                                  / out["lqr"]["with_env_step_cpu_s_per_wingbeat_per_trial"])
    return out


def late_dv(res) -> dict:
    """How the trials fail: the wingbeats whose |dv| exceeds the band's 1e-3 m/s later than the
    settle deadline (30 wingbeats after the last kick), the protocol's only failure here."""
    c = res.criterion
    late = [res.dv[i, res.last_kick[i] + c.settle_within:] for i in range(res.trials)]
    allv = np.concatenate([v[np.isfinite(v)] for v in late])
    n_bad = np.array([int(np.sum(v > c.dv_tol)) for v in late])
    e_bad = np.array([int(np.sum(res.position_error[i, res.last_kick[i] + c.settle_within:] > c.position_tol))
                      for i in range(res.trials)])
    return {"trials_with_a_late_dv_exceedance": int(np.sum(n_bad > 0)),
            "trials_with_a_late_position_exceedance": int(np.sum(e_bad > 0)),
            "late_dv_m_per_s_percentiles_50_90_99_max": [float(x) for x in np.percentile(allv, [50, 90, 99, 100])]}


def protocol(trials: int, seed: int) -> dict:
    from flapgym.evaluation.robustness import evaluate

    rows = {}
    for name in CONTROLLERS:
        path = OUT / f"free_mpc_{name.replace('-', '_')}.json"
        if path.is_file():
            old = json.loads(path.read_text())
            if old.get("trials") == trials and old.get("seed") == seed and old.get("env") == ENV:
                print(f"{name}: kept {path.name} (same trials and seed)")
                rows[name] = old
                continue
        t0 = time.process_time()
        res = evaluate(name, ENV, trials=trials, seed=seed, num_envs=trials)
        out = res.summary()
        out["cpu_s"] = round(time.process_time() - t0, 1)
        out["failures"] = late_dv(res)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(out, indent=1) + "\n")
        rows[name] = out
        lo, hi = out["success_ci"]
        print(f"{name:>9s}: success {out['success_rate']:6.1%} ({lo:.1%}-{hi:.1%}), terminated {out['terminated']}/"
              f"{trials}, position RMS {out['position_error_rms'] * 1e3:.3f} mm, attitude RMS "
              f"{out['attitude_error_rms_deg']:.3f} deg, settle {out['settle_wingbeats_median']} wingbeats, J ratio "
              f"{out['J_ratio']:.5f}; late |dv| > 1e-3 in {out['failures']['trials_with_a_late_dv_exceedance']} "
              f"trials; {out['cpu_s']} CPU s -> {path.name}", flush=True)
    keys = ("success_rate", "success_ci", "terminated", "position_error_rms", "position_error_rms_ci",
            "attitude_error_rms_deg", "attitude_error_rms_deg_ci", "settle_wingbeats_median", "J_ratio", "cpu_s",
            "failures")
    return {n: {k: r.get(k) for k in keys} for n, r in rows.items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--timing", action="store_true", help="measure CPU s per wingbeat per trial (MPC vs LQR)")
    ap.add_argument("--timing-trials", type=int, default=16)
    ap.add_argument("--timing-wingbeats", type=int, default=10)
    ap.add_argument("--trials", type=int, default=64, help="protocol trials per controller (0: none)")
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)
    path = OUT / "free_mpc.json"
    out = json.loads(path.read_text()) if path.is_file() else {}
    out["env"] = ENV
    if a.timing:
        import os

        out["timing"] = t = timing(a.timing_trials, a.timing_wingbeats)
        t["cpus"] = sorted(os.sched_getaffinity(0))
        print(f"CPU s per wingbeat per trial (cores {t['cpus']}, {a.timing_trials} trials x {a.timing_wingbeats} "
              f"wingbeats): LQR {t['lqr']['with_env_step_cpu_s_per_wingbeat_per_trial']:.4f} (predict "
              f"{t['lqr']['predict_cpu_s_per_wingbeat_per_trial']:.2e}), MPC "
              f"{t['mpc']['with_env_step_cpu_s_per_wingbeat_per_trial']:.4f} (predict "
              f"{t['mpc']['predict_cpu_s_per_wingbeat_per_trial']:.4f}): {t['ratio_with_env_step']:.1f}x", flush=True)
    if a.trials:
        out["protocol"] = {"trials": a.trials, "seed": a.seed, "controllers": protocol(a.trials, a.seed)}
    OUT.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
