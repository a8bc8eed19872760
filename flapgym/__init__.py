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


# Gymnasium >= 1.0 loads no entry-point plugins, so `gymnasium.make("flapgym:flapgym/...")`
# and rl-zoo3's `--gym-packages flapgym` rely on this import registering the ids. Do it only
# when Gymnasium is already loaded, so that a plain `import flapgym` stays cheap.
import sys as _sys


class _RegisterEnvsAfterGymnasium:
    """Meta-path hook: when gymnasium is imported after flapgym, register the env ids as soon
    as gymnasium has finished loading (then remove itself)."""

    def find_spec(self, name, path=None, target=None):
        if name != "gymnasium":
            return None
        _sys.meta_path.remove(self)
        from importlib.util import find_spec

        spec = find_spec(name)
        if spec is None or spec.loader is None:
            return spec
        loader = spec.loader

        class _Loader:
            def create_module(self, s):
                return loader.create_module(s)

            def exec_module(self, module):
                loader.exec_module(module)
                import flapgym.envs  # noqa: F401  (registers the flapgym/... ids)

        spec.loader = _Loader()
        return spec


if "gymnasium" in _sys.modules:
    import flapgym.envs  # noqa: E402,F401  (registers the flapgym/... ids)
else:
    _sys.meta_path.insert(0, _RegisterEnvsAfterGymnasium())
