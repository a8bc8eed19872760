"""The gust task: flight tasks with velocity kicks, AR(1) gusts and wind, actions as corrections.

``gymnasium.make("flapgym/MonarchHoverGust-v0")`` (and ``flapgym/MonarchClimbGust-v0``,
``gymnasium.make_vec(..., num_envs=N)`` for the batched version) is the flight env of
:class:`flapgym.envs.flight.FlightEnv` with three changes:

1. **Disturbances** (:class:`Disturbance`). Each episode draws ``n`` velocity kicks
   (``n`` uniform in [kicks_min, kicks_max]) at distinct random wingbeat boundaries in
   ``kick_window``; a kick adds a velocity of magnitude uniform in ``kick_speed`` (m/s)
   in a uniformly random direction of the x-z plane (a gust front or a bump, felt at once
   as a change of the body's velocity; the flight is symmetric, so kicks stay
   longitudinal). The kick is applied at the end of the wingbeat, before the observation,
   so the controller sees it (``info["kick"]``). On top, the air moves: the per-wingbeat
   AR(1) gust of the flight envs, w_k = rho w_{k-1} + sqrt(1 - rho^2) sigma n_k on x and
   z (``gust_std`` sigma, ``gust_correlation`` rho), plus an optional constant ``wind``.
2. **Actions are corrections around a nominal gait** (:class:`ResidualGaitMap`):
   a in [-1, 1]^k moves parameter i by a_i ``correction_scale`` (hi_i - lo_i) from the
   nominal gait (default 0.1 of its Table 1 interval), projected into the admissible
   set; a = 0 flies the nominal gait. ``nominal_gait`` defaults to the task's optimizer
   gait shipped with flapgym (``flapgym/data/gaits/optimized``), a gait name or file
   otherwise. Episodes start on the nominal gait's orbit (x = 0, v = its v0) unless
   ``reset_noise_scale`` > 0.
3. **Longer episodes**: 120 wingbeats (kicks in wingbeats 5-60 leave at least 60 to
   settle and hold).

Defaults and their physical meaning (monarch, wingbeat T = 0.085 s, v_ref = l f_n =
0.62 m/s): kicks 1-3 of 0.02-0.2 m/s (3-32 % of v_ref; 0.2 m/s is a strong gust front
for an insect that hovers at 0.29 m/s airspeed); sigma = 0.5 mm/s, near-still air with a
correlation of rho = 0.9 per wingbeat (correlation time -T/ln rho = 0.8 s); no wind.
The gust level is set by the robustness protocol's settling band: the air's change
between wingbeats is felt as a velocity step of sqrt(1 - rho^2) sigma, and the wingbeat's
own velocity change |dv| must stay below 1e-3 m/s for a trial to count as settled. At
sigma = 0.5 mm/s every trial of both the nominal gait and the LQR keeps |dv| <= 1e-3 m/s
over its last 30 wingbeats (64 of 64, seed 1; median largest |dv| 4e-4 m/s); at 1 mm/s
11-13 % of the trials leave the band from the gusts alone, whatever the controller
(the gusts then decide the success rate, not the kicks).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from flapgym.envs.action import ACTION_PARAMS, ACTION_PARAMS_NO_ABDOMEN
from flapgym.envs.flight import FlightEnv
from flapgym.envs.vector import FlightVectorEnv
from flapgym.errors import FlapgymValueError
from flapgym.evaluation import GUST_EPISODE_STEPS, GUST_IDS, register_gust_envs  # noqa: F401 (re-exported)
from flapgym.evaluation.nominal import DEFAULT_CORRECTION_SCALE, ResidualGaitMap, nominal_gait

__all__ = ["Disturbance", "DisturbedEngine", "GustEnv", "GustVectorEnv", "GUST_IDS", "register_gust_envs",
           "GUST_EPISODE_STEPS", "DEFAULT_GUST_STD", "DEFAULT_GUST_CORRELATION"]

DEFAULT_GUST_STD = 0.0005
DEFAULT_GUST_CORRELATION = 0.9


@dataclass(frozen=True)
class Disturbance:
    """Velocity kicks per episode (see the module docstring): ``kicks`` (min, max) number,
    ``kick_window`` (first, last) wingbeat boundary (1 = after the first wingbeat),
    ``kick_speed`` (min, max) m/s."""

    kicks: tuple[int, int] = (1, 3)
    kick_window: tuple[int, int] = (5, 60)
    kick_speed: tuple[float, float] = (0.02, 0.2)

    def __post_init__(self) -> None:
        try:
            (a, b), (w0, w1) = self.kicks, self.kick_window
        except (TypeError, ValueError):
            raise FlapgymValueError(f"kicks and kick_window must be pairs of integers, got {self.kicks!r}, "
                                    f"{self.kick_window!r}") from None
        if not (isinstance(a, (int, np.integer)) and isinstance(b, (int, np.integer)) and 0 <= a <= b):
            raise FlapgymValueError(f"kicks must be two integers 0 <= min <= max, got {self.kicks!r}")
        if not (isinstance(w0, (int, np.integer)) and isinstance(w1, (int, np.integer)) and 1 <= w0 <= w1):
            raise FlapgymValueError(f"kick_window must be two integers 1 <= first <= last, got {self.kick_window!r}")
        if b > w1 - w0 + 1:
            raise FlapgymValueError(f"kicks max {b} exceeds the {w1 - w0 + 1} wingbeats of kick_window {self.kick_window}")
        try:
            s0, s1 = (float(v) for v in self.kick_speed)
        except (TypeError, ValueError):
            raise FlapgymValueError(f"kick_speed must be two numbers (m/s), got {self.kick_speed!r}") from None
        if not (math.isfinite(s0) and math.isfinite(s1) and 0 <= s0 <= s1):
            raise FlapgymValueError(f"kick_speed must be two numbers 0 <= min <= max (m/s), got {self.kick_speed!r}")
        object.__setattr__(self, "kicks", (int(a), int(b)))
        object.__setattr__(self, "kick_window", (int(w0), int(w1)))
        object.__setattr__(self, "kick_speed", (float(s0), float(s1)))


class DisturbedEngine:
    """A :class:`~flapgym.envs.engine.FlightEngine` with kicks and corrections around a
    nominal gait. Everything not overridden is the wrapped engine's (``base``)."""

    def __init__(self, base: Any, disturbance: Disturbance, nominal: Any = None,
                 correction_scale: float = DEFAULT_CORRECTION_SCALE):
        if base.mode != "flight":
            raise FlapgymValueError("the gust task needs a flight env (mode 'flight')")
        self.base = base
        self.disturbance = disturbance
        g = nominal_gait(base.task, nominal, abdomen=base.abdomen)
        names = ACTION_PARAMS if base.abdomen else ACTION_PARAMS_NO_ABDOMEN
        base.map = ResidualGaitMap(base.f_n, names, g, scale=correction_scale, abdomen=base.abdomen)
        self.nominal = base.map.nominal
        base.ref_gait = self.nominal
        kin = self.nominal.kin()
        base.ref_boundary = base._boundary(kin)
        base.ref_action = np.zeros(base.map.dim)
        base.prev_boundary[:] = base.ref_boundary
        base.prev_action[:] = base.ref_action
        base.last_kins[:] = kin
        n, kmax = base.num, disturbance.kicks[1]
        self.kick_at = np.full((n, max(kmax, 1)), -1, dtype=np.int64)
        self.kick_dv = np.zeros((n, max(kmax, 1), 3))
        self.last_kick = np.zeros(n, dtype=np.int64)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.base, name)

    def reset_rows(self, rows: Sequence[int], rngs: Sequence[np.random.Generator]) -> np.ndarray:
        obs = self.base.reset_rows(rows, rngs)
        d = self.disturbance
        w0, w1 = d.kick_window
        for i, rng in zip(rows, rngs):
            n = int(rng.integers(d.kicks[0], d.kicks[1] + 1))
            self.kick_at[i] = -1
            self.kick_dv[i] = 0.0
            if n:
                at = np.sort(rng.choice(np.arange(w0, w1 + 1), size=n, replace=False))
                speed = rng.uniform(d.kick_speed[0], d.kick_speed[1], size=n)
                ang = rng.uniform(0.0, 2.0 * math.pi, size=n)
                self.kick_at[i, :n] = at
                self.kick_dv[i, :n] = np.stack([speed * np.cos(ang), np.zeros(n), speed * np.sin(ang)], axis=1)
            self.last_kick[i] = at[-1] if n else 0
        return obs

    def step(self, actions: np.ndarray, rows: np.ndarray | None = None,
             rngs: Sequence[np.random.Generator] | None = None) -> dict[str, Any]:
        base = self.base
        rows = np.arange(base.num) if rows is None else np.asarray(rows, dtype=np.int64)
        out = base.step(actions, rows, rngs)
        k = base.k[rows]
        hit = (self.kick_at[rows] == k[:, None]) & ~out["terminated"][:, None]
        kick = np.einsum("nj,njc->nc", hit.astype(float), self.kick_dv[rows])
        if np.any(hit):
            base.v[rows] += kick
            out["obs"], clipped = base.observe(rows)
            out["info"]["obs_clipped"] = clipped
        out["info"]["kick"] = kick
        out["info"]["last_kick_wingbeat"] = self.last_kick[rows].copy()
        return out


