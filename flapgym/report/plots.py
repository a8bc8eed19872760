"""Figures shared by the CLI and the reproduce-the-paper report (matplotlib is optional)."""

from __future__ import annotations

from pathlib import Path

from flapgym.plotting import legend_above, plot_passive, require_matplotlib, save_figure, shade_downstrokes

__all__ = ["require_matplotlib", "save_figure", "plot_wingbeat", "shade_downstrokes", "legend_above", "plot_passive"]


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
