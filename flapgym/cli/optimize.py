"""``flapgym optimize``: multistart search for a periodic gait of least J (paper section 3).

Writes ``DIR/config.json``, ``DIR/starts.jsonl`` (one line per finished start, as it
finishes), ``DIR/best_gait.yaml`` (a gait file for ``flapgym simulate``) and
``DIR/result.json``. See docs/optimizer.md.
"""

from __future__ import annotations

import argparse
from typing import Any

from flapgym.errors import FlapgymValueError

__all__ = ["register", "run"]

_HELP = "find a periodic gait of least J by multistart SLSQP (paper section 3: MultiStart + fmincon)"


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "optimize",
        help=_HELP,
        description=(
            "Minimise J (eq 19) over the wing, body and abdomen kinematics subject to periodicity "
            "(eq 21), the Table 1 bounds and the two nonlinear constraints. The periodic velocity "
            "is found by Newton shooting inside every evaluation; a Sobol design picks the starts; "
            "SLSQP solves each; the best gait is re-simulated at rel 1e-10 on 1001 samples."
        ),
    )
    p.add_argument("--insect", required=True, metavar="NAME",
                   help="monarch, hawkmoth, bumblebee or fruitfly")
    p.add_argument("--task", required=True, metavar="TASK",
                   help="hover (x_f = 0), climb (x_f = [0.1654, 0, -0.0626] m) or cruise (fly at --speed: "
                        "x(T) - x(0) = U_vec T, x_f = U_vec / f)")
    p.add_argument("--speed", type=float, default=None, metavar="U",
                   help="--task cruise: flight speed U (m/s, >= 0) along the flight path")
    p.add_argument("--climb-angle", type=float, default=None, metavar="DEG",
                   help="--task cruise: climb angle of the flight path (degrees above the horizontal, "
                        "[-90, 90]; default 0, level flight)")
    p.add_argument("--no-abdomen", action="store_true", help="hold the abdomen at theta_A0 (theta_Am = 0)")
    p.add_argument("--body", default="prescribed", metavar="BODY",
                   help="prescribed (the paper's thorax law, default) or free: the free-flight trim, tasks hover and "
                        "climb; the thorax law is replaced by the initial pitch, v0 and pitch rate, and the wingbeat "
                        "returns attitude, velocity and angular velocity (docs/free_flight.md, Trim)")
    p.add_argument("--thorax-row", default=None, choices=["paper", "virtual-work"],
                   help="--body free: eq 16's thorax row as printed (paper, default) or with the wings' root "
                        "moments (virtual-work; docs/model.md, Free thorax)")
    p.add_argument("--starts", type=int, default=None, metavar="N", help="local solves (default 6)")
    p.add_argument("--workers", type=int, default=None, metavar="K", help="parallel starts (default: the cores this process may run on)")
    p.add_argument("--budget-s", type=float, default=None, metavar="S",
                   help="wall-clock budget in seconds (default: none)")
    p.add_argument("--seed", type=int, default=None, metavar="S", help="seed of the Sobol design (default 0)")
    p.add_argument("--design", type=int, default=None, metavar="M",
                   help="Sobol design points screened for the starts (default 64)")
    p.add_argument("--maxiter", type=int, default=None, metavar="I", help="SLSQP iterations per start (default 200)")
    p.add_argument("--config", default=None, metavar="FILE",
                   help="settings YAML (configs/optimizer/*.yaml); command-line options override it")
    p.add_argument("--backend", default=None, choices=["process", "ray"],
                   help="run the starts in worker processes (default) or as Ray tasks (extra 'distributed')")
    p.add_argument("--formulation", default=None, choices=["full", "reduced"],
                   help="local phase: v0 as variables (full, default) or shot inside every evaluation (reduced)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="run directory (default runs/optimize/<case>-seed<S>); one run at a time holds it")
    p.add_argument("--resume", action="store_true",
                   help="continue the run in --out DIR (required): skip the starts already in DIR/starts.jsonl")
    p.add_argument("--json", action="store_true", help="print the best result as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def check_speed_args(args: argparse.Namespace) -> tuple[float | None, float]:
    """(speed, climb angle) of ``--task`` / ``--speed`` / ``--climb-angle``, checked."""
    from flapgym.baselines.problem import SPEED_TASK, TASKS
    from flapgym.model.task import flight_velocity

    if args.task not in TASKS and args.task != SPEED_TASK:
        raise FlapgymValueError(f"unknown task {args.task!r}: valid tasks are {sorted(TASKS) + [SPEED_TASK]}")
    if args.task != SPEED_TASK:
        for name in ("speed", "climb_angle"):
            if getattr(args, name) is not None:
                raise FlapgymValueError(f"--{name.replace('_', '-')} is for --task {SPEED_TASK}, not --task {args.task}")
        return None, 0.0
    if args.speed is None:
        raise FlapgymValueError(f"--task {SPEED_TASK} needs --speed U (m/s, >= 0)")
    climb = 0.0 if args.climb_angle is None else args.climb_angle
    flight_velocity(args.speed, climb, names=("--speed", "--climb-angle"))
    return float(args.speed), float(climb)


def _free_seeds(args: argparse.Namespace) -> list[Any]:
    """The free trim's first starts: the published gait of the task and the prescribed optimum
    (shipped, flapgym/data/gaits/optimized/), abdomen as asked; then the Sobol design's."""
    from flapgym.baselines.free_problem import seed_gaits

    return seed_gaits(args.insect, args.task, not args.no_abdomen)


def run(args: argparse.Namespace) -> int:
    from flapgym.baselines.optimizer import OptimizerSettings, case_name, load_settings, optimize
    from flapgym.cli import print_json
    from flapgym.model.insect import insect_names

    if args.resume and args.out is None:
        raise FlapgymValueError("--resume needs --out DIR, the folder of the run to resume (a fresh run would start "
                                "in runs/optimize/... instead)")
    if args.insect not in insect_names():
        raise FlapgymValueError(f"unknown insect {args.insect!r}: valid insects are {insect_names()}")
    speed, climb = check_speed_args(args)
    from flapgym.sim.simulate import BODIES, ModelOptions

    if args.body not in BODIES:
        raise FlapgymValueError(f"--body must be one of {', '.join(BODIES)}, got {args.body!r}")
    if args.body != "free" and args.thorax_row is not None:
        raise FlapgymValueError("--thorax-row sets the free thorax's equations: it needs --body free")
    if args.body == "free" and speed is not None:
        raise FlapgymValueError(f"--body free optimises --task hover or climb (a fixed displacement per wingbeat), "
                                f"not --task {args.task}")
    if args.body == "free" and args.formulation == "reduced":
        raise FlapgymValueError("--body free uses --formulation full (v0 and the thorax state as variables)")
    options = None if args.body != "free" else ModelOptions(body="free", thorax_row=args.thorax_row or "paper")
    if args.budget_s is not None and not args.budget_s > 0:
        raise FlapgymValueError(f"--budget-s must be a positive number of seconds, got {args.budget_s}")
    for name in ("starts", "workers", "design", "maxiter"):
        v = getattr(args, name)
        if v is not None and v < 1:
            raise FlapgymValueError(f"--{name} must be a positive integer, got {v}")
    if args.seed is not None and args.seed < 0:
        raise FlapgymValueError(f"--seed must be a non-negative integer, got {args.seed}")
    over = dict(starts=args.starts, workers=args.workers, budget_s=args.budget_s, seed=args.seed,
                n_design=args.design, maxiter=args.maxiter, backend=args.backend,
                formulation=args.formulation)
    if args.config:
        settings = load_settings(args.config, **over)
    else:
        settings = OptimizerSettings(**{k: v for k, v in over.items() if v is not None})
    abdomen = not args.no_abdomen
    out = args.out or f"runs/optimize/{case_name(args.insect, args.task, abdomen, speed, climb, args.body)}-seed{settings.seed}"
    from flapgym.cli._checks import FolderLock, check_out_dir

    check_out_dir("--out", out)
    with FolderLock(out, "--out", "flapgym optimize"):  # a second run on the same --out is refused
        res = optimize(args.insect, args.task, abdomen, settings, out=out, resume=args.resume,
                       progress=not args.quiet and not args.json, speed=speed, climb_angle=climb, options=options,
                       extra_starts=_free_seeds(args) if args.body == "free" else None)
    if args.json:
        d = res.to_dict()
        print_json({k: d[k] for k in ("status", "message", "J", "dx", "dv", "gait", "constraint_violation",
                                      "wall_s", "starts_done", "starts_failed", "evaluations", "best_start")}
                   | ({"closest": d.get("closest")} if args.body == "free" else {}) | {"out": str(out)})
    else:
        print(f"{res.problem['case']}: {res.message}")
        if res.gait is not None:
            print(f"  J = {res.J:.6g}   |dx| = {max(map(abs, res.dx)):.2e} m   |dv| = {max(map(abs, res.dv)):.2e} m/s"
                  f"   (re-simulated at rel 1e-10, 1001 samples)")
            print(f"  wall {res.wall_s:.1f} s, {res.n_evaluations} wingbeat simulations, "
                  f"{res.starts_done} starts ({res.starts_failed} failed)")
            print(f"  best gait: {out}/best_gait.yaml")
    return 0 if res.gait is not None else 1
