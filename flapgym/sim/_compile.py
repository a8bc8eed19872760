"""First-use compilation: the one-line notice, the cache location, and ``warmup``.

The simulator's kernels are compiled by numba on first use and cached on disk
(``NUMBA_CACHE_DIR`` if set, else ``__pycache__`` folders beside flapgym's sources). With
an empty cache the first simulation compiles for a while; :func:`_compile_notice`
makes that visible: the first compilation of a flapgym kernel that takes more than five
seconds of CPU prints one line to stderr saying so and how long it usually takes. :func:`warmup`
compiles every kernel (``flapgym warmup``: for container images and CI caches). The
prescribed model's entries are compiled at install instead (:mod:`flapgym.sim._aot`).
"""

from __future__ import annotations

import gc
import os
import sys
import threading
import time
from pathlib import Path

import numpy as np
from numba.core import event

from flapgym.physics.kernel_io import kernel_input, read_only  # noqa: F401  (re-exported)

__all__ = ["read_only", "kernel_input", "cache_dir", "warmup", "TYPICAL_COMPILE_CPU_S"]

#: CPU seconds a cold compile of the prescribed-model kernels usually takes (one core,
#: ``benchmarks/bench_coldstart.py``), the low and high end of the machines measured; quoted
#: by the notice.
TYPICAL_COMPILE_CPU_S = (30, 60)  # env first step 27-31 s on one 2-core machine (2026-12-16), 43-57 s on an AMD Zen 4 one (2026-12-20)

_state = {"listener": None, "shown": False, "depth": 0, "gc": None, "timer": None}


def cache_dir() -> str:
    """Where numba keeps flapgym's compiled kernels."""
    d = os.environ.get("NUMBA_CACHE_DIR")
    if d:
        return str(Path(d).resolve())
    return str(Path(__file__).resolve().parent.parent) + os.sep + "**" + os.sep + "__pycache__"


#: Python's cyclic garbage collector runs every 700 net allocations by default; numba's
#: compiler allocates millions of short-lived objects, and with that threshold the
#: collector took about 12 % of a cold compile's CPU (perf, 2026-12-16). While a flapgym
#: kernel compiles, generation 0 is collected every this many allocations instead (memory
#: is still reclaimed: the peak grew from about 440 to 490 MB, where disabling the
#: collector doubled it).
COMPILE_GC_THRESHOLD0 = 200_000


#: a compile that has taken this many seconds of the process's CPU prints the notice (the
#: helpers that compile next to the ahead-of-time kernels, e.g. the kinematics a task
#: evaluates from Python, take 1-2.5 s with numba's own first-compile set-up, and stay
#: silent; a model compiled just in time takes 30-60 s); CPU, not wall time, so that a
#: loaded machine does not make a short compile look long
NOTICE_AFTER_S = 5.0


def _arm_notice(cpu0: float, wait: float) -> None:
    timer = threading.Timer(wait, _check_notice, args=(cpu0,))
    timer.daemon = True
    timer.start()
    _state["timer"] = timer


def _check_notice(cpu0: float) -> None:
    if _state["shown"] or _state["depth"] == 0:
        return
    left = NOTICE_AFTER_S - (time.process_time() - cpu0)
    if left > 0:
        _arm_notice(cpu0, max(left, 0.1))
    else:
        _show_notice()


def _show_notice() -> None:
    if _state["shown"]:
        return
    _state["shown"] = True
    from flapgym.sim import _aot

    aot = _aot.status()
    why = "" if aot.startswith("in use") else f"; ahead-of-time kernels: {aot}"
    print(f"flapgym: compiling the simulator's kernels (first use with an empty compile cache; "
          f"usually {TYPICAL_COMPILE_CPU_S[0]}-{TYPICAL_COMPILE_CPU_S[1]} s of CPU, once; cached in {cache_dir()}; "
          f"`flapgym warmup` does this ahead of time{why})", file=sys.stderr, flush=True)


class _Notice(event.Listener):
    """Prints the first-compile line (once a flapgym compile has taken
    :data:`NOTICE_AFTER_S` of CPU) and, for the outermost flapgym compile, raises the collector's
    generation-0 threshold (restored when that compile ends)."""

    def on_start(self, ev):
        disp = ev.data.get("dispatcher")
        mod = getattr(getattr(disp, "py_func", None), "__module__", "") or ""
        if _state["depth"] == 0 and not mod.startswith("flapgym."):
            return
        _state["depth"] += 1
        if _state["depth"] == 1:
            _state["gc"] = gc.get_threshold()
            gc.set_threshold(max(COMPILE_GC_THRESHOLD0, _state["gc"][0]), *_state["gc"][1:])
            if not _state["shown"]:
                _arm_notice(time.process_time(), NOTICE_AFTER_S)

    def on_end(self, ev):
        if _state["depth"] == 0:
            return
        _state["depth"] -= 1
        if _state["depth"] == 0:
            if _state["gc"] is not None:
                gc.set_threshold(*_state["gc"])
                _state["gc"] = None
            if _state["timer"] is not None:
                _state["timer"].cancel()
                _state["timer"] = None


def _compile_notice() -> None:
    """Print one line to stderr when a flapgym kernel's compile takes more than
    :data:`NOTICE_AFTER_S` of CPU (once per process).

    Idempotent; :mod:`flapgym.sim.core` calls it on import, so every simulation entry
    has it."""
    if _state["listener"] is None:
        _state["listener"] = _Notice()
        event.register("numba:compile", _state["listener"])


def warmup(models: tuple[str, ...] = ("prescribed", "batch", "variational", "passive", "free"), *,
           verbose: bool = True) -> dict[str, float]:
    """Compile every kernel (loading them from the cache where they are already there),
    through the simulator entry (:class:`flapgym.sim.simulate.Simulator`) and, for the
    envs' batched step, the batched driver, so that exactly the compiled versions later
    calls use are made. Returns the CPU seconds each group took in this process (near 0
    for a warm cache)."""
    import flapgym
    from flapgym.physics import layout as L
    from flapgym.sim.simulate import Simulator

    g = flapgym.load_gait("monarch-hover")
    sim = Simulator("monarch")
    kin = g.kin()
    T = 1.0 / g.f
    y0 = np.array([0.0, 0.0, 0.0, *g.v0])
    took: dict[str, float] = {}
    for name in models:
        t0 = time.process_time()
        if name == "prescribed":
            sim.run(kin, y0, n_samples=5)
        elif name == "batch":
            sim.run(np.tile(kin, (2, 1)), np.tile(y0, (2, 1)), n_samples=5)  # the batched path (envs too)
        elif name == "variational":
            z0 = np.concatenate([y0, np.eye(6).ravel()])
            for model in ("variational", "variational-plain"):
                sim.flow(kin, z0, 0.0, T, model=model)
        elif name == "passive":
            pk = kin.copy()
            pk[L.K_SPRING_K] = 1e-4
            sim.run(pk, np.r_[y0, 0.0, 0.0], n_samples=5, model="passive")
        elif name == "free":
            from flapgym.sim.free import initial_free_state

            yf = initial_free_state(kin, v0=g.v0)
            sim.run(kin, yf, n_samples=5, model="free")
            sim.run(np.tile(kin, (2, 1)), np.tile(yf, (2, 1)), n_samples=5, model="free")
        else:
            raise ValueError(f"unknown kernel group {name!r}")
        took[name] = time.process_time() - t0
        if verbose:
            print(f"  {name:12s} {took[name]:7.1f} s CPU", file=sys.stderr, flush=True)
    return took
