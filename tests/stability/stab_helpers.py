"""Shared helpers for the Floquet evaluator tests (issue 4).

A plain module (not a conftest.py) so that it does not shadow ``tests/conftest.py`` as
the module ``conftest`` when the whole suite is collected."""

from __future__ import annotations

import warnings

import numpy as np

from flapgym.model.gait import PHI_MAX, PSI_MAX, Gait, bounds
from flapgym.stability import floquet

MONARCH_F_N = 10.2247


def random_gait(rng: np.random.Generator, f_n: float = MONARCH_F_N) -> Gait:
    """A random gait inside the Table 1 bounds and the two nonlinear constraints.

    phi_K and theta_C stay away from their open ends (SPEC 2), psi_N = 2 as in the paper.
    """
    d = {}
    for k, (lo, hi) in bounds(f_n).items():
        if k == "phi_K":
            lo, hi = 0.05, 0.95
        if k == "theta_C":
            lo = 0.1
        d[k] = float(rng.uniform(lo, hi))
    d["phi_m"] = min(d["phi_m"], PHI_MAX - abs(d["phi_0"]))
    d["psi_m"] = min(d["psi_m"], PSI_MAX - abs(d["psi_0"]))
    d["psi_N"] = 2
    v0 = rng.uniform(-0.5, 0.5, 3) * np.array([1.0, 0.0, 1.0])
    return Gait(**d, v0=tuple(v0.tolist()), name="random")


_CACHE: dict = {}


def evaluate(insect, gait, **kw):
    """floquet() with RuntimeWarnings silenced, cached per arguments (the tests share evaluations)."""
    key = (insect, gait if isinstance(gait, str) else id(gait), tuple(sorted((k, str(v)) for k, v in kw.items())))
    if key not in _CACHE:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            _CACHE[key] = floquet(insect, gait, n_samples=kw.pop("n_samples", 0), **kw)
    return _CACHE[key]
