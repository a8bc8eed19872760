"""Figures of the Floquet analysis (matplotlib is optional and imported here only).

Every figure is written inside the folder given; nothing else is touched.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.plotting import legend_above, require_matplotlib, save_figure

__all__ = ["plot_modes", "plot_compare_insects"]

_COMP = ("x1 (m)", "x2 (m)", "x3 (m)", "v1 (m/s)", "v2 (m/s)", "v3 (m/s)")


def _folder(d: str | Path) -> Path:
    p = Path(d)
    p.mkdir(parents=True, exist_ok=True)
    return p


def plot_modes(res: Any, folder: str | Path, name: str | None = None) -> list[str]:
    """Figs 10/11/13: characteristic modes delta x_i(t) and periodic parts p_i(t), i = 4, 5, 6."""
    if res.modes is None:
        raise FlapgymValueError("the result has no sampled modes (evaluate with n_samples >= 2)")
    plt = require_matplotlib()
    out = _folder(folder)
    tag = name or (res.settings.get("gait") or "gait")
    if not res.settings.get("abdomen", True):
        tag += "-no-abdomen"
    fig, ax = plt.subplots(2, 3, figsize=(12, 6), sharex=True)
    tt = (res.t - res.t0) / res.T
    for j in range(3):
        i = 3 + j
        for c in range(6):
            ax[0, j].plot(tt, res.modes[i, :, c].real, label=_COMP[c])
            ax[1, j].plot(tt, res.periodic_parts[i, :, c].real, label=_COMP[c])
        ax[0, j].set_title(f"mode {i + 1} ({res.labels[i]}), rho = {abs(res.multipliers[i]):.4f}")
        ax[1, j].set_xlabel("t / T")
    ax[0, 0].set_ylabel("delta x_i(t)")
    ax[1, 0].set_ylabel("p_i(t)")
    ax[0, 2].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    st = res.settings
    fixed = not st.get("abdomen", True) or st.get("theta_Am", None) == 0.0
    fig.suptitle(f"Floquet modes 4-6 and their periodic parts: {st.get('insect') or 'insect'}, gait "
                 f"{st.get('gait') or 'from file'}, abdomen {'fixed' if fixed else 'undulating'}, "
                 f"wingbeat {st.get('start_periods', 0) or 0} (T = {res.T:.4g} s)")
    path = out / f"floquet_modes_{tag}.png"
    save_figure(fig, path)
    return [str(path)]


def plot_compare_insects(rows: list[dict[str, Any]], folder: str | Path) -> list[str]:
    """Fig 14: slowest exponent (1/s) and velocity multipliers per wingbeat of each insect."""
    plt = require_matplotlib()
    out = _folder(folder)
    names = [r["insect"] for r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].bar(names, [r["slowest_exponent"] for r in rows], color="tab:blue")
    ax[0].set_ylabel("slowest exponent mu (1/s)")
    x = np.arange(len(rows))
    for j in range(3):
        ax[1].bar(x + (j - 1) * 0.25, [r["multiplier_moduli"][j] for r in rows], width=0.25,
                  label=f"mode {4 + j} ({rows[0]['labels'][j]})")
    ax[1].set_xticks(x, names)
    ax[1].set_ylabel("|rho| per wingbeat")
    ax[1].set_ylim(0, 1.05)
    legend_above(ax[1], fontsize=7)
    fig.suptitle("Floquet comparison of the four insects' Table 3 gaits (paper Fig 14)")
    path = out / "fig14_compare_insects.png"
    save_figure(fig, path)
    return [str(path)]
