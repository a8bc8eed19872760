"""Floquet multipliers of the reconstructed live-monarch flight (paper section 4.5, eq 31).

The live flight is not a periodic orbit, but its velocity settles within a few
wingbeats; the paper takes the wingbeat after 4T as the reference and reports the
multipliers of its monodromy (0.2117, 0.1421, 0.2991). Every Fourier series of
:class:`~flapgym.experiment.kinematics.ExperimentalKinematics` repeats each wingbeat, so
the wingbeat that starts at 4T is exactly the first wingbeat flown from v(4T): the
monodromy "after 4T" is the one-wingbeat monodromy at ``v0 = v(4T)``, which any Floquet
evaluator for a gait can compute.

- :func:`live_multipliers` asks the Floquet evaluator of :mod:`flapgym.stability` (issue 4)
  for the velocity-block multipliers; if that package is not available it raises
  :class:`StabilityUnavailable` with a message saying so.
- :func:`fd_velocity_monodromy` is the finite-difference cross-check: central
  differences of v(T) with respect to v(0) through :func:`flapgym.simulate` at a tight
  tolerance (rel 1e-12, step 1e-5 m/s; the monarch's right-hand side jumps where
  the lift direction flips, so loose tolerances or tiny steps are not sound).

The position block of the monodromy is trivially [[I, B], [0, A]], so only the
3x3 velocity block A is computed; its three eigenvalues are the non-trivial multipliers.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from flapgym import paper
from flapgym.experiment.kinematics import ExperimentalKinematics

__all__ = [
    "StabilityUnavailable",
    "LiveMultipliers",
    "reference_velocity",
    "fd_velocity_monodromy",
    "velocity_multipliers",
    "live_multipliers",
    "fd_live_multipliers",
    "PAPER_MULTIPLIERS",
    "START_PERIODS",
    "FD_RTOL",
    "FD_STEP",
]

#: Paper eq 31: the non-trivial multipliers (longitudinal pair, then lateral).
PAPER_MULTIPLIERS = paper.LIVE_MULTIPLIERS
#: The reference wingbeat starts after this many wingbeats.
START_PERIODS = 4
FD_RTOL = 1e-12
FD_STEP = 1e-5  # m/s


class StabilityUnavailable(RuntimeError):
    """The Floquet evaluator (:mod:`flapgym.stability`) cannot be used."""


@dataclass(frozen=True, eq=False)
class LiveMultipliers:
    """Multipliers of the velocity block over the wingbeat [kT, (k+1)T].

    ``multipliers`` (3,) complex, ordered longitudinal pair (larger modulus first) then
    lateral; ``monodromy`` the 3x3 velocity block when known; ``v_start`` = v(kT) (m/s);
    ``method`` and ``message`` say how they were computed.
    """

    multipliers: np.ndarray
    v_start: np.ndarray
    start_periods: int
    method: str
    message: str = ""
    monodromy: np.ndarray | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def as_pairs(self) -> list[list[float]]:
        """[[re, im], ...] (the JSON form)."""
        return [[float(z.real), float(z.imag)] for z in self.multipliers]

    def to_dict(self) -> dict[str, Any]:
        d = {
            "multipliers": self.as_pairs(),
            "v_start": self.v_start.tolist(),
            "start_periods": self.start_periods,
            "method": self.method,
            "message": self.message,
        }
        if self.monodromy is not None:
            d["monodromy_velocity_block"] = self.monodromy.tolist()
        d.update(self.extra)
        return d


def _tight(rtol: float = FD_RTOL):
    from flapgym.sim.simulate import ModelOptions

    return ModelOptions().tight(rtol)


def _v_end(kin: ExperimentalKinematics, insect: Any, v0: np.ndarray, periods: int, options: Any) -> np.ndarray:
    from flapgym.sim.simulate import simulate

    r = simulate(insect, kin, periods=periods, n_samples=3, v0=v0, options=options, outputs=False, check_bounds=False)
    return r.v_T


def reference_velocity(
    kin: ExperimentalKinematics, insect: Any = "monarch", start_periods: int = START_PERIODS, options: Any = None
) -> np.ndarray:
    """v(kT) of the flight started from ``kin.v0`` (m/s)."""
    if start_periods == 0:
        return np.asarray(kin.v0, dtype=float)
    return _v_end(kin, insect, np.asarray(kin.v0, dtype=float), start_periods, options or _tight())


def fd_velocity_monodromy(
    kin: ExperimentalKinematics,
    v_start: np.ndarray,
    insect: Any = "monarch",
    step: float = FD_STEP,
    options: Any = None,
) -> np.ndarray:
    """d v(T) / d v(0) at v(0) = ``v_start`` by central differences (3x3)."""
    opts = options or _tight()
    v_start = np.asarray(v_start, dtype=float)
    A = np.empty((3, 3))
    for j in range(3):
        dv = np.zeros(3)
        dv[j] = step
        A[:, j] = (_v_end(kin, insect, v_start + dv, 1, opts) - _v_end(kin, insect, v_start - dv, 1, opts)) / (2 * step)
    return A


def velocity_multipliers(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of a velocity block, ordered: the x-z (longitudinal) pair by decreasing modulus, then lateral.

    With symmetric kinematics the block decouples (y from x, z); the lateral multiplier
    is the eigenvalue whose eigenvector is most along y.
    """
    w, V = np.linalg.eig(A)
    lat = int(np.argmax(np.abs(V[1, :])))
    lon = [i for i in range(3) if i != lat]
    lon.sort(key=lambda i: -abs(w[i]))
    return np.array([w[lon[0]], w[lon[1]], w[lat]], dtype=complex)


