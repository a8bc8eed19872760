"""Free-flight hover: the thorax's attitude is state, so the insect can tumble.

``gymnasium.make("flapgym/MonarchFreeHover-v0")`` (and ``flapgym/MonarchFreeHoverGust-v0``)
is the flight env of :class:`flapgym.envs.flight.FlightEnv` on a :class:`FreeHoverTask`: one
step is one wingbeat of the free thorax (``ModelOptions(body="free")``, docs/model.md, Free
thorax; the thorax unactuated, its attitude R and angular velocity W integrated with the rest).
It differs from the prescribed hover (:class:`~flapgym.envs.task.FlightTask`) in:

1. **Trim and actions.** Actions are bounded corrections around the shipped free hover trim
   (``nominal_gait`` None: ``monarch-hover-free-optimized``, fixed abdomen
   ``monarch-hover-free-fixed-abdomen-optimized``, ``flapgym/data/gaits/optimized/``), which
   carries its periodic orbit (R0, omega0, v0, thorax row). The correction set is the 18
   symmetric parameters (16 with ``abdomen=False``) followed by the four left-right wing
   differences ``dphi_m``, ``dphi_0``, ``dtheta_0``, ``dpsi_0`` (the lateral control; each
   wing saturated into the bounds, :mod:`flapgym.envs.action`). a = 0 flies the trim, and
   from the orbit's state it stays on the orbit.
2. **Observation** (float32): xdot / v_ref (3), position error / l (3), the first two
   columns of R (the thorax's x and y axes in inertial NED coordinates, 6), W / (2 pi f_n)
   (thorax frame, 3), the previous action (k).
3. **Reward** ``alive + energy + velocity + position + attitude + continuity + termination``:
   ``reward_energy = -energy_weight s(J / J_trim)`` with J eq 19 of the wingbeat (both its
   terms; the energy detrended as every flight task's) and J_trim the trim's J flown from its
   orbit at the env's tolerance; ``reward_attitude = -attitude_weight s(angle / attitude_scale)``
   with angle the rotation angle of R0^T R(T) (rad; defaults 0.15 and 0.1 rad); velocity,
   position, continuity and termination as every flight task's. So a = 0 from the orbit earns
   ``alive_bonus - energy_weight / 2`` = 0.85 per wingbeat (the other terms vanish on the orbit).
4. **Termination**: the tilt, the angle between the gravity direction in the thorax frame and
   the trim's (R^T e_z against R0^T e_z; yaw about the vertical does not count), passes 90 deg
   (``info["tumbled"]``), the wingbeat leaves the envelope, or the simulation fails.
5. **Success** (``info["is_success"]``): as every flight task's and the attitude within 5 deg
   of the trim's.

Reset: x = 0, R = R0, W = omega0, xdot = the trim's v0 plus ``reset_noise_scale`` v_ref
U(-1, 1) on x and z (default 0.05, as the other flight ids; 0 starts on the orbit).

Wind (gusts) with the free thorax: the wingbeat is flown from the air-relative velocity and
shifted back (x + w T, xdot + w), exact for the motion because no force depends on position;
the energy term charges the air-relative run's integral (the inertial one's frame change of
:meth:`flapgym.sim.Simulator.run` needs body-relative positions periodic in time, which a
tumbling thorax's are not).

:class:`FreeHoverGustTask` adds velocity kicks (:class:`~flapgym.envs.gust.VelocityKicks`),
angular-velocity kicks (:class:`AngularVelocityKicks`) and the AR(1) gusts of
:class:`~flapgym.envs.disturbances.Wind`; its defaults and their meaning are in its docstring.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Sequence

import numpy as np

from flapgym.envs import GUST_EPISODE_STEPS
from flapgym.envs import rewards as R
from flapgym.envs.action import ACTION_PARAMS, ACTION_PARAMS_NO_ABDOMEN
from flapgym.envs.gust import VelocityKicks, optimizer_gait
from flapgym.envs.task import FlightTask, boundary
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import DIFF_NAMES
from flapgym.physics import layout as L

__all__ = ["FreeHoverTask", "FreeHoverGustTask", "AngularVelocityKicks", "FREE_TRIM_TASK", "MAX_TILT",
           "SUCCESS_ATTITUDE_TOL", "attitude_angles"]

#: the shipped trims' task name (``optimizer_gait(FREE_TRIM_TASK, abdomen)``)
FREE_TRIM_TASK = "monarch-hover-free"
#: the tilt past which an episode terminates (rad)
MAX_TILT = math.pi / 2
#: the attitude error a successful wingbeat ends within (rad, 5 deg)
SUCCESS_ATTITUDE_TOL = math.radians(5.0)
#: the observation's bound on |W| / (2 pi f_n) (a tumble ends the episode long before)
_RATE_BOUND = 20.0


def attitude_angles(R0: np.ndarray, Rs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rotation angle of R0^T R, tilt) in rad for attitudes ``Rs`` (n, 3, 3) against ``R0``
    (3, 3): the tilt is the angle between the gravity direction in the thorax frame, R^T e_z
    (the third row of R), and R0's."""
    # elementwise sums, not BLAS: a row's numbers must not depend on the batch (vector env = sync)
    c = np.clip((np.sum(Rs * R0, axis=(1, 2)) - 1.0) / 2.0, -1.0, 1.0)  # trace(R0^T R) = sum R0_ij R_ij
    ct = np.clip(np.sum(Rs[:, 2, :] * R0[2, :], axis=1), -1.0, 1.0)
    return np.arccos(c), np.arccos(ct)


