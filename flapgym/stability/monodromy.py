"""Monodromy matrix of one wingbeat: variational equation with saltation, or finite differences.

The state is the 6-vector (shifted position, velocity) of paper section 4.1. The shift
``x~ = x - (t/T) x_f`` is a constant offset per time and does not change variations,
so the monodromy of (x~, xdot) equals that of (x, xdot).

- ``method="variational"``: integrates ``MODEL_VARIATIONAL`` (6 + 36 states) through the
  one integrator, :func:`flapgym.sim.integrate.dp5`, from Psi(t0) = I. The right-hand
  side of the monarch model jumps where a station's lift flips direction; the
  integrator locates each switch and applies its saltation to Psi (see
  :func:`flapgym.sim.models.saltation_terms`), without which the multipliers are off
  by several percent.
- ``method="fd"``: central differences of the 6-state flow (``MODEL_PRESCRIBED``)
  through the same integrator, at rel 1e-12 with steps of 1e-5 m and m/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flapgym.physics import layout as L
from flapgym.sim.simulate import STATUS_MESSAGES, Simulator

__all__ = ["MonodromyRun", "variational_monodromy", "fd_monodromy", "flow", "FD_RTOL", "FD_STEP", "METHODS"]

FD_RTOL = 1e-12
FD_STEP = 1e-5
METHODS = ("variational", "fd")


@dataclass(frozen=True, eq=False)
class MonodromyRun:
    """One wingbeat [t0, t0 + T] with its monodromy.

    ``M`` (6, 6) monodromy; ``y0``/``y_T`` (6,) start and end states; ``t`` (m,) sample
    times and ``Psi`` (m, 6, 6) the fundamental matrix there (Psi(t0) = I), ``y`` (m, 6)
    the orbit; ``status`` per :data:`flapgym.sim.integrate.STATUS_MESSAGES`; ``nfev``.
    """

    M: np.ndarray
    y0: np.ndarray
    y_T: np.ndarray
    t: np.ndarray
    Psi: np.ndarray
    y: np.ndarray
    status: int
    message: str
    nfev: int
    method: str


def _grid(t0: float, T: float, n_samples: int) -> np.ndarray:
    n = max(int(n_samples), 2)
    t = t0 + T * np.linspace(0.0, 1.0, n)
    t[-1] = t0 + T
    return t


def flow(sim: Simulator, kin: np.ndarray, t0: float, T: float, y0: np.ndarray, model: str = "prescribed",
         t_eval: np.ndarray | None = None):
    """Integrate ``model`` over [t0, t0 + T] from y0; returns (status, y_end, y_eval, nfev)."""
    return sim.flow(kin, y0, t0, T, model=model, t_eval=t_eval)


def variational_monodromy(sim: Simulator, kin: np.ndarray, y0: np.ndarray, t0: float = 0.0, n_samples: int = 0,
                          saltation: bool = True) -> MonodromyRun:
    """Monodromy of the wingbeat from (t0, y0) by the variational equation at ``sim``'s
    tolerance (with saltation; ``saltation=False`` gives the plain variational equation,
    which misses the jumps)."""
    T = 1.0 / kin[L.K_F]
    z0 = np.concatenate([np.asarray(y0, dtype=float), np.eye(6).ravel()])
    te = _grid(t0, T, n_samples) if n_samples else None
    model = "variational" if saltation else "variational-plain"
    status, z, ze, nfev = flow(sim, kin, t0, T, z0, model, te)
    M = z[6:].reshape(6, 6)
    if te is None:
        te = np.array([t0, t0 + T])
        ze = np.vstack([z0, z])
    return MonodromyRun(M=M, y0=z0[:6].copy(), y_T=z[:6].copy(), t=te, Psi=ze[:, 6:].reshape(-1, 6, 6),
                        y=ze[:, :6].copy(), status=status, message=STATUS_MESSAGES[status], nfev=nfev,
                        method="variational" if saltation else "variational-plain")


def fd_monodromy(sim: Simulator, kin: np.ndarray, y0: np.ndarray, t0: float = 0.0, n_samples: int = 0,
                 step: float = FD_STEP, rtol: float = FD_RTOL) -> MonodromyRun:
    """Monodromy by central differences of the 6-state flow at ``rtol`` (applied to
    ``sim``'s model options as given) with ``step`` (m, m/s)."""
    fsim = Simulator(sim.insect, sim.base_options, rtol=rtol)
    T = 1.0 / kin[L.K_F]
    y0 = np.asarray(y0, dtype=float)
    te = _grid(t0, T, n_samples) if n_samples else np.array([t0, t0 + T])
    status, y_T, ye, nfev = flow(fsim, kin, t0, T, y0, "prescribed", te)
    Psi = np.empty((te.shape[0], 6, 6))
    worst = status
    for j in range(6):
        d = np.zeros(6)
        d[j] = step
        sp, _, yp, n1 = flow(fsim, kin, t0, T, y0 + d, "prescribed", te)
        sm, _, ym, n2 = flow(fsim, kin, t0, T, y0 - d, "prescribed", te)
        nfev += n1 + n2
        worst = min(worst, sp, sm)
        Psi[:, :, j] = (yp - ym) / (2.0 * step)
    return MonodromyRun(M=Psi[-1].copy(), y0=y0.copy(), y_T=y_T, t=te, Psi=Psi, y=ye, status=int(worst),
                        message=STATUS_MESSAGES[int(worst)], nfev=nfev, method="fd")
