"""``flapgym envelope``: the flight envelope, the optimizer's speed task swept over speeds.

For every ``--speeds`` value U and both abdomen settings, ``flapgym optimize --task cruise
--speed U`` (x(T) - x(0) = U_vec T; multistart, resumable), each speed warm-started from
its neighbour's optimum, then each optimum checked periodic on its own orbit and measured
(mean power, J, cost of transport, Floquet multipliers). See docs/envelope.md.
"""

from __future__ import annotations

import argparse
from typing import Any

from flapgym.errors import FlapgymValueError

__all__ = ["register", "run"]

_HELP = "sweep the optimizer's speed task over forward speeds: the power curve (docs/envelope.md)"


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "envelope", help=_HELP,
        description=("For every speed U, find the periodic gait of least J flying at U (x(T) - x(0) = U_vec T, "
                     "the Table 1 bounds) with the abdomen undulating and fixed, check it periodic on its own "
                     "orbit (|dv| <= 1e-8 m/s) and measure its mean mechanical power, cost of transport and "
                     "Floquet multipliers. Writes DIR/envelope.json, DIR/gaits/*.yaml and one optimizer run "
                     "per case; an interrupted sweep resumes."))
    p.add_argument("--speeds", type=float, nargs="+", default=None, metavar="U",
                   help="forward speeds in m/s, >= 0 (default 0 0.25 ... 3)")
    p.add_argument("--climb-angle", type=float, default=0.0, metavar="DEG",
                   help="climb angle of the flight path, degrees above the horizontal in [-90, 90] (default 0)")
    p.add_argument("--insect", default="monarch", metavar="NAME", help="monarch (default), hawkmoth, bumblebee or fruitfly")
    p.add_argument("--abdomen", default="both", choices=["both", "undulating", "fixed"],
                   help="abdomen settings to optimise (default both)")
    p.add_argument("--starts", type=int, default=None, metavar="N",
                   help="design starts per speed, besides the neighbour's optimum (default 1)")
    p.add_argument("--design", type=int, default=None, metavar="M", help="Sobol design points per speed (default 32)")
    p.add_argument("--maxiter", type=int, default=None, metavar="I", help="SLSQP iterations per start (default 200)")
    p.add_argument("--workers", type=int, default=None, metavar="K",
                   help="parallel starts (default: the cores this process may run on)")
    p.add_argument("--seed", type=int, default=None, metavar="S", help="seed of the Sobol designs (default 0)")
    p.add_argument("--no-warm-start", action="store_true", help="do not start each speed from its neighbour's optimum")
    p.add_argument("--out", required=True, metavar="DIR", help="sweep folder (resumed if it holds a sweep)")
    p.add_argument("--quiet", action="store_true", help="no progress")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import dataclasses
    import math

    from flapgym.baselines.envelope import DEFAULT_SPEEDS, ENVELOPE_SETTINGS, sweep
    from flapgym.cli._checks import FolderLock, check_int, check_out_dir
    from flapgym.model.insect import insect_names
    from flapgym.model.task import flight_velocity

    if args.insect not in insect_names():
        raise FlapgymValueError(f"unknown insect {args.insect!r}: valid insects are {insect_names()}")
    speeds = DEFAULT_SPEEDS if args.speeds is None else args.speeds
    for s in speeds:
        flight_velocity(s, args.climb_angle, names=("--speeds", "--climb-angle"))
    for flag, v, lo in (("--starts", args.starts, 1), ("--workers", args.workers, 1), ("--design", args.design, 1),
                        ("--maxiter", args.maxiter, 1), ("--seed", args.seed, 0)):
        check_int(flag, v, lo, 2**31 - 1)
    over = {k: v for k, v in dict(starts=args.starts, n_design=args.design, maxiter=args.maxiter,
                                  workers=args.workers, seed=args.seed).items() if v is not None}
    settings = dataclasses.replace(ENVELOPE_SETTINGS, **over)
    abdomen = {"both": (True, False), "undulating": (True,), "fixed": (False,)}[args.abdomen]
    check_out_dir("--out", args.out)
    with FolderLock(args.out, "--out", "flapgym envelope"):
        d = sweep(speeds, args.out, insect=args.insect, climb_angle=args.climb_angle, abdomen=abdomen,
                  settings=settings, warm_start=not args.no_warm_start, progress=not args.quiet)
    for r in d["rows"]:
        ab = "undulating" if r["abdomen"] else "fixed     "
        if r.get("feasible"):
            cot = r.get("cost_of_transport")
            print(f"U = {r['speed']:5.3g} m/s  abdomen {ab}  J = {r['J']:.6g}  P = {r['mean_power'] * 1e3:.4g} mW  "
                  f"CoT = {'-' if cot is None or not math.isfinite(cot) else f'{cot:.3g}'}  "
                  f"|rho|max = {r['slowest_multiplier']:.4g}  orbit |dv| = {r['orbit_residual']:.1e} m/s")
        else:
            print(f"U = {r['speed']:5.3g} m/s  abdomen {ab}  no periodic gait within the Table 1 bounds "
                  f"(closest residual {r.get('closest_residual', float('nan')):.2g})")
    print(f"sweep: {args.out}/envelope.json, gaits in {args.out}/gaits/")
    return 0