def energy_J(d: R.StepData) -> np.ndarray:
    """-energy_weight s(J / J_trim): eq 19's J of the wingbeat (energy detrended) over the trim's."""
    J = R.W_ENERGY * np.abs(d.energy_integral_reward) + R.W_TORQUE * np.abs(d.torque_integral)
    return -d.cfg.energy_weight * R.sat(J / d.J_scale)


def attitude(d: R.StepData) -> np.ndarray:
    x = d.extra
    return -x["attitude_weight"] * R.sat(x["attitude_error"] / x["attitude_scale"])


_TERMS = {t.name: t for t in R.TERMS}
#: the free hover's reward terms, in summation order
FREE_TERMS: tuple[R.Term, ...] = (
    _TERMS["reward_alive"],
    R.Term("reward_energy", "energy_weight", "-energy_weight s(J / J_trim), J = 1e4 abs(int E dt + m g dz T / 2)"
           " + 1e3 abs(int norm(tau) dt)", energy_J),
    _TERMS["reward_velocity"],
    _TERMS["reward_position"],
    R.Term("reward_attitude", None, "-attitude_weight s(angle(R0^T R(T)) / attitude_scale) (task keywords, "
           "0.15 and 0.1 rad)", attitude),
    _TERMS["reward_continuity"],
    _TERMS["reward_termination"],
)


