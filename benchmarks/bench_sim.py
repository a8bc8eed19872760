"""Simulator speed against a plain SciPy + NumPy baseline of the same model.

    python benchmarks/bench_sim.py            # prints both, and the ratio

The baseline is flapgym's own physics run uncompiled (NUMBA_DISABLE_JIT=1: plain Python
on tuples and NumPy arrays) under SciPy's solve_ivp (RK45, rtol 1e-7, dense output for
the 1001 objective samples): the "plain solve_ivp + NumPy implementation" of the issue.
The compiled figures are `flapgym bench`'s (medians, one core).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

BASELINE = r"""
import json, time, numpy as np
from scipy.integrate import solve_ivp
import flapgym
from flapgym.physics import layout as L
from flapgym.physics.dynamics import live_aux, sample_outputs
from flapgym.sim.models import rhs
from flapgym.sim.simulate import pack_insect
g = flapgym.load_gait("monarch-hover"); ins = pack_insect(flapgym.load_insect("monarch")); kin = g.kin()
live = live_aux(ins); T = 1 / g.f
def f(t, y):
    dy = np.empty(6); rhs(0, t, y, kin, ins, live, dy); return dy
def traj():
    return solve_ivp(f, (0, T), np.r_[0, 0, 0, g.v0], rtol=1e-7, atol=1e-9, dense_output=True)
def objective():
    s = traj(); tt = np.linspace(0, T, 1001); Y = s.sol(tt); out = np.zeros(L.O_LEN); E = []; tn = []
    for k, t in enumerate(tt):
        sample_outputs(t, tuple(Y[:3, k]), tuple(Y[3:, k]), kin, ins, out); E.append(out[L.O_E]); tn.append(np.linalg.norm(out[3:12]))
    return 1e4 * abs(np.trapezoid(E, tt)) + 1e3 * abs(np.trapezoid(tn, tt))
t0 = time.perf_counter(); n = 0
while time.perf_counter() - t0 < 3: traj(); n += 1
tr = n / (time.perf_counter() - t0)
t0 = time.perf_counter(); n = 0
while time.perf_counter() - t0 < 4: J = objective(); n += 1
ob = n / (time.perf_counter() - t0)
print(json.dumps({"trajectory_per_s": tr, "trajectory_objective_per_s": ob, "J": J, "nfev": traj().nfev}))
"""


def main() -> int:
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    p = subprocess.run([sys.executable, "-c", BASELINE], capture_output=True, text=True, env=env, timeout=600)
    if p.returncode != 0:
        print(p.stderr[-2000:])
        return 1
    base = json.loads(p.stdout.strip().splitlines()[-1])
    from flapgym.cli.bench import measure

    fast = measure("monarch-hover", repeats=7, seconds=0.5)
    print("monarch-hover, one wingbeat, one core")
    print(f"  plain SciPy solve_ivp + NumPy (uncompiled flapgym physics): {base['trajectory_per_s']:8.1f} trajectories/s, "
          f"{base['trajectory_objective_per_s']:6.2f}/s with the 1001-sample objective (J = {base['J']:.5g}, nfev {base['nfev']})")
    print(f"  flapgym compiled:                                           {fast['trajectory_per_s']:8.1f} trajectories/s, "
          f"{fast['trajectory_objective_per_s']:6.1f}/s with the objective (nfev {fast['rhs_evaluations_per_wingbeat']})")
    print(f"  ratio: {fast['trajectory_per_s'] / base['trajectory_per_s']:.0f}x (trajectory), "
          f"{fast['trajectory_objective_per_s'] / base['trajectory_objective_per_s']:.0f}x (with objective)")
    print(f"  batched (64, objective): {fast['batch_objective_per_s_1thread']:.0f}/s on one thread, "
          f"{fast['batch_objective_per_s_all_cores']:.0f}/s on {fast['threads_all_cores']} threads")
    return 0


if __name__ == "__main__":
    sys.exit(main())
