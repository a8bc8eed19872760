"""Drawing the insect over the last wingbeat (side view, like the paper's Figs 7 and 9).

Needs matplotlib (``pip install flapgym[plot]``). One frame shows the last simulated
wingbeat (the reference gait's before the first step) at ``PHASES`` of the period:
thorax and abdomen as segments, both wings as their chord outlines (leading and
trailing edge), and the total aerodynamic force on the wings as an arrow from the
thorax (length: force / (m g) times two wing lengths). Successive phases are drawn
3 wing lengths apart along x (on top of the flown displacement) so they do not overlap. The x axis points forward, the
vertical axis up (-z of NED).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.physics import layout as L
from flapgym.physics.kinematics import frames
from flapgym.sim.simulate import Simulator

__all__ = ["Renderer", "PHASES"]

PHASES = (0.0, 0.25, 0.5, 0.75)
_SIZE = (640, 360)  # pixels


def _m(t: tuple) -> np.ndarray:
    return np.asarray(t, dtype=float).reshape(3, 3)


class Renderer:
    def __init__(self, engine: Any, human: bool = False):
        try:
            import matplotlib

            if not human:
                matplotlib.use("Agg", force=False)
            import matplotlib.pyplot as plt  # noqa: F401
        except ImportError as e:  # pragma: no cover - optional extra
            raise FlapgymValueError("rendering needs matplotlib: pip install 'flapgym[plot]'") from e
        from matplotlib.figure import Figure

        self.engine = engine
        self.human = human
        self.sim = Simulator(engine.insect, engine.options)
        ins = engine.insect
        self.r = np.linspace(0.0, ins.l, 15)
        le, te = ins._le_te()
        self.c_le, self.c_te = le(self.r), te(self.r)
        if human:
            import matplotlib.pyplot as plt

            plt.ion()
            self.fig = plt.figure(figsize=(_SIZE[0] / 100, _SIZE[1] / 100), dpi=100)
        else:
            self.fig = Figure(figsize=(_SIZE[0] / 100, _SIZE[1] / 100), dpi=100)
            from matplotlib.backends.backend_agg import FigureCanvasAgg

            FigureCanvasAgg(self.fig)
        self.ax = self.fig.add_subplot(1, 1, 1)

    def _points(self, kin: np.ndarray, t: float, x: np.ndarray) -> dict[str, Any]:
        ins = self.engine.insect
        R, _, _, QR, _, _, QL, _, _, QA, _, _ = frames(kin, t)
        R, QR, QL, QA = _m(R), _m(QR), _m(QL), _m(QA)
        e1 = R @ np.array([1.0, 0.0, 0.0])
        out = {"thorax": np.array([x + 0.5 * ins.h_B * e1, x - 0.5 * ins.h_B * e1])}
        joint = x + R @ ins.mu_A
        out["abdomen"] = np.array([joint, joint + R @ QA @ np.array([-ins.h_A, 0.0, 0.0])])
        wings = []
        for Q, mu, sgn in ((QR, ins.mu_R, 1.0), (QL, ins.mu_L, -1.0)):
            le = np.stack([self.c_le, sgn * self.r, np.zeros_like(self.r)], axis=1)
            te = np.stack([self.c_te, sgn * self.r, np.zeros_like(self.r)], axis=1)
            poly = np.concatenate([le, te[::-1]])
            wings.append(x + (R @ (mu[:, None] + Q @ poly.T)).T)
        out["wings"] = wings
        out["RQR"] = R @ QR
        out["RQL"] = R @ QL
        return out

    def draw(self, row: int = 0) -> np.ndarray | None:
        eng = self.engine
        kin = eng.last_kins[row]
        y0 = eng.last_y0[row]
        if not np.any(y0):  # nothing flown yet: the reference gait from the current state
            y0 = np.concatenate([eng.x[row], eng.v[row]])
        wind = eng.last_wind[row]
        T = 1.0 / kin[L.K_F]
        res = self.sim.wingbeat(kin, y0, n_samples=41)
        ax = self.ax
        ax.clear()
        ins = eng.insect
        mg = ins.m * 9.81
        if res["status"] != 0:
            ax.text(0.5, 0.5, "simulation failed", transform=ax.transAxes, ha="center")
        else:
            t_grid, y, outs = res["t"], res["y"], res["outs"]
            pts_all = []
            for j, ph in enumerate(PHASES):
                k = int(round(ph * (len(t_grid) - 1)))
                x = y[k, :3] + wind * t_grid[k] + np.array([j * 3.0 * ins.l, 0.0, 0.0])
                p = self._points(kin, t_grid[k], x)
                ax.plot(p["thorax"][:, 0], -p["thorax"][:, 2], color="k", lw=3)
                ax.plot(p["abdomen"][:, 0], -p["abdomen"][:, 2], color="0.35", lw=2.5)
                for w, col in zip(p["wings"], ("tab:orange", "tab:blue")):
                    ax.fill(w[:, 0], -w[:, 2], color=col, alpha=0.35, lw=0.8, ec=col)
                F = p["RQR"] @ outs[k, L.O_FR : L.O_FR + 3] + p["RQL"] @ outs[k, L.O_FL : L.O_FL + 3]
                d = F / mg * 2.0 * ins.l
                ax.annotate("", xy=(x[0] + d[0], -(x[2] + d[2])), xytext=(x[0], -x[2]),
                            arrowprops=dict(arrowstyle="->", color="tab:red", lw=1.5))
                ax.text(x[0], -x[2] - 1.6 * ins.l, f"t = {ph:g} T", ha="center", fontsize=8)
                pts_all.append(np.vstack([p["thorax"], p["abdomen"], *p["wings"]]))
            P = np.vstack(pts_all)
            pad = 2.0 * ins.l
            ax.set_xlim(P[:, 0].min() - pad, P[:, 0].max() + pad)
            ax.set_ylim(-P[:, 2].max() - pad, -P[:, 2].min() + pad)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x forward (m)")
        ax.set_ylabel("up, -z (m)")
        ax.set_title(f"{eng.task.name}: wingbeat {int(eng.k[row])}, T = {T * 1e3:.1f} ms; red: aerodynamic force")
        self.fig.tight_layout()
        if self.human:
            import matplotlib.pyplot as plt

            self.fig.canvas.draw_idle()
            plt.pause(1.0 / 60)
            return None
        self.fig.canvas.draw()
        buf = np.asarray(self.fig.canvas.buffer_rgba())
        return np.ascontiguousarray(buf[:, :, :3])

    def close(self) -> None:
        if self.human:
            import matplotlib.pyplot as plt

            plt.close(self.fig)
        self.fig = None