def _check_task(task: Any) -> None:
    from flapgym.envs.tasks import load_task

    t = load_task(task)
    if t.insect != "monarch":
        raise FlapgymValueError(f"the gust task is defined for the monarch tasks, got task {t.name!r} ({t.insect})")


_GUST_ARGS = {"nominal_gait": None, "correction_scale": DEFAULT_CORRECTION_SCALE,
              **{f.name: f.default for f in dataclasses.fields(Disturbance)}}
_FLIGHT_DEFAULTS = {"gust_std": DEFAULT_GUST_STD, "gust_correlation": DEFAULT_GUST_CORRELATION,
                    "reset_noise_scale": 0.0}


def _split(task: Any, kwargs: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(the gust task's own arguments, validated; the flight env's, with the gust defaults)."""
    _check_task(task)
    own = {k: kwargs.pop(k, v) for k, v in _GUST_ARGS.items()}
    own["disturbance"] = Disturbance(own.pop("kicks"), own.pop("kick_window"), own.pop("kick_speed"))
    for k, v in _FLIGHT_DEFAULTS.items():
        kwargs.setdefault(k, v)
    return own, kwargs


def _install(env: Any, own: dict[str, Any]) -> None:
    env.engine = DisturbedEngine(env.engine, own["disturbance"], own["nominal_gait"], own["correction_scale"])


class GustEnv(FlightEnv):
    """The gust task, one flight (see :mod:`flapgym.evaluation.gust`). Arguments as
    :class:`~flapgym.envs.flight.FlightEnv` plus ``nominal_gait`` (None: the task's shipped
    optimizer gait), ``correction_scale`` (0.1), ``kicks`` ((1, 3)), ``kick_window``
    ((5, 60)), ``kick_speed`` ((0.02, 0.2) m/s); ``gust_std`` defaults to 0.0005 m/s,
    ``gust_correlation`` to 0.9 and ``reset_noise_scale`` to 0."""

    def __init__(self, task: Any = "monarch-hover", **kwargs: Any):
        own, kw = _split(task, kwargs)
        super().__init__(task, **kw)
        _install(self, own)


class GustVectorEnv(FlightVectorEnv):
    """The gust task, N flights in one batched call (arguments as :class:`GustEnv`)."""

    def __init__(self, num_envs: int = 1, task: Any = "monarch-hover", **kwargs: Any):
        own, kw = _split(task, kwargs)
        super().__init__(num_envs, task, **kw)
        _install(self, own)