class FreeHoverTask(FlightTask):
    """Hover with the free thorax (module docstring). Keywords: ``attitude_weight`` (0.15) and
    ``attitude_scale`` (0.1 rad) of the attitude term; every env option as well
    (``nominal_gait`` None: the shipped free trim; it must carry its orbit)."""

    default_spec = "monarch-hover"
    reward_terms = FREE_TERMS

    def __init__(self, spec: Any = None, options: Any = None, *, attitude_weight: float = 0.15,
                 attitude_scale: float = 0.1):
        for k, v, lo in (("attitude_weight", attitude_weight, 0.0), ("attitude_scale", attitude_scale, None)):
            ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) and math.isfinite(v)
            if not ok or (v < 0 if lo is not None else v <= 0):
                raise FlapgymValueError(f"{k} must be a finite number {'>= 0' if lo is not None else '> 0 (rad)'}, "
                                        f"got {v!r}")
        self.attitude_weight, self.attitude_scale = float(attitude_weight), float(attitude_scale)
        super().__init__(spec, options)
        if self.insect.name != "monarch":
            raise FlapgymValueError(f"the free hover is defined for the monarch (its shipped trim), got task "
                                    f"{self.name!r} ({self.insect.name})")
        trim = self.map.nominal
        if trim.orbit is None:
            raise FlapgymValueError(f"nominal_gait {trim.name!r} has no free orbit (orbit: R0, omega0); the free hover "
                                    f"flies a trim found by flapgym optimize --body free")
        if self.options.body_rate_frame != trim.orbit.body_rate_frame:
            raise FlapgymValueError(f"body_rate_frame must be the trim's ({trim.orbit.body_rate_frame!r}), got "
                                    f"{self.options.body_rate_frame!r}")
        self.ref_gait = trim
        self.ref_boundary = boundary(trim.kin())
        self.ref_action = self.map.to_action(trim)
        self.R0 = np.asarray(trim.orbit.R0, dtype=float).reshape(3, 3)
        self.W0 = np.asarray(trim.orbit.omega0, dtype=float)
        self.rate_unit = 2.0 * math.pi * self.f_n  # rad/s, the observation's angular velocity unit
        self._J_trim: float | None = None

    # -- construction -------------------------------------------------------------------
    def default_action_params(self):
        return (ACTION_PARAMS if self.abdomen else ACTION_PARAMS_NO_ABDOMEN) + DIFF_NAMES

    def make_action_map(self):
        if self.options.nominal_gait is None:
            self.options = dataclasses.replace(self.options, nominal_gait=optimizer_gait(FREE_TRIM_TASK, self.abdomen))
        return super().make_action_map()

    def model_options(self):
        orb = self.map.nominal.orbit
        return dataclasses.replace(self.options.model_options(), body="free", thorax_row=orb.thorax_row)

    def bind(self, num: int) -> None:
        super().bind(num)
        self.R = np.tile(self.R0, (num, 1, 1))
        self.W = np.tile(self.W0, (num, 1))

    def J_trim(self, eng: Any) -> float:
        """The trim's J (eq 19, energy detrended as the reward's) flown from its orbit by ``eng``'s simulator."""
        if self._J_trim is None:
            g = self.ref_gait
            y0 = np.r_[np.zeros(3), g.v0, self.R0.ravel(), self.W0, np.zeros(3)]
            res = eng.sim.run(g.kin(), y0)
            if not res.ok[0]:
                raise FlapgymValueError(f"nominal_gait {g.name!r}: its orbit's wingbeat failed to simulate")
            dz = res.x_T[0, 2] - self.target_step[2]
            eint = res.energy_integral[0] + eng.mass * 9.81 * dz / g.f / 2 if self.cfg.detrend_energy \
                else res.energy_integral[0]
            self._J_trim = float(R.W_ENERGY * abs(eint) + R.W_TORQUE * abs(res.torque_integral[0]))
        return self._J_trim

    # -- spaces -------------------------------------------------------------------------
    def observation_bounds(self):
        lo, hi = super().observation_bounds()
        k = self.map.dim
        extra = np.r_[np.full(6, 1.0 + 1e-6), np.full(3, _RATE_BOUND)].astype(np.float32)
        hi = np.concatenate([hi[:6], extra, hi[6:]]).astype(np.float32)
        assert hi.size == 15 + k
        return -hi, hi

    def get_observation(self, eng, rows):
        e = eng.x[rows] - eng.k[rows, None] * self.target_step
        Rr = self.R[rows]
        raw = np.hstack([eng.v[rows] / self.v_ref, e / self.l, Rr[:, :, 0], Rr[:, :, 1], self.W[rows] / self.rate_unit,
                         eng.prev_action[rows]])
        lo, hi = eng.obs_bounds()
        obs = np.clip(raw, lo, hi)
        return obs.astype(np.float32), np.any(obs != raw, axis=1)

    # -- episode ------------------------------------------------------------------------
    def initialize_episode(self, eng, rows, rngs):
        """As every flight task's (x = 0, xdot = v0 + noise on x and z), with R = R0, W = omega0."""
        super().initialize_episode(eng, rows, rngs)
        self.R[rows] = self.R0
        self.W[rows] = self.W0

    def sim_states(self, eng, rows, x0, v0):
        n = x0.shape[0]
        return np.hstack([x0, v0, self.R[rows].reshape(n, 9), self.W[rows], np.zeros((n, 3))])

    def fly(self, eng, kins, states, wind):
        """The free wingbeat; with wind, flown from the air-relative velocity and shifted back
        (module docstring)."""
        if wind is None:
            return eng.sim.run(kins, states)
        air = states.copy()
        air[:, 3:6] -= wind
        res = eng.sim.run(kins, air)
        T = 1.0 / kins[:, L.K_F]
        res.y_T[:, :3] += wind * T[:, None]
        res.y_T[:, 3:6] += wind
        return res

    def measure(self, eng, rows, params, kins, x0, v0, wind, res):
        self.J_scale = self.J_trim(eng)
        d, raw = super().measure(eng, rows, params, kins, x0, v0, wind, res)
        from flapgym.sim.free import state_parts

        p = state_parts(res.y_T)
        att, tilt = attitude_angles(self.R0, p["R"])
        tumbled = d.ok & (tilt > MAX_TILT)
        d.ended = d.ended | tumbled
        d.extra.update(R=p["R"], W=p["omega"], attitude_error=np.where(d.ok, att, 0.0), tilt=tilt,
                       attitude_weight=self.attitude_weight, attitude_scale=self.attitude_scale)
        okc = d.ok[:, None]
        raw.update(attitude_error=np.where(d.ok, att, np.nan), tilt=np.where(d.ok, tilt, np.nan),
                   omega=np.where(okc, p["omega"], np.nan), tumbled=tumbled)
        return d, raw

    def is_success(self, d):
        return super().is_success(d) & (d.extra["attitude_error"] <= SUCCESS_ATTITUDE_TOL)

    def after_step(self, eng, rows, d, raw, actions):
        """The end attitude and rate start the next wingbeat (failed rows keep theirs), then as
        every flight task (position, velocity, the disturbances)."""
        okc = d.ok[:, None]
        self.R[rows] = np.where(okc[:, :, None], d.extra["R"], self.R[rows])
        self.W[rows] = np.where(okc, d.extra["W"], self.W[rows])
        super().after_step(eng, rows, d, raw, actions)


