"""The gust task: flight under velocity kicks, AR(1) gusts and wind, actions as corrections.

``gymnasium.make("flapgym/MonarchHoverGust-v0")`` (and ``flapgym/MonarchClimbGust-v0``;
``gymnasium.make_vec(..., num_envs=N)`` for the batched version) is the flight env of
:class:`flapgym.envs.flight.FlightEnv` on a :class:`GustTask`, which differs from the plain
:class:`~flapgym.envs.task.FlightTask` in three ways:

1. **Disturbances** (:meth:`GustTask.make_disturbances`): :class:`VelocityKicks` and the
   :class:`~flapgym.envs.disturbances.Wind` of every flight task. Each episode draws ``n``
   velocity kicks (``n`` uniform in ``kicks``) at distinct random wingbeat boundaries in
   ``kick_window``; a kick adds a velocity of magnitude uniform in ``kick_speed`` (m/s) in a
   uniformly random direction of the x-z plane (a gust front or a bump, felt at once as a
   change of the body's velocity; the flight is symmetric, so kicks stay longitudinal). The
   kick is applied at the end of the wingbeat, before the observation, so the controller sees
   it (``info["kick"]``, ``info["last_kick_wingbeat"]``). On top, the air moves: the AR(1)
   gust w_k = rho w_{k-1} + sqrt(1 - rho^2) sigma n_k on x and z (``gust_std`` sigma,
   ``gust_correlation`` rho) and an optional constant ``wind``.
2. **Actions are corrections around a nominal gait** (the ``nominal_gait=`` option of every
   task, :class:`~flapgym.envs.action.NominalGaitMap`; a = 0 flies it exactly, every action
   is admissible). ``nominal_gait`` defaults to the task's optimizer gait shipped with flapgym
   (:func:`optimizer_gait`, ``flapgym/data/gaits/optimized/``), and episodes start on that
   gait's orbit (x = 0, v = its v0, the previous action 0) unless ``reset_noise_scale`` > 0.
3. **Longer episodes**: :data:`flapgym.envs.GUST_EPISODE_STEPS` (120) wingbeats (kicks in
   wingbeats 5-60 leave at least 60 to settle and hold).

The ids' defaults (:data:`flapgym.envs.GUST_DEFAULTS`) and their physical meaning (monarch,
wingbeat T = 0.085 s, v_ref = l f_n = 0.62 m/s): kicks 1-3 of 0.02-0.2 m/s (3-32 % of v_ref;
0.2 m/s is a strong gust front for an insect that hovers at 0.29 m/s airspeed);
sigma = 0.5 mm/s, near-still air with a correlation of rho = 0.9 per wingbeat (correlation
time -T / ln rho = 0.8 s); no wind; no reset noise. Why the gusts are weak: docs/closed_loop.md.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from flapgym.envs import GUST_EPISODE_STEPS
from flapgym.envs.disturbances import Disturbance
from flapgym.envs.task import FlightTask, boundary
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import Gait, load_gait

__all__ = ["GustTask", "HoverGustTask", "ClimbGustTask", "VelocityKicks", "optimizer_gait", "optimizer_gait_path"]

_OPT = Path(__file__).resolve().parent.parent / "data" / "gaits" / "optimized"


def optimizer_gait_path(task: str, abdomen: bool = True) -> Path | None:
    """The optimizer gait shipped for a task (``flapgym/data/gaits/optimized/<task>.yaml``,
    ``<task>-fixed-abdomen.yaml`` for ``abdomen=False``), or None."""
    p = _OPT / (f"{task}.yaml" if abdomen else f"{task}-fixed-abdomen.yaml")
    return p if p.exists() else None


def optimizer_gait(task: str, abdomen: bool = True) -> Gait:
    """The shipped optimizer gait of a task (``flapgym optimize``; kept out of
    ``flapgym.gait_names()``, the paper's gaits). Raises if the task has none."""
    p = optimizer_gait_path(task, abdomen)
    if p is None:
        have = sorted(q.stem for q in _OPT.glob("*.yaml"))
        raise FlapgymValueError(f"task {task!r} has no shipped optimizer gait (abdomen={abdomen}); shipped: {have}")
    return load_gait(p)


def _int_pair(name: str, v: Any, lo: int) -> tuple[int, int]:
    try:
        a, b = v
    except (TypeError, ValueError):
        raise FlapgymValueError(f"{name} must be a pair of integers, got {v!r}") from None
    ok = all(isinstance(x, (int, np.integer)) and not isinstance(x, bool) for x in (a, b))
    if not (ok and lo <= a <= b):
        raise FlapgymValueError(f"{name} must be two integers {lo} <= min <= max, got {v!r}")
    return int(a), int(b)


class VelocityKicks(Disturbance):
    """``kicks`` (min, max) velocity kicks per episode at distinct wingbeat boundaries in
    ``kick_window`` (first, last; boundary 1 is the end of the first wingbeat), each of
    magnitude uniform in ``kick_speed`` (min, max) m/s, direction uniform in the x-z plane;
    applied after the wingbeat that ends at the boundary (module docstring)."""

    def __init__(self, kicks: Sequence[int] = (1, 3), kick_window: Sequence[int] = (5, 60),
                 kick_speed: Sequence[float] = (0.02, 0.2)):
        self.kicks = _int_pair("kicks", kicks, 0)
        self.kick_window = _int_pair("kick_window", kick_window, 1)
        w0, w1 = self.kick_window
        if self.kicks[1] > w1 - w0 + 1:
            raise FlapgymValueError(f"kicks max {self.kicks[1]} exceeds the {w1 - w0 + 1} wingbeats of "
                                    f"kick_window {self.kick_window}")
        try:
            s0, s1 = (float(v) for v in kick_speed)
        except (TypeError, ValueError):
            raise FlapgymValueError(f"kick_speed must be two numbers (m/s), got {kick_speed!r}") from None
        if not (math.isfinite(s0) and math.isfinite(s1) and 0 <= s0 <= s1):
            raise FlapgymValueError(f"kick_speed must be two numbers 0 <= min <= max (m/s), got {kick_speed!r}")
        self.kick_speed = (s0, s1)
        self.bind(1)

    def bind(self, num: int) -> None:
        m = max(self.kicks[1], 1)
        self.kick_at = np.full((num, m), -1, dtype=np.int64)  # boundary of each kick (-1: none)
        self.kick_dv = np.zeros((num, m, 3))
        self.last_kick = np.zeros(num, dtype=np.int64)  # boundary of the episode's last kick (0: none)
        self.applied = np.zeros((num, 3))  # the kick after the latest wingbeat (m/s)

    def initialize_episode(self, engine, rows, rngs) -> None:
        (n0, n1), (w0, w1), (s0, s1) = self.kicks, self.kick_window, self.kick_speed
        for i, rng in zip(rows, rngs):
            n = int(rng.integers(n0, n1 + 1))
            self.kick_at[i], self.kick_dv[i], self.applied[i], self.last_kick[i] = -1, 0.0, 0.0, 0
            if n:
                at = np.sort(rng.choice(np.arange(w0, w1 + 1), size=n, replace=False))
                speed = rng.uniform(s0, s1, size=n)
                self.kick_at[i, :n] = at
                self.kick_dv[i, :n] = speed[:, None] * self.directions(rng, n)
                self.last_kick[i] = at[-1]

    def directions(self, rng, n: int) -> np.ndarray:
        """``n`` unit kick directions (n, 3), drawn after the kicks' boundaries and sizes: in the
        x-z plane at a uniform angle (the longitudinal plane of a symmetric gait)."""
        ang = rng.uniform(0.0, 2.0 * math.pi, size=n)
        return np.stack([np.cos(ang), np.zeros(n), np.sin(ang)], axis=1)

    def after_step(self, engine, rows, data) -> None:
        """Kick the rows whose wingbeat just ended at a kick boundary (and inside the envelope)."""
        hit = (self.kick_at[rows] == engine.k[rows][:, None]) & ~data.ended[:, None]
        kick = np.einsum("nj,njc->nc", hit.astype(float), self.kick_dv[rows])
        engine.v[rows] += kick
        self.applied[rows] = kick


class GustTask(FlightTask):
    """A flight task under :class:`VelocityKicks` and gusts, actions as corrections around the
    task's optimizer gait (module docstring). Keywords: ``kicks`` ((1, 3)), ``kick_window``
    ((5, 60)), ``kick_speed`` ((0.02, 0.2) m/s); every env option as well (``nominal_gait``
    None: :func:`optimizer_gait`)."""

    def __init__(self, spec: Any = None, options: Any = None, *, kicks: Sequence[int] = (1, 3),
                 kick_window: Sequence[int] = (5, 60), kick_speed: Sequence[float] = (0.02, 0.2)):
        self.kick = VelocityKicks(kicks, kick_window, kick_speed)
        super().__init__(spec, options)
        if self.insect.name != "monarch":
            raise FlapgymValueError(f"the gust task is defined for the monarch tasks, got task {self.name!r} "
                                    f"({self.insect.name})")
        w1 = self.kick.kick_window[1]
        if w1 >= self.max_episode_steps:  # boundary k ends wingbeat k; the last one ends the episode
            raise FlapgymValueError(f"kick_window {self.kick.kick_window} reaches past the episode: its last boundary "
                                    f"must be at most {self.max_episode_steps - 1} (episodes of "
                                    f"{self.max_episode_steps} wingbeats)")
        # episodes start on the nominal gait's orbit, its action (0) the previous one
        self.ref_gait = self.map.nominal
        self.ref_boundary = boundary(self.ref_gait.kin())
        self.ref_action = self.map.to_action(self.ref_gait)

    @property
    def max_episode_steps(self) -> int:
        return GUST_EPISODE_STEPS

    def make_action_map(self):
        if self.options.nominal_gait is None:
            g = optimizer_gait(self.spec.name, self.abdomen)
            self.options = dataclasses.replace(self.options, nominal_gait=g)
        return super().make_action_map()

    def make_disturbances(self):
        return list(super().make_disturbances()) + [self.kick]

    def after_step(self, eng, rows, d, raw, actions):
        super().after_step(eng, rows, d, raw, actions)
        raw["kick"] = self.kick.applied[rows].copy()
        raw["last_kick_wingbeat"] = self.kick.last_kick[rows].copy()


class HoverGustTask(GustTask):
    """:class:`GustTask` on monarch hover (``flapgym/MonarchHoverGust-v0``)."""

    default_spec = "monarch-hover"


class ClimbGustTask(GustTask):
    """:class:`GustTask` on monarch forward climbing (``flapgym/MonarchClimbGust-v0``)."""

    default_spec = "monarch-climb"
