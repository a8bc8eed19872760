"""Plotting helpers any layer may use (matplotlib is optional: ``pip install 'flapgym[plot]'``).

>>> from flapgym.plotting import require_matplotlib, save_figure
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from flapgym.errors import FlapgymValueError

__all__ = ["require_matplotlib", "save_figure", "shade_downstrokes", "legend_above", "plot_passive", "DIVERGED_DEG"]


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


def shade_downstrokes(ax, t: np.ndarray, T: float) -> None:
    """Shade the downstrokes (second half of each wingbeat, paper Figs 6 and 8)."""
    n = int(np.ceil(t[-1] / T - 1e-9))
    for k in range(n):
        ax.axvspan((k + 0.5) * T, (k + 1) * T, color="0.9", lw=0)


def legend_above(ax, fontsize: float = 8, ncol: int | None = None) -> None:
    """The legend in one row just above the axes, where it covers no curve."""
    h, lab = ax.get_legend_handles_labels()
    if h:
        ax.legend(h, lab, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=ncol or len(lab), fontsize=fontsize,
                  frameon=False, borderaxespad=0.2, handlelength=1.8, columnspacing=1.2)


#: A passive abdomen this far (deg) from the prescribed one has left the comparison.
DIVERGED_DEG = 90.0


def plot_passive(ax, x: np.ndarray, passive_deg: np.ndarray, prescribed_deg: np.ndarray, *,
                 passive_label: str = "passive", prescribed_label: str = "prescribed (eq 8)") -> int | None:
    """theta_A passive vs prescribed, the passive curve cut where it diverges.

    A free abdomen that spins away (thousands of degrees) would flatten the prescribed
    curve; it is drawn until it is :data:`DIVERGED_DEG` from the prescribed one, marked
    there, and the axis keeps the prescribed curve's scale. Returns the index where it
    diverged, or None.
    """
    far = np.flatnonzero(np.abs(passive_deg - prescribed_deg) > DIVERGED_DEG)
    k = int(far[0]) if far.size else None
    end = len(x) if k is None else k + 1
    ax.plot(x[:end], passive_deg[:end], label=passive_label)
    ax.plot(x, prescribed_deg, "--", label=prescribed_label)
    if k is not None:
        ax.plot([x[k]], [passive_deg[k]], "x", color="tab:red", ms=8,
                label=f"diverges (> {DIVERGED_DEG:g} deg off) at {x[k]:.3g}")
        lo, hi = float(np.min(prescribed_deg)), float(np.max(prescribed_deg))
        ax.set_ylim(lo - 1.2 * DIVERGED_DEG, hi + 1.2 * DIVERGED_DEG)
    return k
