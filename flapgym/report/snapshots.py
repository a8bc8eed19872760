"""Wingbeat snapshots with the aerodynamic force (paper Figs 7 and 9), side view."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["plot_snapshots"]


def plot_snapshots(gait: str, path: str | Path, n: int = 8, title: str | None = None) -> Path:
    """Side view (x forward, z down, drawn with z up) of body, abdomen and right wing at ``n``
    instants of one wingbeat of a shipped gait, with the total aerodynamic force arrow."""
    import flapgym
    from flapgym.physics.kinematics import frames_of as frames
    from flapgym.plotting import require_matplotlib, save_figure

    plt = require_matplotlib()
    g = flapgym.load_gait(gait)
    ins = flapgym.load_insect(gait.split("-")[0])
    r = flapgym.simulate(None, g, n_samples=1001, abdomen="fixed" not in gait)
    kin = g.kin()
    T = 1 / g.f
    idx = np.linspace(0, len(r.t) - 1, n, endpoint=False).astype(int)
    rows = 2 if n > 4 else 1
    fig, axs = plt.subplots(rows, (n + rows - 1) // rows, figsize=(2.6 * ((n + rows - 1) // rows), 3.4 * rows), sharey=True)
    axs = np.ravel(axs)
    Fmax = 0.0
    forces = []
    for k in idx:
        fr = frames(kin, r.t[k])
        R = np.reshape(fr[0], (3, 3))
        QR = np.reshape(fr[3], (3, 3))
        QL = np.reshape(fr[6], (3, 3))
        F = R @ (QR @ r.F_R[k] + QL @ r.F_L[k])
        forces.append(F)
        Fmax = max(Fmax, np.linalg.norm(F))
    scale = 0.6 * ins.l / Fmax if Fmax > 0 else 1.0
    for ax, k, F in zip(axs, idx, forces):
        fr = frames(kin, r.t[k])
        R = np.reshape(fr[0], (3, 3))
        QR = np.reshape(fr[3], (3, 3))
        QA = np.reshape(fr[9], (3, 3))
        head = R @ np.array([ins.h_B / 2, 0, 0])
        tail = R @ np.array([-ins.h_B / 2, 0, 0])
        abd = tail + R @ QA @ np.array([-ins.h_A, 0, 0])
        root = R @ ins.mu_R
        tip = root + R @ QR @ np.array([0, ins.l, 0])
        le = root + R @ QR @ np.array([0.01, 0.6 * ins.l, 0])
        te = root + R @ QR @ np.array([-0.025, 0.6 * ins.l, 0])
        X = lambda p: (p[0] * 100, -p[2] * 100)  # cm, z up on the page
        ax.plot(*zip(X(head), X(tail)), "k-", lw=4)
        ax.plot(*zip(X(tail), X(abd)), "-", color="0.4", lw=3)
        ax.plot(*zip(X(root), X(tip)), "-", color="tab:blue", lw=1.5)
        ax.plot(*zip(X(le), X(te)), "-", color="tab:blue", lw=1)
        c = X(root)
        ax.annotate("", xy=(c[0] + F[0] * scale * 100, c[1] - F[2] * scale * 100), xytext=c,
                    arrowprops=dict(arrowstyle="->", color="tab:red", lw=1.5))
        phase = r.t[k] / T
        ax.set_title(f"t/T = {phase:.2f}\n{'upstroke' if phase < 0.5 else 'downstroke'}", fontsize=8)
        ax.set_aspect("equal")
        ax.set_xlim(-5, 5)
        ax.set_ylim(-6, 7)
        ax.set_xlabel("x (cm)")
        ax.grid(alpha=0.3)
    for ax in axs[:: (n + rows - 1) // rows]:
        ax.set_ylabel("-z (cm, up)")
    fig.suptitle(title or f"{gait}: wingbeat snapshots; red: aerodynamic force")
    path = Path(path)
    save_figure(fig, path)
    return path
