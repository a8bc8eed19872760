"""Figures shared by the CLI and the reproduce-the-paper report (matplotlib is optional)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from flapgym.errors import FlapgymValueError

__all__ = ["require_matplotlib", "save_figure", "plot_wingbeat", "shade_downstrokes", "legend_above", "clip_to"]


def require_matplotlib():
    """Import pyplot with the Agg backend, or raise a clear error naming the extra."""
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover - depends on the environment
        raise FlapgymValueError("plotting needs matplotlib: pip install 'flapgym[plot]'") from None
    return plt


def save_figure(fig, path: str | Path, dpi: int = 110) -> Path:
    """Lay out, write and close a figure; returns the path written."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return Path(path)


def legend_above(ax, fontsize: float = 8, ncol: int | None = None) -> None:
    """The legend in one row just above the axes, where it covers no curve."""
    h, lab = ax.get_legend_handles_labels()
    if h:
        ax.legend(h, lab, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=ncol or len(lab), fontsize=fontsize,
                  frameon=False, borderaxespad=0.2, handlelength=1.8, columnspacing=1.2)


def clip_to(ax, ref: np.ndarray, other: np.ndarray, margin: float = 0.5, label: str = "") -> bool:
    """Limit the y axis to ``ref``'s range (plus ``margin`` of it each side) when ``other`` leaves it far.

    Returns True if clipped, and then notes in the axes that ``other`` leaves the range,
    so that a diverging curve does not flatten the one it is compared with.
    """
    lo, hi = float(np.nanmin(ref)), float(np.nanmax(ref))
    pad = max(margin * (hi - lo), 1e-12)
    lo, hi = lo - pad, hi + pad
    olo, ohi = float(np.nanmin(other)), float(np.nanmax(other))
    if olo >= lo - pad and ohi <= hi + pad:
        return False
    ax.set_ylim(lo, hi)
    ax.text(0.99, 0.02, f"{label} leaves the axis: range [{olo:.4g}, {ohi:.4g}]", transform=ax.transAxes,
            ha="right", va="bottom", fontsize=7, color="0.3")
    return True


def shade_downstrokes(ax, t: np.ndarray, T: float) -> None:
    """Shade the downstrokes (second half of each wingbeat, paper Figs 6 and 8)."""
    n = int(np.ceil(t[-1] / T - 1e-9))
    for k in range(n):
        ax.axvspan((k + 0.5) * T, (k + 1) * T, color="0.9", lw=0)


def plot_wingbeat(r, path: str | Path) -> Path:
    """Position, velocity, joint torques, energy and joint power of a :class:`WingbeatResult`."""
    plt = require_matplotlib()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    T = r.t[-1] / r.periods
    fig, axs = plt.subplots(3, 2, figsize=(10, 8), sharex=True)
    panels = [
        (r.x * 1e3, "position x (mm)", ["x1 (north)", "x3 (down)"], [0, 2]),
        (r.v, "velocity (m/s)", ["v1", "v3"], [0, 2]),
        (r.tau_R * 1e3, "right-wing torque (mN m)", ["tau_R1", "tau_R2", "tau_R3"], [0, 1, 2]),
        (r.tau_A[:, 1:2] * 1e3, "abdomen torque tau_A2 (mN m)", ["tau_A2"], [0]),
        (r.E[:, None] * 1e3, "energy E (mJ)", ["E"], [0]),
        (r.P * 1e3, "joint power (mW)", ["P_R", "P_L", "P_A"], [0, 1, 2]),
    ]
    for ax, (data, label, names, cols) in zip(axs.ravel(), panels):
        shade_downstrokes(ax, r.t, T)
        for c, n in zip(cols, names):
            ax.plot(r.t, data[:, c], label=n)
        ax.set_ylabel(label)
        legend_above(ax)
        ax.grid(alpha=0.3)
    for ax in axs[-1]:
        ax.set_xlabel("t (s)")
    s = r.settings
    fig.suptitle(f"{s.get('insect')} / {s.get('gait')}: J = {r.J:.4g}; shaded: downstroke")
    save_figure(fig, path)
    return path
