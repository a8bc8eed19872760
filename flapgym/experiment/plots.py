"""Figures of the live-monarch reconstruction: paper Fig 4 (angles) and Fig 5 (model vs experiment).

matplotlib is optional (``pip install 'flapgym[plot]'``); :func:`require_matplotlib`
raises a clear :class:`~flapgym.errors.FlapgymValueError` when it is missing. Figures are
written to the paths given and nowhere else.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from flapgym.plotting import legend_above, require_matplotlib, save_figure

__all__ = ["require_matplotlib", "plot_fig4", "plot_fig5"]


_LABELS = {
    "phi": r"flapping $\phi$ (deg)",
    "theta": r"pitch $\theta$ (deg)",
    "psi": r"deviation $\psi$ (deg)",
    "theta_B": r"body pitch $\theta_B$ (deg)",
    "theta_A": r"abdomen pitch $\theta_A$ (deg)",
}


def plot_fig4(rec: Any, published: Any, path: str | Path) -> str:
    """Measured (right, left, mean) and fitted wing, body and abdomen angles vs time, with the paper's series."""
    plt = require_matplotlib()
    g = 180.0 / math.pi
    t = rec.t
    tt = np.linspace(t[0], t[-1], 800)
    fig, axes = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    names = ("phi", "theta", "psi", "theta_B", "theta_A")
    for ax, k in zip(axes.ravel(), names):
        if k in rec.right:
            ax.plot(t, rec.right[k] * g, ".", ms=3, color="tab:red", label="right wing")
            ax.plot(t, rec.left[k] * g, ".", ms=3, color="tab:blue", label="left wing")
        ax.plot(t, rec.angles[k] * g, "o", ms=3, mfc="none", color="k", label="measured (wings: mean of right and left)")
        ax.plot(tt, rec.fitted(k, tt) * g, "-", color="tab:green", label="fit (own frequency)")
        ax.plot(tt, getattr(published, k)(tt, published.f) * g, "--", color="tab:orange", lw=1, label="paper's series (published coefficients)")
        ax.set_ylabel(_LABELS[k])
        ax.grid(alpha=0.3)
    # the legend goes in the empty sixth panel, where it covers nothing
    axes[2, 1].legend(*axes[0, 0].get_legend_handles_labels(), loc="lower left", fontsize=8, frameon=False)
    # sharex hides the x tick labels above the bottom row; theta_B's panel has the empty slot below it
    axes[1, 1].tick_params(labelbottom=True)
    ax = axes[2, 1]
    ax.axis("off")
    ax.text(0.02, 0.95, "\n".join([
        f"stroke plane beta = {rec.beta * g:.2f} deg (paper 25.42)",
        f"yaw offset removed = {rec.yaw_offset * g:.2f} deg (paper 7.77)",
        f"flapping f = {rec.f:.3f} Hz (paper 10.2)",
        f"frames {len(t)}, {rec.wingbeats:.2f} wingbeats",
        "paper's theta_B series: the fit with mean -3 deg,",
        "first harmonic x1.3 (docs/experiment.md)",
    ]), va="top", fontsize=9, family="monospace", transform=ax.transAxes)
    for ax in axes[-1, :1]:
        ax.set_xlabel("t (s)")
    axes[1, 1].set_xlabel("t (s)")
    fig.suptitle("Monarch wing, body and abdomen kinematics from motion capture (paper Fig 4)")
    p = str(path)
    save_figure(fig, p, dpi=120)
    return p


def plot_fig5(flights: Mapping[str, Any], path: str | Path) -> str:
    """Model vs measured body position and velocity (x forward, z down, NED), paper Fig 5."""
    plt = require_matplotlib()
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
    ref = next(iter(flights.values()))
    styles = {"published": ("tab:orange", "-"), "fitted": ("tab:green", "-"), "fitted_raw": ("tab:green", ":")}
    for i, comp in enumerate("xyz"):
        axes[0, i].plot(ref.t, ref.x_measured[:, i], "o", ms=3, mfc="none", color="k", label="experiment")
        axes[1, i].plot(ref.t, ref.v_measured[:, i], "o", ms=3, mfc="none", color="k", label="experiment")
        for name, c in flights.items():
            col, ls = styles.get(name, ("tab:gray", "-"))
            sel = c.t_model <= c.window + 1e-12
            axes[0, i].plot(c.t_model[sel], c.x_full[sel, i], ls, color=col, label=f"model ({name})")
            axes[1, i].plot(c.t_model[sel], c.v_full[sel, i], ls, color=col, label=f"model ({name})")
        axes[0, i].set_ylabel(f"$x_{i + 1}$ (m)")
        axes[1, i].set_ylabel(rf"$\dot x_{i + 1}$ (m/s)")
        axes[1, i].set_xlabel("t (s)")
        for r in range(2):
            axes[r, i].grid(alpha=0.3)
    legend_above(axes[0, 0], fontsize=8, ncol=2)
    pub = flights.get("published", ref)
    vm, ve = pub.mean_velocity_model, pub.mean_velocity_measured
    fig.suptitle(
        "Model vs experiment, NED (z down), v0 = [1.0, 0, -0.3] m/s (paper Fig 5)\n"
        f"mean velocity: model [{vm[0]:.3f}, {vm[1]:.3f}, {vm[2]:.3f}], "
        f"experiment [{ve[0]:.3f}, {ve[1]:.3f}, {ve[2]:.3f}] m/s"
    )
    p = str(path)
    save_figure(fig, p, dpi=120)
    return p
