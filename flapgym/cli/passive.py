"""``flapgym passive``: fly a Table 1 gait with the abdomen pitch free under a spring-damper."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["register", "run", "add_spring_args", "spring_from_args"]


def add_spring_args(p: argparse.ArgumentParser, default: str = "the paper's fit for the gait") -> None:
    """The spring-damper flags of the passive abdomen (``flapgym passive``, ``simulate``, ``floquet``)."""
    p.add_argument("--k", type=float, default=None, help=f"spring constant (N m/rad), >= 0 (default: {default})")
    p.add_argument("--c", type=float, default=None,
                   help=f"damping (N m s/rad), >= 0 (default: {default}, negative for the climb)")
    p.add_argument("--tau0", type=float, default=None, help="preload torque (N m)")
    p.add_argument("--allow-negative", action="store_true",
                   help="accept a negative --k or --c (an energy-injecting joint, as the paper's climb fit)")


def spring_from_args(args: argparse.Namespace, fitted: tuple[float, float, float]) -> tuple[float, float, float]:
    """(k, c, tau_0) from the flags of :func:`add_spring_args`, each defaulting to ``fitted``;
    checked (a negative k or c only with --allow-negative)."""
    from flapgym.cli._checks import check_float
    from flapgym.errors import FlapgymValueError

    for flag, v in (("--k", args.k), ("--c", args.c), ("--tau0", args.tau0)):
        check_float(flag, v, -1.0, 1.0)  # N m per rad (or rad/s): the paper's fits are ~1e-4 and smaller
        if flag != "--tau0" and v is not None and v < 0 and not args.allow_negative:
            raise FlapgymValueError(f"{flag} must be >= 0 (a spring or damper that injects energy), got {v:g}; "
                                    "add --allow-negative to fly it anyway")
    k0, c0, t0 = fitted
    return (k0 if args.k is None else args.k, c0 if args.c is None else args.c, t0 if args.tau0 is None else args.tau0)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("passive", help="is the abdomen passive? simulate it as a free spring-damper joint",
                       description="Let theta_A move freely under tau_A2 = -k theta_A - c theta_A' + tau_0 (default: the "
                                   "paper's fit for the gait) and compare with the prescribed undulation.")
    p.add_argument("--gait", choices=["monarch-hover", "monarch-climb"], default="monarch-hover")
    add_spring_args(p, "the paper's fit")
    p.add_argument("--wingbeats", type=int, default=30, help="wingbeats to fly, 2 to 2000 (default 30)")
    p.add_argument("--plot", type=Path, default=None, help="PNG of theta_A, passive vs prescribed")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from flapgym.cli import print_json
    from flapgym.passive import FITTED, SpringDamperLaw, fly_until_diverged, passive_study

    from flapgym.cli._checks import check_int, check_out_file

    check_int("--wingbeats", args.wingbeats, 2, 2000)
    case = args.gait.split("-")[1]
    spring = spring_from_args(args, FITTED[case])
    args.plot = check_out_file("--plot", args.plot, (".png", ".pdf", ".svg"), default_name=f"{args.gait}-passive.png")
    law = SpringDamperLaw(*spring, allow_negative=True)  # user values were checked above; the paper's climb c < 0
    s = passive_study(case, law, wingbeats=args.wingbeats)
    if args.plot is not None:
        import flapgym
        from flapgym.physics.kinematics import abdomen_angle
        from flapgym.report.plots import legend_above, plot_passive, require_matplotlib, save_figure

        plt = require_matplotlib()
        g = flapgym.load_gait(args.gait)
        fl, _ = fly_until_diverged("monarch", g, law, args.wingbeats)
        fig, ax = plt.subplots(figsize=(9, 3.5))
        plot_passive(ax, fl.t, np.degrees(fl.theta_A), np.degrees(abdomen_angle(g.kin(), fl.t)[0]))
        ax.set_xlabel("t (s)")
        ax.set_ylabel("theta_A (deg)")
        ax.grid(alpha=0.3)
        legend_above(ax)
        fig.suptitle(f"{args.gait}: abdomen free under k = {law.k:.4g} N m/rad, c = {law.c:.4g} N m s/rad")
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        save_figure(fig, args.plot)
    if args.json:
        print_json(s)
        return 0
    print(f"flapgym passive: {args.gait}, k = {law.k:.5g} N m/rad, c = {law.c:.5g} N m s/rad, tau_0 = {law.tau_0:.5g} N m")
    if "passive_theta_A" in s:
        pt, pr = s["passive_theta_A"], s["prescribed_theta_A"]
        print(f"  settles onto a periodic motion: {'yes' if s['settled'] else 'no'}")
        print(f"  theta_A amplitude {pt['amplitude_deg']:.3f} deg (prescribed {pr['amplitude_deg']:.3f}), "
              f"mean {pt['mean_deg']:.3f} deg (prescribed {pr['mean_deg']:.3f}), phase {pt['phase_rad']:.3f} rad "
              f"(prescribed {pr['phase_wrapped_rad']:.3f})")
        c = s.get("comparison")
        if c:
            for k_ in ("passive", "prescribed_undulation", "fixed_abdomen"):
                print(f"  {k_:22s} J = {c[k_]['J']:.5g}, mean power = {c[k_]['mean_power']:.5g} W, "
                      f"mean energy = {c[k_]['mean_energy']:.5g} J")
    else:
        print(f"  {s.get('verdict')}")
    o = s.get("orbit", {})
    print(f"  passive orbit: {o.get('message')}; velocity-and-abdomen multipliers abs(rho) = "
          f"{', '.join(f'{m:.4g}' for m in o.get('moduli', []))}; stable: {o.get('stable')}")
    if args.plot is not None:
        print(f"  plot written to {args.plot}")
    return 0
