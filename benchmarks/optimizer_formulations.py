"""Measure the choice of formulation behind flapgym.baselines (docs/optimizer.md).

Runs SLSQP from the same Sobol start points on

- ``reduced``: the baseline (v0 solved by Newton shooting inside every evaluation,
  implicit-function gradients, only the position condition as a constraint), and
- ``full``: v0 as two more optimisation variables with the velocity periodicity as two
  more equality constraints (plain forward-difference gradients in (p, v0)),

and prints, per start, the verified J (rel 1e-10, 1001 samples), whether the result is
periodic to 1e-5, SLSQP iterations, wingbeat simulations and wall time.

    python benchmarks/optimizer_formulations.py --insect monarch --task hover --starts 3
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np
from scipy.optimize import minimize

from flapgym.baselines import OptimizerSettings, Problem
from flapgym.baselines.local import local_solve, polish
from flapgym.baselines.optimizer import design_starts
from flapgym.model.gait import V0_BOUNDS
from flapgym.sim.simulate import W1, W2, simulate_batch


def full_space(prob: Problem, u0: np.ndarray, maxiter: int) -> dict:
    """SLSQP over (u, w, sigma), w the normalised (v0_x, v0_z)."""
    prob.reset()
    n = prob.n
    vlo, vhi = V0_BOUNDS
    ev0 = prob.evaluate(u0)  # shooting only for a fair start (the same v0 as the reduced solve)
    w0 = (ev0.v0[[0, 2]] - vlo) / (vhi - vlo)
    Js = ev0.J
    ls = prob.length_scale
    A, b = prob.linear_constraints()
    cache: dict[bytes, np.ndarray] = {}
    gcache: dict[bytes, np.ndarray] = {}
    h = prob.h_fd

    def rows(z):
        u, w = z[:n], z[n : n + 2]
        v = np.zeros(3)
        v[[0, 2]] = vlo + w * (vhi - vlo)
        return prob.kin(np.clip(u, 0, 1)), v

    def F_of(br, v0s):
        return np.column_stack([br.x_T[:, 0] - prob.x_f[0], br.x_T[:, 2] - prob.x_f[2],
                                br.v_T[:, 0] - v0s[:, 0], br.v_T[:, 2] - v0s[:, 2],
                                br.energy_integral, br.torque_integral])

    def F(z):
        k = z.tobytes()
        if k not in cache:
            kin, v = rows(z)
            br = simulate_batch(prob.insect, kin[None], v[None], n_samples=prob.n_samples, options=prob.options)
            prob.n_sim += 1
            cache[k] = F_of(br, v[None])[0]
        return cache[k]

    def D(z):
        k = z.tobytes()
        if k not in gcache:
            kin, v = rows(z)
            m = n + 2
            kins = np.tile(kin, (m + 1, 1))
            v0s = np.tile(v, (m + 1, 1))
            steps = np.empty(m)
            for j in range(n):
                steps[j] = -h if z[j] + h > 1 else h
                kins[1 + j, prob._kslot[j]] += steps[j] * (prob.hi[j] - prob.lo[j])
            for j, c in enumerate((0, 2)):
                steps[n + j] = h
                v0s[1 + n + j, c] += h * (vhi - vlo)
            br = simulate_batch(prob.insect, kins, v0s, n_samples=prob.n_samples, options=prob.options)
            prob.n_sim += m + 1
            Fm = F_of(br, v0s)
            gcache[k] = (Fm[1:] - Fm[0]).T / steps
        return gcache[k]

    fun = lambda z: z[-1] + W2 * F(z)[5] / Js
    jac = lambda z: np.concatenate([W2 * D(z)[5] / Js, [1.0]])
    ceq = lambda z: np.concatenate([F(z)[0:2] / ls, F(z)[2:4]])
    dceq = lambda z: np.hstack([np.vstack([D(z)[0:2] / ls, D(z)[2:4]]), np.zeros((4, 1))])

    def cin(z):
        e = W1 * F(z)[4] / Js
        return np.concatenate([[z[-1] - e, z[-1] + e], A @ z[:n] + b])

    def dcin(z):
        de = W1 * D(z)[4] / Js
        r = np.vstack([np.concatenate([-de, [1.0]]), np.concatenate([de, [1.0]])])
        lin = np.hstack([A, np.zeros((A.shape[0], 3))])
        return np.vstack([r, lin])

    z0 = np.concatenate([u0, w0, [abs(W1 * ev0.E_int / Js)]])
    res = minimize(fun, z0, jac=jac, method="SLSQP", bounds=[(0, 1)] * (n + 2) + [(0, None)],
                   constraints=[{"type": "eq", "fun": ceq, "jac": dceq}, {"type": "ineq", "fun": cin, "jac": dcin}],
                   options={"maxiter": maxiter, "ftol": 1e-10})
    u = np.clip(res.x[:n], 0, 1)
    _, v = rows(res.x)
    return {"u": u, "v0": v, "nit": int(res.nit), "message": res.message}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--insect", default="monarch")
    ap.add_argument("--task", default="hover")
    ap.add_argument("--starts", type=int, default=3)
    ap.add_argument("--maxiter", type=int, default=200)
    a = ap.parse_args(argv)
    prob = Problem(a.insect, a.task)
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
                    r = full_space(prob, u0, a.maxiter)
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
