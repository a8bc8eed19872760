"""Live-monarch reconstruction from motion capture (paper sections 2.4 and 4.5).

- :mod:`flapgym.experiment.mocap`: load a marker CSV (schema in ``docs/experiment.md``).
- :mod:`flapgym.experiment.reconstruct`: markers -> NED frame, body/abdomen/wing attitudes,
  stroke plane, Euler angles, flapping frequency, Fourier fits.
- :mod:`flapgym.experiment.kinematics`: :class:`ExperimentalKinematics`, Fourier-series
  kinematics that :func:`flapgym.simulate` flies like a gait.
- :mod:`flapgym.experiment.compare`: model vs measured flight (Fig 5).
- :mod:`flapgym.experiment.floquet`: multipliers of the wingbeat after 4T (eq 31), through
  :mod:`flapgym.stability`, with a finite-difference cross-check.
- :mod:`flapgym.experiment.plots`: Fig 4 and Fig 5 (matplotlib, optional).
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

_LAZY = {
    "FourierSeries": "flapgym.experiment.kinematics",
    "ExperimentalKinematics": "flapgym.experiment.kinematics",
    "MocapRecord": "flapgym.experiment.mocap",
    "load_mocap": "flapgym.experiment.mocap",
    "default_data_path": "flapgym.experiment.mocap",
    "Reconstruction": "flapgym.experiment.reconstruct",
    "reconstruct": "flapgym.experiment.reconstruct",
}

__all__ = sorted(_LAZY)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'flapgym.experiment' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
