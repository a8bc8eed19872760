"""``flapgym reproduce``: the paper's tables and figures with flapgym's numbers, as a report."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("reproduce", help="write a report reproducing every table and figure of the paper",
                       description="Write DIR/report.md (with PNG figures) and DIR/report.json. --quick evaluates "
                                   "the published gaits only: about 30 s to 2.5 minutes (30 s and 142 s measured on a shared 2-core "
                                   "machine). The full run also re-optimises the seven cases with the default "
                                   "optimizer settings: about 4 minutes on 2 free cores (the seven optimisations took "
                                   "193 s, benchmarks/results/optimizer_table.md), 20 minutes measured on one loaded "
                                   "core; the optimisations are cached and resumable in DIR/optimize.")
    p.add_argument("--quick", action="store_true", help="published gaits only: no re-optimisation, no training")
    p.add_argument("--out", type=Path, default=Path("out/report"), help="output folder (default out/report)")
    p.add_argument("--rl", type=Path, default=None, help="include an agents/compare.py output folder (holding compare.json)")
    p.add_argument("--closed-loop", type=Path, default=None, metavar="FILE",
                   help="include a `flapgym robustness --json` output (open loop vs LQR vs learned controllers)")
    p.add_argument("--only", nargs="*", default=None, help="only these sections (names as in report.json)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from flapgym.report.reproduce import SECTIONS, reproduce
    from flapgym.errors import FlapgymValueError

    from flapgym.cli._checks import check_out_dir

    check_out_dir("--out", args.out)
    if args.rl is not None:
        from flapgym.report.reproduce import check_rl_folder

        check_rl_folder(args.rl, "--rl")
    if args.closed_loop is not None and not args.closed_loop.is_file():
        raise FlapgymValueError(f"--closed-loop {str(args.closed_loop)!r} must be a file written by "
                                "`flapgym robustness --json`")
    if args.only:
        bad = [n for n in args.only if n not in dict(SECTIONS)]
        if bad:
            raise FlapgymValueError(f"--only: unknown section(s) {bad}; valid: {[n for n, _ in SECTIONS]}")
    r = reproduce(args.out, quick=args.quick, rl=args.rl, progress=not args.quiet and sys.stderr.isatty(), only=args.only,
                  closed_loop=args.closed_loop)
    print(f"wrote {args.out / 'report.md'} and {args.out / 'report.json'} in {r['wall_s']:.0f} s")
    return 0
