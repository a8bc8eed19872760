"""The free hover's classical baselines: open loop (a = 0) vs the free-thorax LQR.

1. The LQR (:func:`flapgym.baselines.lqr.design_lqr`, ``body="free"``, inputs
   :data:`~flapgym.baselines.lqr.FREE_ENV_INPUTS`) on the shipped trim's orbit.
2. Its predicted closed-loop multipliers eig(A - B K) against the measured ones: central
   differences (step ``--step``) of the closed loop flown through ``flapgym/MonarchFreeHover-v0``
   itself (sim_rtol 1e-10; the controller reads the float32 observation and acts through the
   env's action map).
3. ``--trials`` episodes of each controller on the env's default reset (velocity noise
   0.05 v_ref on x and z): the wingbeats each flies before it terminates (100 = the whole episode).

Writes ``benchmarks/results/closed_loop/free_hover_baselines.json`` (or ``--out``)::

    PYTHONPATH=$PWD python benchmarks/free_hover.py [--trials 16] [--out FILE]

``--robustness N``: instead, the robustness protocol (:mod:`flapgym.evaluation.robustness`) on
``flapgym/MonarchFreeHoverGust-v0``, N trials of seed 0 each for open loop and the LQR, written to
``benchmarks/results/closed_loop/free_hover_<controller>.json`` (the summary with the attitude RMS).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

ENV = "flapgym/MonarchFreeHover-v0"
OUT = Path(__file__).resolve().parent / "results" / "closed_loop" / "free_hover_baselines.json"


def measured_multipliers(design, step: float) -> np.ndarray:
    """eig of the closed-loop wingbeat map's Jacobian, central differences through the env."""
    import gymnasium as gym

    from flapgym.sim.free import difference, retract, state_parts

    env = gym.make(ENV, reset_noise_scale=0.0, sim_rtol=1e-10)
    eng = env.unwrapped.engine
    task = eng.task
    ctrl = design.controller(env)
    fr = design.settings["free"]
    n = 12
    cols = []
    for sgn in (1.0, -1.0):
        for j in range(n):
            s = np.zeros(n)
            s[j] = sgn * step
            y = state_parts(retract(fr["y0"], s))
            env.reset(seed=0)
            eng.x[0], eng.v[0], task.R[0], task.W[0] = y["x"], y["v"], y["R"], y["omega"]
            obs, _ = eng.observe(np.array([0]))
            a, _ = ctrl.predict(obs[0])
            env.step(a)
            yT = np.r_[eng.x[0], eng.v[0], task.R[0].ravel(), task.W[0], np.zeros(3)]
            cols.append(difference(fr["y_T"], yT))
    Y = np.array(cols)
    Jm = (Y[:n] - Y[n:]).T / (2.0 * step)
    env.close()
    return np.linalg.eigvals(Jm)


def survival(controller_of, trials: int, steps: int = 100) -> list[int]:
    """Wingbeats flown before termination (``steps``: never terminated) of ``trials`` episodes,
    trial i reset with seed 1000 + i, all in one batched env."""
    import gymnasium as gym

    venv = gym.make_vec(ENV, num_envs=trials)
    ctrl = controller_of(venv)
    obs, _ = venv.reset(seed=1000)
    flown = np.full(trials, steps)
    alive = np.ones(trials, bool)
    for k in range(steps):
        a, _ = ctrl.predict(obs)
        obs, _, te, tr, _ = venv.step(a)
        newly = alive & te
        flown[newly] = k + 1
        alive &= ~(te | tr)
        if not alive.any():
            break
    venv.close()
    return flown.tolist()


def robustness(trials: int) -> int:
    from flapgym.evaluation.robustness import evaluate

    for name in ("open-loop", "lqr"):
        t0 = time.process_time()
        res = evaluate(name, "flapgym/MonarchFreeHoverGust-v0", trials=trials, seed=0, num_envs=trials)
        out = res.summary()
        out["cpu_s"] = round(time.process_time() - t0, 1)
        path = OUT.parent / f"free_hover_{name.replace('-', '_')}.json"
        path.write_text(json.dumps(out, indent=1) + "\n")
        print(f"{name}: success {out['success_rate']:.3f} {out['success_ci']}, terminated {out['terminated']}/"
              f"{trials}, position RMS {out['position_error_rms'] * 1e3:.2f} mm, attitude RMS "
              f"{out['attitude_error_rms_deg']:.3f} deg, settle median {out['settle_wingbeats_median']} wingbeats, "
              f"J ratio {out['J_ratio']:.4f}; {out['cpu_s']} CPU s -> {path.name}")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=16)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--robustness", type=int, default=0, metavar="N")
    a = ap.parse_args(argv)
    if a.robustness:
        return robustness(a.robustness)
    import flapgym.envs  # noqa: F401
    from flapgym.baselines.lqr import FREE_ENV_INPUTS, _max_match, design_lqr, multipliers_json
    from flapgym.envs.free_hover import FREE_TRIM_TASK
    from flapgym.envs.gust import optimizer_gait
    from flapgym.evaluation.robustness import OpenLoopController

    t0 = time.process_time()
    d = design_lqr("monarch", optimizer_gait(FREE_TRIM_TASK), inputs=FREE_ENV_INPUTS, body="free")
    t_design = time.process_time() - t0
    t0 = time.process_time()
    meas = measured_multipliers(d, a.step)
    t_meas = time.process_time() - t0
    pred = d.predicted_multipliers
    t0 = time.process_time()
    ol = survival(OpenLoopController, a.trials)
    t_ol = time.process_time() - t0
    t0 = time.process_time()
    lq = survival(d.controller, a.trials)
    t_lq = time.process_time() - t0
    out = {
        "env": ENV, "gait": f"{FREE_TRIM_TASK}-optimized", "inputs": list(FREE_ENV_INPUTS),
        "open_loop_multipliers": multipliers_json(d.open_loop_multipliers),
        "open_loop_max_modulus": float(np.abs(d.open_loop_multipliers).max()),
        "predicted_multipliers": multipliers_json(pred), "measured_multipliers": multipliers_json(meas),
        "predicted_max_modulus": float(np.abs(pred).max()), "measured_max_modulus": float(np.abs(meas).max()),
        "max_multiplier_difference": _max_match(pred, meas), "fd_step": a.step,
        "trials": a.trials, "episode_wingbeats": 100, "reset": "env default (velocity noise 0.05 v_ref on x, z)",
        "wingbeats_to_termination": {"open_loop": ol, "lqr": lq},
        "terminated": {"open_loop": int(sum(x < 100 for x in ol)), "lqr": int(sum(x < 100 for x in lq))},
        "cpu_s": {"design": round(t_design, 1), "measured_multipliers": round(t_meas, 1),
                  "open_loop_episodes": round(t_ol, 1), "lqr_episodes": round(t_lq, 1)},
    }
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(out, indent=1) + "\n")
    print(f"max |pred - measured| multiplier {out['max_multiplier_difference']:.2e} (max modulus pred "
          f"{out['predicted_max_modulus']:.4f}, measured {out['measured_max_modulus']:.4f}, open loop "
          f"{out['open_loop_max_modulus']:.4f})")
    print(f"terminated of {a.trials}: open loop {out['terminated']['open_loop']} (median wingbeat "
          f"{int(np.median(ol))}), LQR {out['terminated']['lqr']}; CPU s {out['cpu_s']}")
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
