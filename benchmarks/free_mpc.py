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
   finished). The comparison (and the LQR's and the MPC's successes paired trial by trial), the
   timing and the failures' cause (the late |dv| exceedances) go to
   ``benchmarks/results/closed_loop/free_mpc.json``.
3. ``--why``: the failures' cause on the linear closed loop (:func:`why`)::

    PYTHONPATH=$PWD taskset -c 0 nice -n 5 python benchmarks/free_mpc.py --timing --why --trials 64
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
    out["plan_cost_by_iterations"] = convergence(venv, mpc)
    venv.close()
    out["ratio_with_env_step"] = (out["mpc"]["with_env_step_cpu_s_per_wingbeat_per_trial"]
                                  / out["lqr"]["with_env_step_cpu_s_per_wingbeat_per_trial"])
    return out


def convergence(venv, mpc) -> dict:
    """The plan's cost (flown through the simulator) after 1-3 Gauss-Newton iterations from the
    LQR warm start, and the LQR's own two wingbeats, at three states off the orbit (a 0.047 m/s
    velocity kick, a 0.71 rad/s rate kick, a 5.4 mm position error)."""
    eng = mpc.engine
    obs, _ = venv.reset(seed=list(range(venv.num_envs)))
    o = np.array(obs[:3], dtype=float)
    o[0, 0:3] += np.array([0.03, 0.02, -0.03]) / eng.v_ref
    o[1, 12:15] += np.array([0.5, 0.3, -0.4]) / eng.task.rate_unit
    o[2, 3:6] += np.array([0.004, 0.002, -0.003]) / eng.l
    o = o.astype(np.float32)
    out = {"lqr": mpc.plan_cost(o, *mpc.lqr_plan(o)).tolist()}
    keep = mpc.iterations
    for it in (1, 2, 3):
        mpc.iterations = it
        mpc.predict(o, episode_start=np.ones(3, bool))
        out[f"mpc_{it}"] = mpc.plan_cost(o, *mpc.last_plan).tolist()
    mpc.iterations = keep
    return out


def why() -> dict:
    """The failures' cause, on the LQR's linear closed loop s' = (A - B K) s + G w under the
    gust id's AR(1) wind w (sigma 0.5 mm/s on x and z, rho 0.9 per wingbeat; G = (I - A) E_v +
    E_x T: the wingbeat flown in the air's frame and shifted back): the |dv| = |v' - v| per
    wingbeat it makes (the protocol's late-|dv| percentiles come out the same), and the same for
    the two-wingbeat MPC of the linear map told the wind (held over its horizon): told this
    wingbeat's wind it cancels nearly all of |dv|; told the previous wingbeat's (what an observer
    of the state can know: the wind shows in the state only after the wingbeat it blew in) |dv| is
    larger than the LQR's, as the AR(1) gust's change per wingbeat (sigma sqrt(1 - rho^2)) is what
    makes it. The floor: |G_v (w - rho w_prev)|, the velocity change of the gust's part that the
    previous wingbeats do not predict (a controller that cancelled everything else would still
    see it)."""
    from flapgym.baselines.lqr import FREE_ENV_INPUTS, design_lqr
    from flapgym.envs.free_hover import FREE_TRIM_TASK
    from flapgym.envs.gust import optimizer_gait

    d = design_lqr("monarch", optimizer_gait(FREE_TRIM_TASK), inputs=FREE_ENV_INPUTS, body="free")
    A, B, K, Q, P, R = d.A, d.B, d.K, d.Q, d.P, d.R
    T = 1.0 / d.gait.f
    Ev, Ex = np.zeros((12, 3)), np.zeros((12, 3))
    Ev[6:9], Ex[0:3] = np.eye(3), np.eye(3)
    G = (np.eye(12) - A) @ Ev + Ex * T
    m = B.shape[1]
    M1, M2 = np.hstack([B, np.zeros((12, m))]), np.hstack([A @ B, B])
    H = M1.T @ Q @ M1 + M2.T @ P @ M2 + np.kron(np.eye(2), R)

    def run(control, n=20000, sigma=0.5e-3, rho=0.9):
        rng = np.random.default_rng(0)
        s, w, dv = np.zeros(12), np.zeros(3), []
        for _ in range(n):
            w_prev = w
            w = rho * w + np.sqrt(1 - rho ** 2) * sigma * rng.standard_normal(3) * np.array([1.0, 0.0, 1.0])
            if control is None:  # the floor: the part of the gust's push no causal controller can foresee
                dv.append(np.linalg.norm((G @ (w - rho * w_prev))[6:9]))
                continue
            s1 = A @ s + B @ control(s, w, w_prev) + G @ w
            dv.append(np.linalg.norm(s1[6:9] - s[6:9]))
            s = s1
        return [float(x) for x in np.percentile(dv[100:], [50, 90, 99, 99.9])]

    def mpc_known(s, w):
        c1 = A @ s + G @ w
        g = M1.T @ Q @ c1 + M2.T @ P @ (A @ c1 + G @ w)
        return -np.linalg.solve(H, g)[:m]

    return {"dv_m_per_s_percentiles_50_90_99_99.9": {
        "lqr_linear": run(lambda s, w, wp: -K @ s),
        "mpc_linear_knowing_this_wingbeats_wind": run(lambda s, w, wp: mpc_known(s, w)),
        "mpc_linear_knowing_the_previous_wingbeats_wind": run(lambda s, w, wp: mpc_known(s, wp)),
        "unforeseeable_floor": run(None)},
            "wingbeats": 20000, "gust_sigma_m_per_s": 0.5e-3, "gust_rho": 0.9}


