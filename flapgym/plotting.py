"""Plotting helpers any layer may use (matplotlib is optional: ``pip install 'flapgym[plot]'``).

>>> from flapgym.plotting import require_matplotlib, save_figure
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from flapgym.errors import FlapgymValueError

__all__ = ["require_matplotlib", "save_figure", "shade_downstrokes"]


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
