"""Measure the choice of formulation behind flapgym.baselines (docs/optimizer.md).

Runs SLSQP from the same Sobol start points on

- ``reduced``: the baseline (v0 solved by Newton shooting inside every evaluation,
  implicit-function gradients, only the position condition as a constraint), and
- ``full``: v0 as two more optimisation variables with the velocity periodicity as two
  more equality constraints (plain forward-difference gradients in (p, v0);
  :func:`flapgym.baselines.local.local_solve_full`),

and prints, per start, the verified J (rel 1e-10, 1001 samples), whether the result is
periodic to 1e-5, SLSQP iterations, wingbeat simulations and wall time.

    python benchmarks/optimizer_formulations.py --insect monarch --task hover --starts 3
"""

from __future__ import annotations

import argparse
import json
import sys
import time

from flapgym.baselines import OptimizerSettings, Problem
from flapgym.baselines.local import local_solve, local_solve_full, polish
from flapgym.baselines.optimizer import design_starts


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--insect", default="monarch")
    ap.add_argument("--task", default="hover")
    ap.add_argument("--starts", type=int, default=3)
    ap.add_argument("--maxiter", type=int, default=200)
    ap.add_argument("--abdomen", type=int, default=1, help="0: abdomen fixed")
    a = ap.parse_args(argv)
    prob = Problem(a.insect, a.task, bool(a.abdomen))
    starts, _, _ = design_starts(prob, OptimizerSettings(starts=a.starts))
    out = []
    for k, u0 in enumerate(starts[: a.starts]):
        for name in ("reduced", "full"):
            t0 = time.time()
            prob.reset()
            try:
                if name == "reduced":
                    r = local_solve(prob, u0, maxiter=a.maxiter)
                else:
                    r = local_solve_full(prob, u0, maxiter=a.maxiter)
                n_sim = prob.n_sim
                _, ver = polish(prob, r["u"], r["v0"])
                ok = max(map(abs, ver["dx"])) <= 1e-5 and max(map(abs, ver["dv"])) <= 1e-5 and not ver["violations"]
                row = {"start": k, "formulation": name, "J": ver["J"], "feasible": bool(ok), "nit": r["nit"],
                       "simulations": n_sim, "wall_s": round(time.time() - t0, 1), "message": str(r["message"])}
            except Exception as e:  # noqa: BLE001
                row = {"start": k, "formulation": name, "failed": f"{type(e).__name__}: {e}",
                       "wall_s": round(time.time() - t0, 1)}
            out.append(row)
            print(json.dumps(row), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
