"""Model vs measured flight (paper Fig 5): simulate the reconstructed kinematics and compare.

The simulation goes through :func:`flapgym.sim.simulate.simulate` (the one integrator);
the model starts at x = 0 with the given v0 and is compared with the measured body
displacement ``x(t) - x(0)`` and velocity over the window both cover.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from flapgym.experiment.kinematics import ExperimentalKinematics
from flapgym.experiment.reconstruct import Reconstruction

__all__ = ["FlightComparison", "compare_flight", "speed_summary", "DEFAULT_PERIODS"]

#: Wingbeats simulated, as in the paper.
DEFAULT_PERIODS = 5


@dataclass(frozen=True, eq=False)
class FlightComparison:
    """Simulated and measured body motion on the measured frames ``t`` (s) inside the common window.

    ``x_model``/``v_model`` (m, m/s, NED) interpolated from the simulation's dense grid
    (``t_model``, ``x_full``, ``v_full``); ``x_measured`` the measured displacement from
    the first frame, ``v_measured`` central differences. ``mean_velocity_*`` are the net
    displacement over the window divided by its length ``window`` (s). ``rms_*`` are per
    component root-mean-square differences model - measured.
    """

    name: str
    t: np.ndarray
    x_model: np.ndarray
    v_model: np.ndarray
    x_measured: np.ndarray
    v_measured: np.ndarray
    t_model: np.ndarray
    x_full: np.ndarray
    v_full: np.ndarray
    window: float
    mean_velocity_model: np.ndarray
    mean_velocity_measured: np.ndarray
    rms_position: np.ndarray
    rms_velocity: np.ndarray
    kinematics: ExperimentalKinematics

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "window_s": self.window,
            "mean_velocity_model": self.mean_velocity_model.tolist(),
            "mean_velocity_measured": self.mean_velocity_measured.tolist(),
            "displacement_model": (self.mean_velocity_model * self.window).tolist(),
            "displacement_measured": (self.mean_velocity_measured * self.window).tolist(),
            "rms_position_m": self.rms_position.tolist(),
            "rms_velocity_mps": self.rms_velocity.tolist(),
            "v0": list(self.kinematics.v0),
        }


def compare_flight(
    rec: Reconstruction,
    kinematics: ExperimentalKinematics,
    *,
    insect: Any = "monarch",
    periods: int = DEFAULT_PERIODS,
    n_samples: int = 201,
    options: Any = None,
    name: str = "",
) -> FlightComparison:
    """Simulate ``periods`` wingbeats of ``kinematics`` and compare with the measured flight ``rec``."""
    from flapgym.sim.simulate import ModelOptions, simulate

    opts = ModelOptions() if options is None else options
    res = simulate(insect, kinematics, periods=periods, n_samples=n_samples, options=opts,
                   outputs=False, check_bounds=False)
    t_end = min(float(res.t[-1]), float(rec.t[-1]))
    sel = rec.t <= t_end + 1e-12
    t = rec.t[sel]
    xm = np.column_stack([np.interp(t, res.t, res.x[:, i]) for i in range(3)])
    vm = np.column_stack([np.interp(t, res.t, res.v[:, i]) for i in range(3)])
    xe = rec.x[sel] - rec.x[0]
    ve = rec.v[sel]
    x_model_end = np.array([np.interp(t_end, res.t, res.x[:, i]) for i in range(3)])
    return FlightComparison(
        name=name or kinematics.name,
        t=t,
        x_model=xm,
        v_model=vm,
        x_measured=xe,
        v_measured=ve,
        t_model=res.t,
        x_full=res.x,
        v_full=res.v,
        window=t_end,
        mean_velocity_model=x_model_end / t_end,
        mean_velocity_measured=rec.mean_velocity(t_end),
        rms_position=np.sqrt(np.mean((xm - xe) ** 2, axis=0)),
        rms_velocity=np.sqrt(np.mean((vm - ve) ** 2, axis=0)),
        kinematics=kinematics,
    )


def speed_summary(c: FlightComparison) -> dict[str, float]:
    """Forward speed and climb rate (m/s, climb = -z velocity) of model and measurement."""
    return {
        "forward_model": float(math.hypot(c.mean_velocity_model[0], c.mean_velocity_model[1])),
        "forward_measured": float(math.hypot(c.mean_velocity_measured[0], c.mean_velocity_measured[1])),
        "climb_model": float(-c.mean_velocity_model[2]),
        "climb_measured": float(-c.mean_velocity_measured[2]),
    }
