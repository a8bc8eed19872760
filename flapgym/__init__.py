"""flapgym: flapping-wing insect flight dynamics (monarch butterfly with abdomen
undulation) as a fast simulator and Gymnasium environments.

Importing flapgym is cheap: the compiled simulator loads on first use, and torch is
never imported.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

__version__ = "0.1.0"

_LAZY = {
    "Insect": "flapgym.model.insect",
    "AeroModel": "flapgym.model.insect",
    "load_insect": "flapgym.model.insect",
    "insect_names": "flapgym.model.insect",
    "Gait": "flapgym.model.gait",
    "load_gait": "flapgym.model.gait",
    "gait_names": "flapgym.model.gait",
    "ModelOptions": "flapgym.sim.simulate",
    "WingbeatResult": "flapgym.sim.simulate",
    "simulate": "flapgym.sim.simulate",
    "simulate_batch": "flapgym.sim.simulate",
    "Simulator": "flapgym.sim.simulate",
    "RunResult": "flapgym.sim.simulate",
    "TaskSpec": "flapgym.model.task",
    "load_task_spec": "flapgym.model.task",
    "floquet": "flapgym.stability",
    "find_orbit": "flapgym.stability",
    "optimize": "flapgym.baselines",
    "ExperimentalKinematics": "flapgym.experiment.kinematics",
    "simulate_passive": "flapgym.passive",
    "SpringDamperLaw": "flapgym.passive",
    "reproduce": "flapgym.report.reproduce",
    "FlapgymValueError": "flapgym.errors",
    "SimulationError": "flapgym.errors",
}

__all__ = sorted(_LAZY) + ["__version__"]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'flapgym' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__


# Gymnasium >= 1.0 loads no entry-point plugins: `_flapgym_hook` registers the flapgym/... ids
# when gymnasium is (or already was) imported, without importing gymnasium itself, so that a
# plain `import flapgym` stays cheap. An installed flapgym also runs it at interpreter start
# (flapgym-gymnasium.pth), which is what fresh worker processes rely on.
try:
    import _flapgym_hook
except ImportError:  # flapgym/ copied somewhere without its top-level hook module
    import sys as _sys

    if "gymnasium" in _sys.modules:
        import flapgym.envs  # noqa: F401  (registers the flapgym/... ids)
else:
    _flapgym_hook.install()
