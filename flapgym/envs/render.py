"""Drawing the insect over the last wingbeat (side view, like the paper's Figs 7 and 9).

Needs matplotlib (``pip install flapgym[plot]``). One frame shows the last simulated
wingbeat (the reference gait's before the first step) at ``PHASES`` of the period:
thorax and abdomen as segments, both wings as their chord outlines (leading and
trailing edge), and the total aerodynamic force on the wings as an arrow from the
thorax (length: force / (m g) times two wing lengths). Successive phases are drawn
3 wing lengths apart along x (on top of the flown displacement) so they do not overlap. The x axis
points forward, the vertical axis up (-z of NED); both axes have the same scale. The right wing
is an orange fill, the left wing a blue outline drawn over it (in this side view the two wings
of a symmetric stroke project onto each other, so two fills would blend into one colour).

Frame rate: one frame is one wingbeat, so a video plays in real time at the wingbeat frequency
f of the task's reference gait: :func:`render_fps` (monarch hover 12 fps, hawkmoth 30,
bumblebee 127, fruit fly 285; ``env.metadata["render_fps"]``). Players show at most their
refresh rate and drop the rest; for slow motion record with
``gymnasium.wrappers.RecordVideo(env, folder, fps=4)``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.physics import layout as L
from flapgym.physics.kinematics import frames_of as frames
from flapgym.sim.simulate import Simulator

__all__ = ["Renderer", "PHASES", "render_fps", "WING_COLOURS"]

PHASES = (0.0, 0.25, 0.5, 0.75)
_SIZE = (640, 360)  # pixels
_AXES_BOX = (0.11, 0.13, 0.86, 0.79)  # left, bottom, width, height (figure fractions)
#: (right wing, left wing): fill and edge colours, distinct in hue and lightness
WING_COLOURS = ("tab:orange", "tab:blue")


def render_fps(task: Any) -> int:
    """Frames per second for real-time playback, one frame per wingbeat: the wingbeat frequency
    f (Hz) of ``task``'s reference gait (a :class:`flapgym.envs.tasks.Task` or a task name),
    rounded, at least 1."""
    from flapgym.model.gait import load_gait
    from flapgym.model.task import load_task_spec

    if isinstance(task, str):
        task = load_task_spec(task)
    gait = task.ref_gait if hasattr(task, "ref_gait") else load_gait(task.gait)
    return max(1, int(round(float(gait.f))))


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
        # a fixed axes box (no tight_layout per frame: it moved the box between frames and warned
        # when an arrow left the axes); the margins fit the tick labels, title and axis labels
        self.ax = self.fig.add_axes(_AXES_BOX)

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
                # in this side view the two wings of a symmetric stroke project onto each other:
                # the right wing is filled, the left one only outlined on top, so both stay visible
                # (two translucent fills blended into one grey)
                (w_r, w_l), (c_r, c_l) = p["wings"], WING_COLOURS
                ax.fill(w_r[:, 0], -w_r[:, 2], fc=c_r, alpha=0.75, lw=0, zorder=1)
                ax.fill(w_l[:, 0], -w_l[:, 2], fill=False, ec=c_l, lw=1.6, zorder=2)
                F = p["RQR"] @ outs[k, L.O_FR : L.O_FR + 3] + p["RQL"] @ outs[k, L.O_FL : L.O_FL + 3]
                d = F / mg * 2.0 * ins.l
                tip = x + d
                ann = ax.annotate("", xy=(tip[0], -tip[2]), xytext=(x[0], -x[2]),
                                  arrowprops=dict(arrowstyle="->", color="tab:red", lw=1.5), zorder=3)
                ann.set_in_layout(False)
                lab = ax.text(x[0], -x[2] - 1.6 * ins.l, f"t = {ph:g} T", ha="center", fontsize=8)
                lab.set_in_layout(False)
                pts_all.append(np.vstack([tip[None, :], x[None, :] - [0.0, 0.0, -1.8 * ins.l]]))
                pts_all.append(np.vstack([p["thorax"], p["abdomen"], *p["wings"]]))
            P = np.vstack(pts_all)
            pad = 2.0 * ins.l
            self._xlim = (P[:, 0].min() - pad, P[:, 0].max() + pad)
            self._ylim = (-P[:, 2].max() - pad, -P[:, 2].min() + pad)
        ax.set_xlabel("x forward (m)")
        ax.set_ylabel("up, -z (m)")
        ax.set_title(f"{eng.task.name}: wingbeat {int(eng.k[row])}, T = {T * 1e3:.1f} ms", fontsize=10)
        ax.text(0.01, 0.01, "right wing: orange fill, left wing: blue outline, red: aerodynamic force",
                transform=ax.transAxes, fontsize=7, va="bottom")
        if res["status"] == 0:
            self._equal_scale_limits()
        if self.human:
            import matplotlib.pyplot as plt

            self.fig.canvas.draw_idle()
            plt.pause(1.0 / 60)
            return None
        self.fig.canvas.draw()
        buf = np.asarray(self.fig.canvas.buffer_rgba())
        return np.ascontiguousarray(buf[:, :, :3])

    def _equal_scale_limits(self) -> None:
        """Widen the shorter of the two data ranges so that one metre is as long on both axes of
        the laid-out axes box. Matplotlib's own ``set_aspect("equal", adjustable="datalim")``
        does that too, but with both limits fixed it logs "Ignoring fixed x limits" on every
        frame; with the ranges already in proportion to the fixed box, ``adjustable="box"`` has
        nothing to do."""
        (x0, x1), (y0, y1) = self._xlim, self._ylim
        w_px, h_px = _SIZE[0] * _AXES_BOX[2], _SIZE[1] * _AXES_BOX[3]
        ratio = (h_px / w_px) if w_px > 0 else 1.0  # wanted (y range) / (x range)
        if (y1 - y0) < ratio * (x1 - x0):
            half = 0.5 * ratio * (x1 - x0)
            y0, y1 = 0.5 * (y0 + y1) - half, 0.5 * (y0 + y1) + half
        else:
            half = 0.5 * (y1 - y0) / ratio
            x0, x1 = 0.5 * (x0 + x1) - half, 0.5 * (x0 + x1) + half
        self.ax.set_xlim(x0, x1)
        self.ax.set_ylim(y0, y1)
        self.ax.set_aspect("equal", adjustable="box")

    def close(self) -> None:
        if self.human:
            import matplotlib.pyplot as plt

            plt.close(self.fig)
        self.fig = None
