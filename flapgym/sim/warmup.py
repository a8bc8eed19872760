"""``warmup``: compile every simulator kernel now (``flapgym warmup``: container images, CI caches).

It flies each model once through the simulator's own entries (:class:`flapgym.sim.simulate.Simulator`),
so exactly the compiled versions later calls use are made; the ones the install compiled ahead
of time (:mod:`flapgym.sim._aot`) load from the module instead and take no time. It sits above
the simulator (the first-compile machinery in :mod:`flapgym.sim._compile` sits below it).
"""

from __future__ import annotations

import sys
import time

import numpy as np

from flapgym.physics import layout as L
from flapgym.sim.simulate import Simulator

__all__ = ["warmup", "GROUPS"]

#: the kernel groups, in the order warmup compiles them (``variational-plain``: the variational
#: equation without saltation, which only shows what the saltation is worth)
GROUPS = ("prescribed", "batch", "variational", "variational-plain", "passive", "free", "free-passive")


def warmup(models: tuple[str, ...] = GROUPS, *,
           verbose: bool = True) -> dict[str, float]:
    """Compile every kernel (loading them from the cache where they are already there),
    through the simulator entry (:class:`flapgym.sim.simulate.Simulator`) and, for the
    envs' batched step, the batched driver, so that exactly the compiled versions later
    calls use are made. Returns the CPU seconds each group took in this process (near 0
    for a warm cache)."""
    from flapgym.model.gait import load_gait

    g = load_gait("monarch-hover")
    sim = Simulator("monarch")
    kin = g.kin()
    T = 1.0 / g.f
    y0 = np.array([0.0, 0.0, 0.0, *g.v0])
    took: dict[str, float] = {}
    for name in models:
        t0 = time.process_time()
        if name == "prescribed":
            sim.run(kin, y0, n_samples=5)
            sim.flow(kin, y0, 0.0, T)  # from any phase (central-difference monodromy)
        elif name == "batch":
            sim.run(np.tile(kin, (2, 1)), np.tile(y0, (2, 1)), n_samples=5)  # the batched path (envs too)
        elif name in ("variational", "variational-plain"):
            sim.flow(kin, np.concatenate([y0, np.eye(6).ravel()]), 0.0, T, model=name)
        elif name == "passive":
            pk = kin.copy()
            pk[L.K_SPRING_K] = 1e-4
            sim.run(pk, np.r_[y0, 0.0, 0.0], n_samples=5, model="passive")
        elif name == "free":
            from flapgym.sim.free import initial_free_state

            yf = initial_free_state(kin, v0=g.v0)
            sim.run(kin, yf, n_samples=5, model="free")
            sim.run(np.tile(kin, (2, 1)), np.tile(yf, (2, 1)), n_samples=5, model="free")
        elif name == "free-passive":
            from flapgym.sim.free import initial_free_state

            pk = kin.copy()
            pk[L.K_SPRING_K] = 1e-4
            yp = initial_free_state(pk, v0=g.v0, passive=True)
            sim.run(pk, yp, n_samples=5, model="free-passive")
            sim.flow(pk, yp, 0.0, T, model="free-passive")  # its Floquet and orbits (central differences)
        else:
            raise ValueError(f"unknown kernel group {name!r}")
        took[name] = time.process_time() - t0
        if verbose:
            print(f"  {name:12s} {took[name]:7.1f} s CPU", file=sys.stderr, flush=True)
    return took
