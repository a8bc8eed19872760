"""``flapgym floquet``: Floquet multipliers of a gait's wingbeat (paper section 4).

Evaluates one wingbeat of a gait (optionally after finding its periodic orbit) and
prints the multipliers, exponents, mode labels and the stable/unstable verdict;
``--compare-insects`` gives the paper's Fig 14 comparison of the four insects.
"""

from __future__ import annotations

import argparse
from typing import Any

from flapgym.errors import FlapgymValueError

__all__ = ["register", "run"]

_HELP = "Floquet multipliers and exponents of a gait's wingbeat; periodic-orbit finder (paper section 4)"


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "floquet", help=_HELP,
        description=(
            "Monodromy of one wingbeat (variational equation with saltation at the lift switches, or "
            "central finite differences), its multipliers rho, exponents mu = ln(rho)/T, modes and the "
            "stable/unstable verdict. --find-orbit first finds v0 with v(T) = v(0) by Newton shooting. "
            "--compare-insects: Fig 14 (the four insects' Table 3 gaits). See docs/stability.md."
        ),
    )
    p.add_argument("--insect", default=None, help="insect name or file (default: the gait's own insect)")
    p.add_argument("--gait", default=None, help="shipped gait name or gait file (default monarch-hover)")
    p.add_argument("--no-abdomen", action="store_true", help="hold the abdomen at theta_A0 (theta_Am = 0)")
    p.add_argument("--passive-abdomen", action="store_true",
                   help="with --body free: the abdomen's pitch free under the spring-damper (flapgym passive; "
                        "14 tangent coordinates, the abdomen's modes named)")
    from flapgym.cli.passive import add_spring_args

    add_spring_args(p, "with --passive-abdomen, the paper's fit for monarch-hover/monarch-climb")
    p.add_argument("--find-orbit", action="store_true", help="find the periodic orbit's v0 first (Newton shooting)")
    p.add_argument("--method", default="variational", choices=("variational", "fd"),
                   help="variational equation with saltation (default) or central finite differences")
    p.add_argument("--v0", type=float, nargs=3, metavar=("VX", "VY", "VZ"), default=None,
                   help="initial velocity (m/s) instead of the gait's")
    p.add_argument("--start-periods", type=int, default=0, metavar="K",
                   help="analyse the wingbeat [K T, (K+1) T] of the flight started from v0 (K = 0 to 1000; an "
                        "unstable gait drifts off its orbit, so the flight to K T may fail first, as the monarch "
                        "hover gait's does from about K = 600: the result says so and the exit status is 1)")
    p.add_argument("--rtol", type=float, default=None,
                   help="relative tolerance of the variational run, in (0, 1e-3] (default 1e-11)")
    p.add_argument("--compare-insects", action="store_true",
                   help="Fig 14: slowest exponent and multipliers per wingbeat for the four insects")
    p.add_argument("--plot", metavar="DIR", default=None,
                   help="write the figures (modes and periodic parts, Figs 10/11; Fig 14) into DIR (needs matplotlib)")
    p.add_argument("--allow-out-of-bounds", action="store_true",
                   help="analyse a gait outside the Table 1 bounds (an experiment: the result's warnings list them)")
    p.add_argument("--body", default="prescribed", choices=("prescribed", "free"),
                   help="thorax model: prescribed (the paper, default) or free (12 tangent coordinates, "
                        "docs/free_flight.md)")
    p.add_argument("--thorax-row", default="paper", choices=("paper", "virtual-work"),
                   help="with --body free: the thorax row of eq 16 (docs/model.md, Free thorax)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.set_defaults(func=run)


def _run_free(args: argparse.Namespace) -> int:
    from flapgym.cli import print_json
    from flapgym.sim.simulate import ModelOptions
    from flapgym.stability.free_floquet import FD_RTOL, free_floquet

    if args.compare_insects or args.find_orbit or args.start_periods or args.plot or args.method != "variational":
        raise FlapgymValueError("--body free analyses the first wingbeat from the gait's state by central differences; "
                                "it takes no --compare-insects/--find-orbit/--start-periods/--plot/--method")
    from flapgym.cli.simulate import _abdomen_args

    gait = args.gait or "monarch-hover"
    abdomen, spring = _abdomen_args(args)
    res = free_floquet(args.insect, gait, abdomen=abdomen, v0=args.v0, spring=spring,
                       options=ModelOptions(thorax_row=args.thorax_row),
                       rtol=FD_RTOL if args.rtol is None else args.rtol)
    if args.json:
        print_json(res.to_dict())
        return 0 if res.status == 0 else 1
    ab = {"fixed": " (abdomen fixed)", "undulating": ""}.get(res.abdomen, "")
    if res.abdomen == "passive":
        k, c, t0 = res.spring
        ab = f" (abdomen passive: k={k:.5g} N m/rad, c={c:.5g} N m s/rad, tau_0={t0:.5g} N m)"
    print(f"{gait}{ab}, body free: {res.message}")
    print(f"eq 14 frame {res.body_rate_frame}, thorax row {res.thorax_row}; {res.method}")
    print(f"T = {res.T:.6f} s, periodicity residual |difference(y0, y_T)| (dR, dv, dW) = {res.periodicity_residual:.3g}"
          f"{' (not a periodic orbit: the first wingbeat linearised)' if res.periodicity_residual > 1e-6 else ''}")
    print(f"{'mode':>4s} {'label':>9s} {'share':>6s} {'rho':>18s} {'|rho|':>8s} {'mu (1/s)':>10s}")
    for i, z in enumerate(res.multipliers):
        print(f"{i + 1:4d} {res.labels[i]:>9s} {res.shares[i]:6.2f} {_fmt_c(z):>18s} {abs(z):8.4f} "
              f"{res.exponents[i].real:10.4f}")
    print(f"{res.monodromy.shape[0]} tangent coordinates; plus three position multipliers exactly 1 (translation); "
          f"{'stable' if res.stable else 'unstable'}")
    return 0 if res.status == 0 else 1


def _fmt_c(z: complex) -> str:
    if abs(z.imag) < 1e-12:
        return f"{z.real:.4f}"
    return f"{z.real:.4f}{z.imag:+.4f}i"


def run(args: argparse.Namespace) -> int:
    from flapgym.cli import print_json
    from flapgym.cli._checks import check_float, check_int, check_out_dir

    check_int("--start-periods", args.start_periods, 0, 1000)
    check_float("--rtol", args.rtol, 0.0, 1e-3, lo_open=True)
    for i, v in enumerate(args.v0 or ()):
        check_float(f"--v0[{i}]", v, -10.0, 10.0)
    check_out_dir("--plot", args.plot)
    if args.body == "free":
        return _run_free(args)
    if args.passive_abdomen:
        raise FlapgymValueError("--passive-abdomen needs --body free here (flapgym passive analyses the passive "
                                "abdomen with the thorax prescribed)")
    from flapgym.cli.simulate import _abdomen_args

    _abdomen_args(args)  # spring flags without --passive-abdomen: one line, exit 2
    if args.compare_insects:
        if args.gait is not None or args.insect is not None or args.v0 is not None or args.start_periods:
            raise FlapgymValueError("--compare-insects uses the four insects' Table 3 gaits; it takes no --insect/--gait/--v0/--start-periods")
        from flapgym.stability import compare_insects

        out = compare_insects(find_orbit=args.find_orbit, plot_dir=args.plot, method=args.method,
                              **({"rtol": args.rtol} if args.rtol is not None else {}))
        if args.json:
            print_json(out)
            return 0
        print(f"Fig 14 comparison ({'periodic orbits' if args.find_orbit else 'published gaits'}, method {args.method})")
        print(f"{'insect':10s} {'f (Hz)':>9s} {'rho per wingbeat (velocity modes)':>36s} {'slowest mu (1/s)':>17s}  stable")
        for r in out["insects"]:
            mods = ", ".join(f"{m:.4f}" for m in (r["multiplier_moduli"] or []))
            print(f"{r['insect']:10s} {r['f']:9.3f} {mods:>36s} {r['slowest_exponent']:17.4f}  {r['stable']}")
        for pth in out["plots"]:
            print(f"wrote {pth}")
        return 0
    from flapgym.stability import floquet

    gait = args.gait or "monarch-hover"
    kw: dict[str, Any] = {}
    if args.rtol is not None:
        kw["rtol"] = args.rtol
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # reported in the result's message/warnings
        res = floquet(args.insect, gait, find_orbit=args.find_orbit, method=args.method,
                      abdomen=not args.no_abdomen, v0=args.v0, start_periods=args.start_periods,
                      n_samples=201 if args.plot else 0, allow_out_of_bounds=args.allow_out_of_bounds, **kw)
    plots: list[str] = []
    if args.plot and res.multipliers is not None:
        from flapgym.stability.plots import plot_modes

        plots = plot_modes(res, args.plot)
    if args.json:
        d = res.to_dict()
        d["plots"] = plots
        print_json(d)
        return 0 if res.success else 1
    print(f"{gait}{' (abdomen fixed)' if args.no_abdomen else ''}: {res.message}")
    for w in res.warnings:
        if w.startswith("out of bounds"):
            print(f"  {w}")
    print(f"method {res.method}, T = {res.T:.6f} s, v0 = [{', '.join(f'{x:.6f}' for x in res.v0)}] m/s, "
          f"|v(T) - v(0)| = {res.orbit_residual:.3g} m/s")
    if res.orbit is not None:
        print(f"orbit: {res.orbit.message}")
    if res.multipliers is not None:
        print(f"{'mode':>4s} {'label':>13s} {'rho':>18s} {'|rho|':>8s} {'mu (1/s)':>10s}")
        for i in range(6):
            print(f"{i + 1:4d} {res.labels[i]:>13s} {_fmt_c(res.multipliers[i]):>18s} {abs(res.multipliers[i]):8.4f} "
                  f"{res.exponents[i].real:10.4f}")
        print(f"slowest exponent {res.slowest_exponent:.4f} 1/s (mode {res.slowest_mode + 1}); "
              f"{'stable' if res.stable else 'unstable'}")
    for pth in plots:
        print(f"wrote {pth}")
    return 0 if res.success else 1
