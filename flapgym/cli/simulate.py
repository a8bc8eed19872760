"""``flapgym simulate``: fly a gait for N wingbeats and report the paper's quantities."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from flapgym.cli._checks import MAX_PERIODS, MAX_SAMPLE_POINTS, MAX_SAMPLES, check_int, check_out_file
from flapgym.errors import FlapgymValueError

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate",
        help="simulate a gait (J, periodicity residuals, power, spring-damper fit)",
        description="Simulate N wingbeats of a gait. GAIT is a shipped name (e.g. monarch-hover) or a YAML/JSON gait file.",
    )
    p.add_argument("--insect", default=None, help="monarch, hawkmoth, bumblebee, fruitfly or an insect YAML file (default: the gait's insect)")
    p.add_argument("--gait", required=True, help="shipped gait name or gait file")
    p.add_argument("--no-abdomen", action="store_true", help="hold theta_A at theta_A0 (no undulation)")
    p.add_argument("--periods", type=int, default=1, help=f"number of wingbeats, 1 to {MAX_PERIODS} (default 1)")
    p.add_argument("--body-rate-frame", choices=["paper", "consistent"], default="paper",
                   help="eq 14 as printed (paper, default) or frame-consistent (docs/model.md, body angular velocity)")
    p.add_argument("--body", default="prescribed",
                   help="thorax model: prescribed (the paper's thorax law, default) or free (attitude and "
                        "angular velocity as state, docs/model.md, Free thorax)")
    p.add_argument("--R0", type=float, nargs=9, default=None, metavar="R",
                   help="free thorax: initial attitude (thorax to inertial), 9 numbers row by row "
                        "(default: the gait's thorax pitch at t = 0)")
    p.add_argument("--omega0", type=float, nargs=3, default=None, metavar="W",
                   help="free thorax: initial angular velocity, rad/s, thorax frame (default: the gait's pitch rate at t = 0)")
    for d, base in (("dphi_m", "stroke amplitude phi_m"), ("dphi_0", "stroke offset phi_0"),
                    ("dtheta_0", "pitch offset theta_0"), ("dpsi_0", "deviation offset psi_0")):
        p.add_argument(f"--{d.replace('_', '-')}", type=float, default=None, metavar="RAD", dest=d,
                       help=f"left-right difference of the {base}, rad: the right wing flies value + d/2, the left "
                            f"value - d/2 (default: the gait's, 0 in the shipped gaits; docs/model.md, Kinematics)")
    p.add_argument("--wing-centroid", choices=["paper", "physical"], default="paper",
                   help="the paper's halved spanwise wing centroid (default) or the physical one (docs/model.md, wing centroid)")
    p.add_argument("--samples", type=int, default=1001,
                   help=f"samples per wingbeat, 3 to {MAX_SAMPLES} (default 1001, the reference grid); "
                        f"periods x samples at most {MAX_SAMPLE_POINTS}")
    p.add_argument("--out", type=Path, default=None, help="write the sampled time series to FILE.npz or FILE.csv")
    p.add_argument("--plot", type=Path, default=None,
                   help="write a PNG of trajectory, torques, energy and power to FILE.png (a folder: FOLDER/<gait>.png)")
    p.add_argument("--allow-out-of-bounds", action="store_true",
                   help="fly a gait outside the Table 1 bounds (an experiment: the output lists the violations)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _fmt(a) -> str:
    return "[" + ", ".join(f"{x:+.3e}" for x in a) + "]"


def _write_series(path: Path, r) -> None:
    cols = {
        "t": r.t, "x1": r.x[:, 0], "x2": r.x[:, 1], "x3": r.x[:, 2],
        "v1": r.v[:, 0], "v2": r.v[:, 1], "v3": r.v[:, 2],
    }
    for name in ("xddot", "tau_R", "tau_L", "tau_A", "F_R", "F_L", "M_R", "M_L"):
        a = getattr(r, name)
        for i in range(3):
            cols[f"{name}_{i + 1}"] = a[:, i]
    cols["E"] = r.E
    for i, n in enumerate("RLA"):
        cols[f"P_{n}"] = r.P[:, i]
    cols["theta_A"] = r.theta_A
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".npz":
        np.savez_compressed(path, **cols)
    elif path.suffix == ".csv":
        header = ",".join(cols)
        np.savetxt(path, np.column_stack(list(cols.values())), delimiter=",", header=header, comments="")
    else:
        raise FlapgymValueError(f"--out must end in .npz or .csv, got {path.name!r}")


def run(args: argparse.Namespace) -> int:
    import flapgym
    from flapgym.cli import print_json
    from flapgym.sim.simulate import ModelOptions

    check_int("--periods", args.periods, 1, MAX_PERIODS)
    check_int("--samples", args.samples, 3, MAX_SAMPLES)  # flapgym.simulate's own range
    if args.periods * args.samples > MAX_SAMPLE_POINTS:
        raise FlapgymValueError(f"--periods x --samples must be at most {MAX_SAMPLE_POINTS} samples, "
                                f"got {args.periods} x {args.samples}")
    # output paths before the simulation, so that a bad one loses no work
    args.out = check_out_file("--out", args.out, (".npz", ".csv"))
    args.plot = check_out_file("--plot", args.plot, (".png", ".pdf", ".svg"), default_name=f"{Path(str(args.gait)).stem}.png")
    from flapgym.sim.simulate import BODIES

    if args.body not in BODIES:
        raise FlapgymValueError(f"--body must be one of {', '.join(BODIES)}, got {args.body!r}")
    if args.body != "free" and (args.R0 is not None or args.omega0 is not None):
        raise FlapgymValueError("--R0 and --omega0 set the free thorax's initial state: they need --body free")
    R0 = None
    if args.R0 is not None:
        from flapgym.sim.free import check_attitude

        R0 = check_attitude("--R0", args.R0)
    if args.omega0 is not None and not np.all(np.isfinite(args.omega0)):
        raise FlapgymValueError(f"--omega0 must be 3 finite numbers (rad/s), got {args.omega0}")
    opts = ModelOptions(body_rate_frame=args.body_rate_frame, wing_centroid=args.wing_centroid, body=args.body)
    from flapgym.model.gait import DIFF_NAMES, load_gait

    diffs = {k: getattr(args, k) for k in DIFF_NAMES if getattr(args, k) is not None}
    gait = args.gait
    if diffs:
        for k, v in diffs.items():
            if not np.isfinite(v):
                raise FlapgymValueError(f"--{k.replace('_', '-')} must be a finite number (rad), got {v!r}")
        gait = load_gait(args.gait).replace(**diffs)
    try:
        r = flapgym.simulate(args.insect, gait, periods=args.periods, abdomen=not args.no_abdomen,
                             options=opts, n_samples=args.samples, check_bounds=not args.allow_out_of_bounds,
                             R0=R0, omega0=args.omega0)
    except FlapgymValueError as e:
        msg = str(e)
        for k in diffs:  # the field as the user typed it
            msg = msg.replace(f"gait.{k} ", f"--{k.replace('_', '-')} ")
        raise FlapgymValueError(msg) from None
    if args.out is not None:
        _write_series(args.out, r)
    if args.plot is not None:
        from flapgym.report.plots import plot_wingbeat

        plot_wingbeat(r, args.plot)
    d = r.to_dict()
    if args.json:
        print_json(d)
        return 0
    s = r.settings
    print(f"flapgym {d['flapgym_version']}: {s['insect']} / {s['gait'] or args.gait}, {r.periods} wingbeat(s), "
          f"abdomen {'undulating' if s['abdomen'] else 'fixed'}, body={s['body']}, body_rate_frame={s['body_rate_frame']}, "
          f"wing_centroid={s['wing_centroid']}")
    for v in s.get("out_of_bounds") or ():
        print(f"  out of bounds (--allow-out-of-bounds): {v}")
    print(f"  J (eq 19, first wingbeat)      {r.J:.6g}")
    print(f"    w1 |int E dt|                {1e4 * abs(r.energy_integral):.6g}")
    print(f"    w2 |int ||tau|| dt|          {1e3 * abs(r.torque_integral):.6g}")
    print(f"  dx = x(T) - x(0) - x_f  (m)    {_fmt(r.dx)}")
    print(f"  dv = v(T) - v(0)        (m/s)  {_fmt(r.dv)}")
    print(f"  x after {r.periods} wingbeat(s) (m)    {np.array2string(r.x_T, precision=5)}")
    print(f"  v after {r.periods} wingbeat(s) (m/s)  {np.array2string(r.v_T, precision=5)}")
    if s["body"] == "free":
        R = r.R[-1]
        print(f"  thorax pitch after {r.periods} wingbeat(s) {np.degrees(np.arctan2(R[0, 2], R[0, 0])):+.2f} deg "
              f"(from {np.degrees(np.arctan2(r.R[0][0, 2], r.R[0][0, 0])):+.2f}), omega (rad/s) "
              f"{np.array2string(r.omega[-1], precision=4)}")
    print(f"  mean power (W)                 {r.mean_power:.6g}")
    print(f"  mean energy (J)                {r.mean_energy:.6g}")
    sd = d.get("spring_damper")
    if sd and sd.get("k") is not None:
        print(f"  spring-damper fit of tau_A2    k={sd['k']:.5g} N m/rad, c={sd['c']:.5g} N m s/rad, tau_0={sd['tau_0']:.5g} N m")
    if args.out:
        print(f"  time series written to {args.out}")
    if args.plot:
        print(f"  plot written to {args.plot}")
    return 0
