"""Floquet stability of flapping-flight wingbeats (paper section 4).

>>> from flapgym.stability import floquet
>>> r = floquet("monarch", "monarch-hover", find_orbit=True)
>>> r.stable
True

- :func:`floquet`: multipliers, exponents, eigenvectors, mode labels, characteristic
  solutions and periodic parts of one wingbeat (variational equation with saltation,
  or finite differences), with a stable/unstable verdict.
- :func:`find_orbit`: periodic orbit v(T) = v(0) by Newton shooting.
- :func:`compare_insects`: the paper's Fig 14 comparison over the four insects.
"""

from flapgym.stability.floquet import (
    EVAL_RTOL, ORBIT_RTOL, PERIODIC_TOL, FloquetResult, OrbitResult, analyse_monodromy, find_orbit, floquet,
)
from flapgym.stability.compare import compare_insects, PAPER_EXPONENTS
from flapgym.stability.monodromy import MonodromyRun, fd_monodromy, variational_monodromy

__all__ = [
    "floquet", "find_orbit", "analyse_monodromy", "compare_insects", "FloquetResult", "OrbitResult",
    "EVAL_RTOL", "ORBIT_RTOL", "PERIODIC_TOL", "PAPER_EXPONENTS", "MonodromyRun", "variational_monodromy",
    "fd_monodromy",
]