class AngularVelocityKicks(VelocityKicks):
    """Kicks of the thorax's angular velocity W: ``kicks`` (min, max) per episode at distinct
    wingbeat boundaries in ``kick_window``, each of magnitude uniform in ``kick_speed`` (rad/s)
    about a uniformly random axis (thorax frame), applied after the wingbeat that ends at the
    boundary, as :class:`~flapgym.envs.gust.VelocityKicks`."""

    def directions(self, rng, n: int) -> np.ndarray:
        """``n`` uniformly random unit axes (n, 3), thorax frame."""
        axis = rng.standard_normal((n, 3))
        return axis / np.linalg.norm(axis, axis=1, keepdims=True)

    def after_step(self, engine, rows, data) -> None:
        hit = (self.kick_at[rows] == engine.k[rows][:, None]) & ~data.ended[:, None]
        kick = np.einsum("nj,njc->nc", hit.astype(float), self.kick_dv[rows])
        engine.task.W[rows] += kick
        self.applied[rows] = kick


class FreeHoverGustTask(FreeHoverTask):
    """:class:`FreeHoverTask` under disturbances (``flapgym/MonarchFreeHoverGust-v0``), episodes of
    :data:`flapgym.envs.GUST_EPISODE_STEPS` (120) wingbeats. Keywords and defaults (monarch,
    wingbeat T = 0.085 s, v_ref = 0.62 m/s, hover airspeed 0.25 m/s):

    - ``kicks`` (1, 3), ``kick_window`` (5, 60), ``kick_speed`` (0.02, 0.1) m/s: velocity kicks in
      the x-z plane (3-16 % of v_ref; 0.1 m/s is 40 % of the hover's airspeed);
    - ``rate_kicks`` (1, 3), ``rate_kick_window`` (5, 60), ``rate_kick_speed`` (0.2, 1.0) rad/s:
      angular-velocity kicks about random axes (1 rad/s, unopposed, turns the thorax 4.9 deg in a
      wingbeat; the trim's own pitch rate at the boundary is 7 rad/s);
    - the ids' options (:data:`flapgym.envs.GUST_DEFAULTS`): AR(1) gusts sigma = 0.5 mm/s on x and
      z at rho = 0.9 per wingbeat (correlation time 0.8 s), no reset noise.
    """

    def __init__(self, spec: Any = None, options: Any = None, *, attitude_weight: float = 0.15,
                 attitude_scale: float = 0.1, kicks: Sequence[int] = (1, 3), kick_window: Sequence[int] = (5, 60),
                 kick_speed: Sequence[float] = (0.02, 0.1), rate_kicks: Sequence[int] = (1, 3),
                 rate_kick_window: Sequence[int] = (5, 60), rate_kick_speed: Sequence[float] = (0.2, 1.0)):
        self.kick = VelocityKicks(kicks, kick_window, kick_speed)
        try:
            self.rate_kick = AngularVelocityKicks(rate_kicks, rate_kick_window, rate_kick_speed)
        except FlapgymValueError as e:  # name the keyword as the user typed it
            raise FlapgymValueError("rate_" + str(e).replace("(m/s)", "(rad/s)")) from None
        super().__init__(spec, options, attitude_weight=attitude_weight, attitude_scale=attitude_scale)
        for name, k in (("kick_window", self.kick), ("rate_kick_window", self.rate_kick)):
            if k.kick_window[1] >= self.max_episode_steps:
                raise FlapgymValueError(f"{name} {k.kick_window} reaches past the episode: its last boundary must be "
                                        f"at most {self.max_episode_steps - 1}")

    @property
    def max_episode_steps(self) -> int:
        return GUST_EPISODE_STEPS

    def make_disturbances(self):
        return list(super().make_disturbances()) + [self.kick, self.rate_kick]

    def after_step(self, eng, rows, d, raw, actions):
        super().after_step(eng, rows, d, raw, actions)
        raw["kick"] = self.kick.applied[rows].copy()
        raw["rate_kick"] = self.rate_kick.applied[rows].copy()
        raw["last_kick_wingbeat"] = np.maximum(self.kick.last_kick[rows], self.rate_kick.last_kick[rows])