def fd_live_multipliers(
    kin: ExperimentalKinematics,
    insect: Any = "monarch",
    start_periods: int = START_PERIODS,
    step: float = FD_STEP,
    rtol: float = FD_RTOL,
) -> LiveMultipliers:
    """Finite-difference multipliers of the wingbeat after ``start_periods`` T (the cross-check)."""
    opts = _tight(rtol)
    v4 = reference_velocity(kin, insect, start_periods, opts)
    A = fd_velocity_monodromy(kin, v4, insect, step, opts)
    return LiveMultipliers(
        multipliers=velocity_multipliers(A),
        v_start=v4,
        start_periods=start_periods,
        method="finite differences",
        message=f"central differences of v(T) w.r.t. v(0) = v({start_periods}T), step {step:g} m/s, rtol {rtol:g}",
        monodromy=A,
    )


def _stability_call(kin_at_start: ExperimentalKinematics, insect: Any) -> tuple[np.ndarray, np.ndarray | None, str]:
    """The one call into :mod:`flapgym.stability`: velocity multipliers of one wingbeat from kin_at_start.v0.

    Expects ``flapgym.stability.floquet(insect, kinematics, find_orbit=False)`` returning a
    result whose ``to_dict()`` holds ``velocity_multipliers`` ([[re, im]] x 3, issue 4's JSON).
    """
    import importlib

    try:
        stability = importlib.import_module("flapgym.stability")
    except ImportError as e:  # pragma: no cover - depends on the tree
        raise StabilityUnavailable(
            f"flapgym.stability is not importable ({e}); the Floquet evaluator (issue 4) is needed for the "
            "variational multipliers"
        ) from None
    fn = getattr(stability, "floquet", None)
    if fn is None:
        raise StabilityUnavailable(
            "flapgym.stability has no floquet(insect, kinematics) entry point yet (issue 4); "
            "the variational multipliers cannot be computed"
        )
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")  # the live flight is only nearly periodic: the evaluator may warn
        try:
            res = fn(insect, kin_at_start, find_orbit=False)
            d = res.to_dict() if hasattr(res, "to_dict") else dict(res)
            vm_pairs = d.get("velocity_multipliers")
        except (TypeError, AttributeError, KeyError) as e:
            raise StabilityUnavailable(
                f"flapgym.stability.floquet does not have the interface expected here "
                f"(floquet(insect, kinematics, find_orbit=False).to_dict()['velocity_multipliers']): {e}"
            ) from None
    if vm_pairs is None:
        raise StabilityUnavailable(f"flapgym.stability.floquet gave no velocity multipliers: {d.get('message', '')}")
    vm = np.array([complex(a, b) for a, b in vm_pairs])
    if caught:
        d.setdefault("warnings", [str(w.message) for w in caught])
    M = d.get("monodromy")
    A = None
    if M is not None:
        M = np.asarray(M, dtype=float)
        A = M[3:6, 3:6] if M.shape == (6, 6) else None
    if A is not None:
        vm = velocity_multipliers(A)
    return vm, A, str(d.get("method", "variational"))


def live_multipliers(
    kin: ExperimentalKinematics, insect: Any = "monarch", start_periods: int = START_PERIODS
) -> LiveMultipliers:
    """Multipliers of the wingbeat after ``start_periods`` T from :mod:`flapgym.stability`.

    Raises :class:`StabilityUnavailable` (with the reason) when the evaluator is missing;
    :func:`fd_live_multipliers` is the finite-difference alternative.
    """
    v4 = reference_velocity(kin, insect, start_periods)
    vm, A, method = _stability_call(kin.replace(v0=tuple(v4)), insect)
    return LiveMultipliers(
        multipliers=vm, v_start=v4, start_periods=start_periods, method=f"flapgym.stability ({method})",
        message=f"one-wingbeat monodromy from v({start_periods}T)", monodromy=A,
    )
