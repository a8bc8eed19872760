"""Episode returns of several controllers on the same resets, paired against the first.

    python benchmarks/paired_returns.py --env flapgym/MonarchFreeHoverHard-v0 \\
        --controller lqr benchmarks/results/closed_loop/models/ars-fhard-res-s100/best_model.zip [--trials 64] [--seed 20]

Each controller flies ``--trials`` whole episodes of the env (its registered length), trial i
reset with the robustness protocol's trial seed i of ``--seed``
(:func:`flapgym.evaluation.robustness.trial_seeds`), so every controller meets the same resets,
kicks, gusts, sensor noise and insect; the return is the summed reward (the objective RL
maximises). Printed and written to ``benchmarks/results/closed_loop/paired_returns/<env>-s<seed>.json``:
each controller's mean return and its paired difference to the first controller's, mean with a
95 % bootstrap interval (2000 resamples of the trials). The default seed 20 is neither a protocol
table seed (10-14) nor a tuning seed (0-9). A model trained on a residual env is flown as
base + policy (``load_controller``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parent / "results" / "closed_loop" / "paired_returns"


def returns(controller: str, env_id: str, trials: int, seed: int) -> np.ndarray:
    import gymnasium as gym

    import flapgym.envs  # noqa: F401
    from flapgym.evaluation.robustness import first_episode_returns, load_controller, trial_seeds

    venv = gym.make_vec(env_id, num_envs=trials)
    try:
        _, ctrl = load_controller(controller, venv)
        return first_episode_returns(
            venv, lambda obs, first: ctrl.predict(obs, episode_start=np.full(trials, first), deterministic=True)[0],
            trial_seeds(seed, trials))
    finally:
        venv.close()


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", required=True)
    p.add_argument("--controller", nargs="+", required=True, help="open-loop, lqr, mpc or model zips; the first is the reference")
    p.add_argument("--trials", type=int, default=64)
    p.add_argument("--seed", type=int, default=20)
    p.add_argument("--out", type=Path, default=OUT)
    a = p.parse_args(argv)
    if a.trials < 2:
        p.error("--trials must be >= 2")
    R = {c: returns(c, a.env, a.trials, a.seed) for c in a.controller}
    ref = R[a.controller[0]]
    rng = np.random.default_rng(0)
    res = {"env": a.env, "seed": a.seed, "trials": a.trials, "reference": a.controller[0], "controllers": {}}
    for c, r in R.items():
        d = r - ref
        boot = [float(np.mean(d[rng.integers(0, d.size, d.size)])) for _ in range(2000)]
        res["controllers"][c] = {"return_mean": float(r.mean()), "paired_difference_mean": float(d.mean()),
                                 "paired_difference_ci": [float(np.percentile(boot, 2.5)), float(np.percentile(boot, 97.5))]}
        print(f"{c}: mean return {r.mean():.2f}; minus {a.controller[0]}'s {d.mean():+.2f} "
              f"[{res['controllers'][c]['paired_difference_ci'][0]:+.2f}, {res['controllers'][c]['paired_difference_ci'][1]:+.2f}]")
    a.out.mkdir(parents=True, exist_ok=True)
    f = a.out / f"{a.env.split('/')[-1]}-s{a.seed}.json"
    f.write_text(json.dumps(res, indent=2) + "\n")
    print(f"wrote {f}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
