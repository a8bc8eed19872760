"""``flapgym robustness``: the robustness protocol (docs/closed_loop.md).

Flies N disturbed episodes (velocity kicks, gusts) of one or more controllers on the
batched vector env and reports the success rate (95 % Wilson interval), settle times,
position errors and the J overhead over the nominal gait.
"""

from __future__ import annotations

import argparse
import os
from typing import Any

__all__ = ["register", "run", "MAX_TRIALS", "MAX_NUM_ENVS", "MAX_SEED"]

#: --trials range (episodes per controller and seed; the shipped protocol flies 320)
MAX_TRIALS = 100_000
#: --num-envs range (rows of the batched vector env)
MAX_NUM_ENVS = 4096
#: --seed range (numpy's seeds)
MAX_SEED = 2**32 - 1

_HELP = "robustness protocol: success rate, settle time and position error of controllers under kicks and gusts"


def register(subparsers: Any) -> None:
    from flapgym.evaluation.robustness import DEFAULT_ENV, SuccessCriterion

    c = SuccessCriterion()
    p = subparsers.add_parser(
        "robustness", help=_HELP,
        description=(
            "Runs N disturbed episodes of each controller (open-loop: the nominal gait every wingbeat; lqr: "
            "the LQR on the wingbeat map; mpc: the two-wingbeat model-predictive expert, free hover envs only; or a "
            "Stable-Baselines3 model .zip) on the batched vector env. A "
            f"trial succeeds when it stays in the flight envelope and, within {c.settle_within} wingbeats of "
            f"its last kick, reaches and keeps |e| <= {c.position_tol * 100:g} cm and |dv| <= {c.dv_tol:g} m/s "
            "per wingbeat to the end of the episode; on a free-thorax env also with the attitude within "
            f"{c.attitude_tol_deg:g} deg of the trim's from then on (the angular-velocity settle: wingbeats until "
            f"|W - omega0| stays <= {c.rate_tol:g} rad/s). See docs/closed_loop.md."
        ),
    )
    p.add_argument("--env", default=DEFAULT_ENV, help=f"env id (default {DEFAULT_ENV})")
    p.add_argument("--controller", nargs="+", default=["open-loop"], metavar="C",
                   help="open-loop, lqr, mpc (free hover envs) or PATH_TO_MODEL.zip (several: one result each)")
    p.add_argument("--trials", type=int, default=64, help=f"episodes per controller, 1 to {MAX_TRIALS} (default 64)")
    p.add_argument("--seed", type=int, nargs="+", default=[0], metavar="S",
                   help=f"seed of the trials' disturbances, 0 to {MAX_SEED} (default 0); several: --trials each, pooled")
    p.add_argument("--num-envs", type=int, default=64, help=f"episodes flown together, 1 to {MAX_NUM_ENVS} (default 64)")
    p.add_argument("--kick-speed", type=float, nargs=2, default=None, metavar=("MIN", "MAX"),
                   help="kick speeds, m/s, 0 to 10 (default: the env's, 0.02 0.2 on the gust task)")
    p.add_argument("--gust-std", type=float, default=None, help="AR(1) gust intensity, m/s, 0 to 10 (default: the env's)")
    p.add_argument("--plot", metavar="DIR", default=None,
                   help="write robustness.png (success rate against kick size, recovery) into DIR")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from flapgym.cli import print_json
    from flapgym.errors import FlapgymValueError
    from flapgym.evaluation.robustness import evaluate, plot_results

    from flapgym.cli._checks import check_float, check_int, check_out_dir

    check_int("--trials", args.trials, 1, MAX_TRIALS)
    check_int("--num-envs", args.num_envs, 1, MAX_NUM_ENVS)
    for s in args.seed:
        check_int("--seed", s, 0, MAX_SEED)
    check_out_dir("--plot", args.plot)  # before the trials fly
    for c in args.controller:  # a missing model file: before the other controllers fly
        if c not in ("open-loop", "lqr", "mpc") and not os.path.isfile(c):
            raise FlapgymValueError(f"--controller {c!r}: " + ("no such file" if c.endswith(".zip") else
                                                               "not open-loop, lqr, mpc or a model .zip file"))
    if "mpc" in args.controller:
        from flapgym.envs import FREE_IDS

        if args.env not in FREE_IDS:
            raise FlapgymValueError(f"--controller mpc flies the free hover envs ({', '.join(sorted(FREE_IDS))}), "
                                    f"not --env {args.env}")
    if args.gust_std is not None:
        check_float("--gust-std", args.gust_std, 0.0, 10.0)
    for v in args.kick_speed or ():
        check_float("--kick-speed", v, 0.0, 10.0)
    kw: dict[str, Any] = {}
    if args.kick_speed is not None:
        kw["kick_speed"] = tuple(args.kick_speed)
    if args.gust_std is not None:
        kw["gust_std"] = args.gust_std
    from flapgym.evaluation.robustness import RobustnessResult

    results = [RobustnessResult.concat([evaluate(c, args.env, args.trials, s, num_envs=args.num_envs, env_kwargs=kw)
                                        for s in args.seed]) for c in args.controller]
    summaries = [r.summary() for r in results]
    plot = str(plot_results(results, args.plot)) if args.plot else None
    if args.json:
        if len(summaries) == 1:
            out = dict(summaries[0], plot=plot)
        else:
            out = {"results": {s["controller"]: s for s in summaries}, "plot": plot}
        print_json(out)
        return 0
    seeds = " ".join(map(str, args.seed))
    print(f"{args.env}: {args.trials * len(args.seed)} trials per controller ({args.trials} x seed {seeds})")
    att = all("attitude_error_rms_deg" in s for s in summaries)  # a free-thorax env
    print(f"{'controller':>16s} {'success (95% CI)':>24s} {'settle (wb / s)':>16s} {'|e| rms (cm)':>13s} "
          f"{'|e| mean (cm)':>14s} {'J ratio':>8s}"
          + (f" {'rate settle (wb)':>17s} {'attitude rms (deg)':>19s}" if att else ""))
    for s in summaries:
        lo, hi = s["success_ci"]
        print(f"{s['controller']:>16s} {s['success_rate']:8.1%} ({lo:5.1%}-{hi:5.1%}) "
              f"{s['settle_wingbeats_median']:7.1f} / {s['settle_s_median']:5.2f} {s['position_error_rms'] * 100:13.3f} "
              f"{s['position_error_mean'] * 100:14.3f} {s['J_ratio']:8.4f}"
              + (f" {s['rate_settle_wingbeats_median']:17.1f} {s['attitude_error_rms_deg']:19.3f}" if att else ""))
    if plot:
        print(f"wrote {plot}")
    return 0
