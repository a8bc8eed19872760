"""Timing of the Floquet evaluator (issue 4, must show 5): prints one line per case.

    python benchmarks/bench_floquet.py [--repeat N]

One evaluation = ``flapgym.stability.floquet(insect, gait, n_samples=0)``: the
variational monodromy at the evaluator's default accuracy (rel 1e-11) plus the
eigen-analysis, on one core (the integrator is single-threaded). Compilation is
excluded (a warm-up call first). Also timed: the finite-difference check (12 runs at
rel 1e-12) and the periodic-orbit search from the published v0.
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

from flapgym.stability import find_orbit, floquet

CASES = [
    ("monarch", "monarch-hover"), ("monarch", "monarch-hover-fixed-abdomen"),
    ("monarch", "monarch-climb"), ("monarch", "monarch-climb-fixed-abdomen"),
    ("hawkmoth", "hawkmoth-hover"), ("bumblebee", "bumblebee-hover"), ("fruitfly", "fruitfly-hover"),
]


def _time(fn, repeat):
    fn()
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return min(ts), statistics.median(ts)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    warnings.simplefilter("ignore", RuntimeWarning)
    print(f"{'gait':30s} {'variational (s)':>17s} {'fd (s)':>9s} {'find_orbit (s)':>15s}   (min / median of {a.repeat})")
    worst = 0.0
    for insect, gait in CASES:
        v = _time(lambda: floquet(insect, gait, n_samples=0), a.repeat)
        f = _time(lambda: floquet(insect, gait, method="fd", n_samples=0), max(1, a.repeat // 2))
        o = _time(lambda: find_orbit(insect, gait), max(1, a.repeat // 2))
        worst = max(worst, v[1])
        print(f"{gait:30s} {v[0]:8.4f} / {v[1]:6.4f} {f[1]:9.4f} {o[1]:15.4f}")
    print(f"slowest median variational evaluation: {worst:.4f} s (budget 1 s)")


if __name__ == "__main__":
    main()
