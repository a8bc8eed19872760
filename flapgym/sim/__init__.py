"""The simulator: :class:`Simulator` (``run`` is the one entry), :class:`ModelOptions`,
:class:`RunResult`, and the convenience wrappers :func:`simulate` / :func:`simulate_batch`.

:mod:`flapgym.sim.shooting` is the damped-Newton periodic-orbit shooting used by the
optimizer and the Floquet module. Everything else in this package (the compiled driver,
the integrator, tolerances, the objective's weights and the driver's result layout) is
private to it.

Inside, imports point one way (tests/test_layers.py, ``SIM_ORDER``): ``limits``; ``_aot`` (the
ahead-of-time module's loader, a leaf); ``_compile`` (the first-compile notice); ``models``,
``integrate``, ``core`` (the compiled model hooks, integrator and driver); ``simulate`` (the
API); ``shooting``, ``analysis``; ``warmup``; and ``_aot_build`` (the install's compile) on top.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

_PUBLIC = ("Simulator", "ModelOptions", "RunResult", "WingbeatResult", "BatchResult", "simulate",
           "simulate_batch", "objective_J", "objective_terms", "MODELS", "REFERENCE_SAMPLES", "STATUS_MESSAGES")
__all__ = list(_PUBLIC)


def __getattr__(name: str) -> Any:  # lazy: importing flapgym.sim does not load numba
    if name in _PUBLIC:
        return getattr(import_module("flapgym.sim.simulate"), name)
    raise AttributeError(f"module 'flapgym.sim' has no attribute {name!r}")
