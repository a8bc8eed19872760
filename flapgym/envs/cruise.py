"""The speed-commanded task: fly at a commanded forward speed, and follow its steps.

``gymnasium.make("flapgym/MonarchCruise-v0")`` (``gymnasium.make_vec(..., num_envs=N)`` for
the batched version) is the flight env of :class:`flapgym.envs.flight.FlightEnv` on a
:class:`CruiseTask`: one step per wingbeat, the state carries over, and

1. **The command.** Each episode draws a commanded forward speed U_cmd uniformly from
   ``speed_range`` (default [0, U_max], U_max = 2.5 m/s, the fastest speed of the shipped
   envelope sweep with a periodic gait: docs/envelope.md). It then steps to a new value
   ``n`` times, ``n`` uniform in ``command_steps`` (default 1 or 2): the i-th step at a
   wingbeat boundary uniform in the i-th window of ``step_windows`` (default boundaries
   40-60 and 90-110 of the 150-wingbeat episode), to a speed uniform on the part of
   ``speed_range`` at least ``min_change`` (0.25 m/s) away from the current command. The
   command is in the observation (scaled by U_max), and in ``info`` (``speed_command``: the
   command the wingbeat was flown under; ``next_speed_command``: the one observed now;
   ``last_command_change``: the boundary of the latest step, 0 before the first).
2. **Actions are corrections around the gain-scheduled gait**: the shipped sweep's optima
   interpolated at U_cmd (:meth:`flapgym.model.envelope.Envelope.gait_at`, ``how=
   "interpolate"``; :class:`~flapgym.envs.action.ScheduledGaitMap`), with the semantics of
   the ``nominal_gait=`` option of every task: a = 0 flies that gait exactly, each entry moves
   its parameter by at most ``nominal_scale`` of its interval (0.5 for this id: room to reach
   either neighbouring sweep optimum), every action is admissible. So a = 0 every wingbeat is
   the gain-scheduled open loop. Episodes start at x = 0 with v = the scheduled gait's v0.
3. **The reward** charges J and the speed error of each wingbeat:
   ``r = alive_bonus - J_weight s(J / J*(U_cmd)) - speed_weight s(norm(xbar - U_cmd e_x) / speed_scale)``,
   s(c) = c / (1 + c), J the wingbeat's eq-19 objective, xbar = (x(T) - x(0)) f its mean
   velocity (m/s, NED; level flight is commanded, so a climb or sink rate is an error too),
   speed_scale = 0.05 l f_n (monarch 0.031 m/s), J_weight = speed_weight = 0.5. J*(U) is the
   sweep optimum's J flown one wingbeat from its v0 by the env's own simulator, linearly
   interpolated between the sweep speeds. So the optimizer's gait flown at its own sweep
   speed (J = J*, xbar = U) earns exactly 1 - 0.5 s(1) = **0.75 per wingbeat**
   (``info["J_ratio"]`` = 1); every reward lies in [0, 1], so ending an episode never pays.
4. **Episode end**: the flight leaves the envelope (speed at a boundary above ``max_speed``,
   6 l f_n = 3.74 m/s, or altitude or lateral drift from the level path through the start
   above ``max_position_error``, 5 l = 0.305 m), or the simulation fails; truncation after
   :data:`flapgym.envs.CRUISE_EPISODE_STEPS` (150) wingbeats.

Observation: xdot / v_ref (3), the position error (0, y, z) / l from the level path through
the start (3; the task commands a speed, not a place along the path, so the first entry is
0), U_cmd / U_max (1), the previous action (k). See docs/envs.md (MonarchCruise-v0).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from flapgym.envs import CRUISE_EPISODE_STEPS
from flapgym.envs import rewards as R
from flapgym.envs.action import ScheduledGaitMap
from flapgym.envs.options import EnvOptions
from flapgym.envs.task import FlightTask, boundary
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import kin_rows
from flapgym.model.task import TaskSpec

__all__ = ["CruiseTask", "SpeedCommand"]

#: the position error's components the cruise task measures: lateral and vertical
_YZ = np.array([0.0, 1.0, 1.0])


def _number(name: str, v: Any, lo: float = 0.0) -> float:
    ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))
    if not (ok and math.isfinite(float(v)) and float(v) >= lo):
        raise FlapgymValueError(f"{name} must be a finite number >= {lo:g}, got {v!r}")
    return float(v)


class SpeedCommand:
    """The per-episode command schedule of N flights (module docstring, 1): the command now
    ``U`` (N,), the step boundaries ``step_at`` (N, s; -1: none) and their speeds ``step_to``."""

    def __init__(self, speed_range: tuple[float, float], command_steps: tuple[int, int],
                 step_windows: tuple[tuple[int, int], ...], min_change: float):
        self.speed_range, self.command_steps = speed_range, command_steps
        self.step_windows, self.min_change = step_windows, min_change
        self.bind(1)

    def bind(self, num: int) -> None:
        s = max(len(self.step_windows), 1)
        self.U = np.full(num, self.speed_range[0])
        self.step_at = np.full((num, s), -1, dtype=np.int64)
        self.step_to = np.zeros((num, s))
        self.last_change = np.zeros(num, dtype=np.int64)

    def _change(self, rng: np.random.Generator, prev: float) -> float:
        """A speed uniform on the part of speed_range at least min_change from ``prev``."""
        lo, hi = self.speed_range
        m = self.min_change
        left = max(0.0, prev - m - lo)
        right = max(0.0, hi - (prev + m))
        r = rng.uniform(0.0, left + right)
        return lo + r if r < left else prev + m + (r - left)

    def draw(self, rows: np.ndarray, rngs: Sequence[np.random.Generator]) -> None:
        lo, hi = self.speed_range
        n0, n1 = self.command_steps
        for i, rng in zip(rows, rngs):
            u = float(rng.uniform(lo, hi))
            n = int(rng.integers(n0, n1 + 1))
            self.U[i], self.step_at[i], self.step_to[i], self.last_change[i] = u, -1, 0.0, 0
            for j in range(n):
                a, b = self.step_windows[j]
                self.step_at[i, j] = int(rng.integers(a, b + 1))
                u = self._change(rng, u)
                self.step_to[i, j] = u

    def advance(self, rows: np.ndarray, boundary_now: np.ndarray, live: np.ndarray) -> None:
        """Step the rows whose flight just reached a step boundary (and is still in the envelope)."""
        hit = (self.step_at[rows] == boundary_now[:, None]) & live[:, None]
        for j, i in enumerate(rows):
            h = np.flatnonzero(hit[j])
            if h.size:
                self.U[i] = self.step_to[i, h[-1]]
                self.last_change[i] = boundary_now[j]


class CruiseTask(FlightTask):
    """The speed-commanded task (module docstring). Keywords: ``envelope`` (a sweep folder
    of ``flapgym envelope`` or an :class:`~flapgym.model.envelope.Envelope`; None: the one
    shipped for the monarch), ``speed_range`` ((lo, hi) m/s within the sweep's feasible
    speeds; None: all of them, [0, 2.5]), ``command_steps`` ((1, 2)), ``step_windows``
    (((40, 60), (90, 110)) wingbeat boundaries), ``min_change`` (0.25 m/s), ``J_weight``
    (0.5), ``speed_weight`` (0.5), ``speed_scale`` (m/s; None: 0.05 l f_n); every env option as
    well (``nominal_gait`` is refused: the nominal is the schedule's)."""

    reward_terms = R.CRUISE_TERMS

    def __init__(self, spec: Any = None, options: EnvOptions | None = None, *, envelope: Any = None,
                 speed_range: Sequence[float] | None = None, command_steps: Sequence[int] = (1, 2),
                 step_windows: Sequence[Sequence[int]] = ((40, 60), (90, 110)), min_change: float = 0.25,
                 J_weight: float = 0.5, speed_weight: float = 0.5, speed_scale: float | None = None):
        from flapgym.model.envelope import Envelope, load_envelope, shipped_envelope

        if spec is not None:
            raise FlapgymValueError("the cruise task takes its gaits from an envelope sweep (envelope=...), not from "
                                    "task data")
        opt = options if options is not None else EnvOptions()
        if opt.nominal_gait is not None:
            raise FlapgymValueError("nominal_gait: the cruise task's nominal gait is the envelope's gait at the "
                                    "commanded speed; leave nominal_gait unset")
        if envelope is None:
            env = shipped_envelope("monarch")
        elif isinstance(envelope, Envelope):
            env = envelope
        elif isinstance(envelope, (str, Path)):
            env = load_envelope(envelope)
        else:
            raise FlapgymValueError(f"envelope must be a sweep folder or an Envelope, got {type(envelope).__name__}")
        self.envelope = env
        self.schedule = env.schedule(opt.abdomen)
        sp = self.schedule.speeds
        self.U_max = float(sp[-1])
        rows_u, rows_f = env.feasible(True), env.feasible(False)
        first = rows_u[0] if opt.abdomen else rows_f[0]
        spec = TaskSpec(name=f"{env.insect}-cruise", insect=env.insect,
                        gait=env.gait_file(first), gait_fixed_abdomen=env.gait_file(rows_f[0] if rows_f else first),
                        J_ref=float((rows_u or [first])[0]["J"]), J_ref_fixed_abdomen=float((rows_f or [first])[0]["J"]),
                        max_episode_steps=CRUISE_EPISODE_STEPS,
                        description=f"fly at a commanded forward speed in [{sp[0]:g}, {self.U_max:g}] m/s")
        # -- the keywords -------------------------------------------------------------
        if speed_range is None:
            rng_ = (float(sp[0]), self.U_max)
        else:
            try:
                lo, hi = (float(v) for v in speed_range)
            except (TypeError, ValueError):
                raise FlapgymValueError(f"speed_range must be two speeds (m/s), got {speed_range!r}") from None
            if not (sp[0] <= lo <= hi <= self.U_max):
                raise FlapgymValueError(f"speed_range must be two speeds {sp[0]:g} <= lo <= hi <= {self.U_max:g} m/s "
                                        f"(the sweep's periodic gaits), got {speed_range!r}")
            rng_ = (lo, hi)
        try:
            windows = tuple((int(a), int(b)) for a, b in step_windows)
        except (TypeError, ValueError):
            raise FlapgymValueError(f"step_windows must be pairs of wingbeat boundaries, got {step_windows!r}") from None
        last = 0
        for a, b in windows:
            if not (last < a <= b < CRUISE_EPISODE_STEPS):
                raise FlapgymValueError(f"step_windows must be increasing, non-overlapping pairs of boundaries in "
                                        f"[1, {CRUISE_EPISODE_STEPS - 1}], got {step_windows!r}")
            last = b
        try:
            n0, n1 = command_steps
        except (TypeError, ValueError):
            raise FlapgymValueError(f"command_steps must be a pair of integers, got {command_steps!r}") from None
        if not (all(isinstance(x, (int, np.integer)) and not isinstance(x, bool) for x in (n0, n1))
                and 0 <= n0 <= n1 <= len(windows)):
            raise FlapgymValueError(f"command_steps must be two integers 0 <= min <= max <= {len(windows)} "
                                    f"(the step_windows), got {command_steps!r}")
        min_change = _number("min_change", min_change)
        if n1 > 0 and rng_[1] - rng_[0] < 2 * min_change:
            raise FlapgymValueError(f"min_change {min_change:g} m/s leaves no room for a step in speed_range "
                                    f"{rng_}: it must be at most half the range's width, or command_steps (0, 0)")
        self.J_weight = _number("J_weight", J_weight)
        self.speed_weight = _number("speed_weight", speed_weight)
        self.command = SpeedCommand(rng_, (int(n0), int(n1)), windows, min_change)
        super().__init__(spec, opt)
        self.speed_scale = 0.05 * self.v_ref if speed_scale is None else _number("speed_scale", speed_scale, 0.0)
        if self.speed_scale <= 0:
            raise FlapgymValueError(f"speed_scale must be > 0 m/s (or None for 0.05 l f_n), got {speed_scale!r}")
        self.target_step = np.zeros(3)
        self.ref_action = np.zeros(self.map.dim)
        # J*(U): every sweep optimum flown one wingbeat from its v0 by the env's simulator
        from flapgym.sim import Simulator

        P, V = self.map.nominal(sp)
        sim = Simulator(self.insect, opt.model_options(), n_samples=opt.n_samples)
        res = sim.run(kin_rows(P), np.hstack([np.zeros((sp.size, 3)), V]))
        if not bool(res.ok.all()):
            raise FlapgymValueError("the envelope's gaits do not simulate at the env's settings")
        self.J_opt = np.asarray(res.J, dtype=float)

    @property
    def max_episode_steps(self) -> int:
        return CRUISE_EPISODE_STEPS

    def make_action_map(self):
        opt = self.options
        names = opt.action_params if opt.action_params is not None else self.default_action_params()
        return ScheduledGaitMap(self.f_n, names, self.schedule, scale=opt.nominal_scale, abdomen=self.abdomen)

    def bind(self, num: int) -> None:
        super().bind(num)
        self.command.bind(num)

    def J_star(self, speeds: np.ndarray) -> np.ndarray:
        """J*(U) (n,): the env-simulated J of the sweep optima, interpolated at ``speeds``."""
        return self.schedule.J_at(speeds, self.J_opt)

    # -- spaces -----------------------------------------------------------------------
    def observation_bounds(self):
        lo, hi = super().observation_bounds()
        return np.insert(lo, 6, 0.0), np.insert(hi, 6, 1.0)

    def get_observation(self, eng, rows):
        e = eng.x[rows] * _YZ
        raw = np.hstack([eng.v[rows] / self.v_ref, e / self.l, self.command.U[rows, None] / self.U_max,
                         eng.prev_action[rows]])
        lo, hi = eng.obs_bounds()
        obs = np.clip(raw, lo, hi)
        return obs.astype(np.float32), np.any(obs != raw, axis=1)

    # -- episode hooks ----------------------------------------------------------------
    def initialize_episode(self, eng, rows, rngs):
        """The command's draw, then x = 0 and xdot = the scheduled gait's v0 (plus
        ``reset_noise_scale`` v_ref U(-1, 1) on x and z); the previous action is 0."""
        self.command.draw(rows, rngs)
        P, V = self.map.nominal(self.command.U[rows])
        kins = kin_rows(P)
        s = self.reset_noise_scale * self.v_ref
        for j, (i, rng) in enumerate(zip(rows, rngs)):
            noise = rng.uniform(-1.0, 1.0, size=3)
            noise[1] = 0.0
            eng.x[i] = 0.0
            eng.v[i] = V[j] + s * noise
            eng.k[i] = 0
            eng.prev_boundary[i] = boundary(kins[j])
            eng.prev_action[i] = 0.0
        for d in self.disturbances:
            d.initialize_episode(eng, rows, rngs)

    def action_gaits(self, eng, rows, actions):
        return self.map(actions, self.command.U[rows])

    def position_error(self, eng, rows, x_T, dx):
        return x_T * _YZ

    def measure(self, eng, rows, params, kins, x0, v0, wind, res):
        d, raw = super().measure(eng, rows, params, kins, x0, v0, wind, res)
        U = self.command.U[rows].copy()
        xbar = (res.x_T - x0) * params[:, :1]  # the wingbeat's mean velocity (m/s)
        err = xbar - U[:, None] * np.array([1.0, 0.0, 0.0])
        J_star = self.J_star(U)
        ratio = res.J / J_star
        err_norm = np.sqrt(np.sum(err * err, axis=1))
        d.extra.update(J_ratio=ratio, speed_error_norm=err_norm, J_weight=self.J_weight,
                       speed_weight=self.speed_weight, speed_scale=self.speed_scale)
        extra = dict(speed_command=U, speed_error=err[:, 0], climb_rate=-err[:, 2], mean_velocity=xbar,
                     J_ratio=ratio, J_opt=J_star)
        if not bool(res.ok.all()):
            okc = res.ok[:, None]
            extra = {k: np.where(res.ok if v.ndim == 1 else okc, v, np.nan) for k, v in extra.items()}
            extra["speed_command"] = U
            extra["J_opt"] = J_star
        raw.update(extra)
        return d, raw

    def is_success(self, d):
        """In the envelope, periodic (|xdot(T) - xdot(0)| <= success_velocity_tol) and at the
        commanded velocity (norm(xbar - U_cmd e_x) <= 0.01 m/s)."""
        return ~d.ended & (d.dv_norm <= self.success_velocity_tol) & (d.extra["speed_error_norm"] <= 0.01)

    def after_step(self, eng, rows, d, raw, actions):
        super().after_step(eng, rows, d, raw, actions)
        self.command.advance(rows, eng.k[rows], d.ok & ~d.ended)
        raw["next_speed_command"] = self.command.U[rows].copy()
        raw["last_command_change"] = self.command.last_change[rows].copy()