def late_dv(res) -> dict:
    """How the trials fail: the trials with a wingbeat whose |dv| (or |e|) leaves the band
    (1e-3 m/s, 1 cm) after the settle deadline (30 wingbeats after the last kick), and the
    percentiles of those late |dv|."""
    c = res.criterion
    # wingbeat j (0-based) ends at boundary j + 1: a trial settles within the deadline only if
    # every wingbeat from index last kick + settle_within - 1 on is inside the band
    late = [res.dv[i, res.last_kick[i] + c.settle_within - 1:] for i in range(res.trials)]
    allv = np.concatenate([v[np.isfinite(v)] for v in late])
    if not allv.size:  # every trial terminated before its deadline
        return {"trials_with_a_late_dv_exceedance": 0, "trials_with_a_late_position_exceedance": 0,
                "late_dv_m_per_s_percentiles_50_90_99_max": None}
    n_bad = np.array([int(np.sum(v > c.dv_tol)) for v in late])
    e_bad = np.array([int(np.sum(res.position_error[i, res.last_kick[i] + c.settle_within - 1:] > c.position_tol))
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
        out["success_per_trial"] = [bool(x) for x in res.success]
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
    table = {n: {k: r.get(k) for k in keys} for n, r in rows.items()}
    a, b = (np.array(rows[n].get("success_per_trial", []), bool) for n in ("lqr", "mpc"))
    if a.size == b.size == trials:  # the same trials (seeds): paired
        table["paired_lqr_mpc"] = {"both": int(np.sum(a & b)), "lqr_only": int(np.sum(a & ~b)),
                                   "mpc_only": int(np.sum(~a & b)), "neither": int(np.sum(~a & ~b))}
        print(f"paired success on the same trials: {table['paired_lqr_mpc']}")
    return table


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--timing", action="store_true", help="measure CPU s per wingbeat per trial (MPC vs LQR)")
    ap.add_argument("--timing-trials", type=int, default=16)
    ap.add_argument("--timing-wingbeats", type=int, default=10)
    ap.add_argument("--why", action="store_true", help="the late-|dv| failures on the linear closed loop")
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
    if a.why:
        out["why"] = w = why()
        p = w["dv_m_per_s_percentiles_50_90_99_99.9"]
        print(f"linear closed loop under the AR(1) gust, |dv| per wingbeat 50/90/99/99.9 %: LQR "
              f"{', '.join(f'{x:.2e}' for x in p['lqr_linear'])}; MPC told this wingbeat's wind "
              f"{', '.join(f'{x:.2e}' for x in p['mpc_linear_knowing_this_wingbeats_wind'])}; told the previous "
              f"wingbeat's {', '.join(f'{x:.2e}' for x in p['mpc_linear_knowing_the_previous_wingbeats_wind'])}; "
              f"floor {', '.join(f'{x:.2e}' for x in p['unforeseeable_floor'])}",
              flush=True)
    if a.trials:
        out["protocol"] = {"trials": a.trials, "seed": a.seed, "controllers": protocol(a.trials, a.seed)}
    OUT.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
