"""``flapgym lqr``: discrete-time LQR on the wingbeat map of a gait (docs/closed_loop.md).

Linearises the wingbeat-to-wingbeat map at the gait's periodic orbit (A the monodromy,
B central differences over the corrected gait parameters), solves the LQR, and checks
the gains: the closed-loop multipliers eig(A - B K) it predicts against the ones
measured by central differences of the closed-loop wingbeat map through the simulator.
``--body free``: the free thorax's 12-state map about a free orbit, with the left-right wing
differences among the inputs; prints the controllability rank, symmetric inputs alone and all.
"""

from __future__ import annotations

import argparse
from typing import Any

__all__ = ["register", "run"]

_HELP = "LQR on the wingbeat map: gains, predicted and measured closed-loop multipliers"


def register(subparsers: Any) -> None:
    # defaults of flapgym.baselines.lqr (not imported here: it loads the compiled simulator)
    p = subparsers.add_parser(
        "lqr", help=_HELP,
        description=(
            "Discrete-time LQR on the wingbeat-to-wingbeat map linearised at the gait's periodic orbit "
            "(state: position error and velocity error; inputs: corrections of gait parameters). Prints the "
            "gain K, the open-loop multipliers eig(A), the predicted closed-loop multipliers eig(A - B K) and "
            "the ones measured by central differences of the closed-loop map through the simulator. "
            "See docs/closed_loop.md."
        ),
    )
    p.add_argument("--gait", default=None,
                   help="shipped gait name or gait file (default: the task's optimizer gait shipped with flapgym; "
                        "--body free: monarch-hover, whose free orbit the shooting finds)")
    p.add_argument("--body", default="prescribed",
                   help="thorax model: prescribed (6 states, default) or free (12 tangent states: position, "
                        "attitude, velocity, angular velocity; docs/closed_loop.md, Free thorax)")
    p.add_argument("--task", default="monarch-hover", choices=("monarch-hover", "monarch-climb"),
                   help="task whose optimizer gait is the default (monarch-hover)")
    p.add_argument("--insect", default="monarch", help="insect name or file (default monarch)")
    p.add_argument("--inputs", nargs="+", default=None, metavar="PARAM",
                   help="gait parameters the controller corrects (--body free adds the wing differences "
                        "dphi_m dphi_0 dtheta_0 dpsi_0; default beta phi_m theta_0)")
    p.add_argument("--position-scale", type=float, default=None, metavar="M",
                   help="Bryson scale of the position error, m (default 0.005)")
    p.add_argument("--velocity-scale", type=float, default=None, metavar="M/S",
                   help="Bryson scale of the velocity error, m/s (default 0.01)")
    p.add_argument("--input-scale", type=float, default=None, metavar="RAD",
                   help="Bryson scale of a gait correction, rad (default 0.05)")
    p.add_argument("--attitude-scale", type=float, default=None, metavar="RAD",
                   help="--body free: Bryson scale of the attitude error, rad (default 0.05)")
    p.add_argument("--rate-scale", type=float, default=None, metavar="RAD/S",
                   help="--body free: Bryson scale of the angular-velocity error, rad/s (default 0.5)")
    p.add_argument("--allow-out-of-bounds", action="store_true",
                   help="design around a gait outside the Table 1 bounds (an experiment: the output says so)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.set_defaults(func=run)


def _fmt(m: Any) -> str:
    return f"{m[0]:+.6f}{m[1]:+.6f}i" if isinstance(m, list) else f"{m:+.6f}"


def run(args: argparse.Namespace) -> int:
    from flapgym.baselines.lqr import BODIES, LQRWeights, design_lqr
    from flapgym.cli import print_json

    from flapgym.cli._checks import check_float
    from flapgym.errors import FlapgymValueError

    if args.body not in BODIES:
        raise FlapgymValueError(f"--body must be one of {', '.join(BODIES)}, got {args.body!r}")
    free_only = ("attitude_scale", "rate_scale")
    given = {k: getattr(args, k) for k in ("position_scale", "velocity_scale", "input_scale") + free_only
             if getattr(args, k) is not None}
    for k, v in given.items():  # named as typed, before any work
        check_float(f"--{k.replace('_', '-')}", v, 0.0, 1e3, lo_open=True)
        if k in free_only and args.body != "free":
            raise FlapgymValueError(f"--{k.replace('_', '-')} weighs a free-thorax state: it needs --body free")

    try:
        d = design_lqr(args.insect, args.gait, inputs=args.inputs, weights=LQRWeights(**given),
                       task=args.task, allow_out_of_bounds=args.allow_out_of_bounds, body=args.body)
    except FlapgymValueError as e:
        msg = str(e)
        if "LQR input" in msg:
            msg = "--inputs: " + msg
        raise FlapgymValueError(msg) from None
    out = d.to_dict(d.measured_multipliers())
    if args.allow_out_of_bounds:
        from flapgym.model.insect import load_insect

        out["out_of_bounds"] = d.gait.violations(load_insect(args.insect).f_n)
    if args.json:
        print_json(out)
        return 0
    free = out["body"] == "free"
    print(f"LQR on the {'free-thorax ' if free else ''}wingbeat map of {out['gait']} ({out['insect']}), "
          f"inputs {', '.join(out['inputs'])}")
    for v in out.get("out_of_bounds") or ():
        print(f"  out of bounds (--allow-out-of-bounds): {v}")
    print(f"orbit v* = {', '.join(f'{v:.6f}' for v in out['v_star'])} m/s (residual {out['orbit_residual']:.2g})")
    if free:
        o = out["orbit"]
        print(f"free orbit: thorax_row={o['thorax_row']}, body_rate_frame={o['body_rate_frame']}, drift per wingbeat "
              f"{', '.join(f'{1e3 * v:+.2f}' for v in o['drift_per_wingbeat'])} mm")
        c = out["controllability"]
        for key, label in (("symmetric", "symmetric inputs " + " ".join(c["symmetric_inputs"])),
                           ("all", "all inputs " + " ".join(c["all_inputs"]))):
            r = c[key]
            if r is None:
                continue
            unc = ", ".join(f"{u['modulus']:.3g}" for u in r["uncontrollable"])
            print(f"controllability rank of the 12-state map, {label}: {r['rank']}/{r['n']}"
                  + (f"; the inputs cannot move {' '.join(r['unreachable'])}, uncontrollable multipliers |rho| {unc}"
                     if unc else "") + ("" if r["stabilisable"] else "; not stabilisable"))
        print("K (rows: inputs; columns: x y z [rad/m], dR1 dR2 dR3 [rad/rad], v1 v2 v3 [rad/(m/s)], "
              "W1 W2 W3 [rad/(rad/s)]):")
    else:
        print("K (rows: inputs; columns: x, y, z [rad/m], xdot, ydot, zdot [rad/(m/s)]):")
    for n, row in zip(out["inputs"], out["K"]):
        print(f"  {n:10s} " + " ".join(f"{v:+9.4f}" for v in row))
    print(f"{'open loop':>22s} {'predicted':>22s} {'measured':>22s}")
    for a, b, c in zip(out["open_loop_multipliers"], out["predicted_multipliers"], out["measured_multipliers"]):
        print(f"{_fmt(a):>22s} {_fmt(b):>22s} {_fmt(c):>22s}")
    print(f"max |predicted - measured| = {out['max_multiplier_difference']:.2e}; "
          f"Riccati residual {out['riccati_residual']:.1e}")
    return 0
