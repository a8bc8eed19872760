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

__all__ = ["FreeHoverTask", "FreeHoverGustTask", "FreeHoverHardTask", "AngularVelocityKicks", "FREE_TRIM_TASK",
           "MAX_TILT", "SUCCESS_ATTITUDE_TOL", "attitude_angles", "HARD_NOISE", "HARD_VARIATION", "vary_insect"]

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
            return self.run_free(eng, kins, states)
        air = states.copy()
        air[:, 3:6] -= wind
        res = self.run_free(eng, kins, air)
        T = 1.0 / kins[:, L.K_F]
        res.y_T[:, :3] += wind * T[:, None]
        res.y_T[:, 3:6] += wind
        return res

    def run_free(self, eng, kins, states):
        """The free wingbeats of this step's rows: the engine's simulator (one insect)."""
        return eng.sim.run(kins, states)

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


#: the hard regime's sensor noise (standard deviations; ``FreeHoverHardTask`` keywords): position 1 mm,
#: velocity 1 cm/s, attitude 1 deg per thorax axis, angular velocity 0.5 rad/s per thorax axis
HARD_NOISE = {"position_noise": 1e-3, "velocity_noise": 0.01, "attitude_noise": math.radians(1.0), "rate_noise": 0.5}
#: the hard regime's insect variation: masses m_B, m_A, m_R and the wing length each x U(1 - h, 1 + h)
HARD_VARIATION = 0.1


def vary_insect(insect: Any, scale: Sequence[float]) -> Any:
    """``insect`` with m_B, m_A, m_R and the wing length multiplied by ``scale`` (4,). The wing is
    scaled geometrically: its chord polynomials are in ``length_unit``, so scaling ``length_unit``
    and ``l`` alike gives c'(r) = s c(r / s) (area s^2 S, inertia J_R from the new m_R and
    planform, centroid s nu_R); the packed stations, the blade elements and the tolerances' length
    scale (:func:`flapgym.sim.pack_insect`) follow ``l``. The body and abdomen dimensions are
    kept (their inertias follow their masses)."""
    fb, fa, fr, fl = (float(x) for x in scale)
    return dataclasses.replace(insect, m_B=insect.m_B * fb, m_A=insect.m_A * fa, m_R=insect.m_R * fr,
                               l=insect.l * fl, length_unit=insect.length_unit * fl)


class FreeHoverHardTask(FreeHoverGustTask):
    """The hard regime of the free hover (``flapgym/MonarchFreeHoverHard-v0``): the gust task's
    disturbances with the kicks doubled, sensor noise on every observed quantity, and the insect
    varied per episode. Keywords as :class:`FreeHoverGustTask` (defaults ``kick_speed`` (0.04,
    0.2) m/s, ``rate_kick_speed`` (0.4, 2.0) rad/s: twice the gust task's) and:

    - ``position_noise`` (1e-3 m), ``velocity_noise`` (0.01 m/s: 1.6 % of v_ref, about what a 1 mm
      position fix differenced over 1.7 wingbeats gives), ``attitude_noise`` (0.01745 rad = 1 deg)
      and ``rate_noise`` (0.5 rad/s): standard deviations of Gaussian noise on the observed
      position error and velocity (each inertial axis), attitude (the observed R columns are
      those of R exp(hat(n)), n ~ N(0, attitude_noise^2 I) in the thorax frame: a random small
      rotation) and angular velocity (each thorax axis). The previous action, the controller's own
      output, is observed exactly. The noise is drawn once per observation instant (at reset and
      after every wingbeat) from the row's generator and held: :meth:`get_observation`
      (``engine.observe``) returns the same noisy observation however often it is called, so every
      controller (and a residual policy's base) sees the same one;
    - ``insect_variation`` (0.1): at reset each row's insect gets m_B, m_A, m_R and the wing length
      each multiplied by its own U(1 - h, 1 + h) (:func:`vary_insect`), drawn from the row's
      generator after the disturbances; the row flies its own :class:`~flapgym.sim.Simulator`
      (made at reset, kept for the episode) and its energy is charged with its own mass. The trim,
      the action map, the reward's J_trim and the controllers stay those of the nominal insect.
      ``info["insect_scale"]`` holds the row's four factors.

    With every noise 0, ``insect_variation=0`` and the gust task's kick speeds it flies the gust
    task bit for bit from the same seed (no extra draws are made).
    """

    def __init__(self, spec: Any = None, options: Any = None, *, attitude_weight: float = 0.15,
                 attitude_scale: float = 0.1, kicks: Sequence[int] = (1, 3), kick_window: Sequence[int] = (5, 60),
                 kick_speed: Sequence[float] = (0.04, 0.2), rate_kicks: Sequence[int] = (1, 3),
                 rate_kick_window: Sequence[int] = (5, 60), rate_kick_speed: Sequence[float] = (0.4, 2.0),
                 position_noise: float = HARD_NOISE["position_noise"],
                 velocity_noise: float = HARD_NOISE["velocity_noise"],
                 attitude_noise: float = HARD_NOISE["attitude_noise"], rate_noise: float = HARD_NOISE["rate_noise"],
                 insect_variation: float = HARD_VARIATION):
        vals = {"position_noise": (position_noise, "m"), "velocity_noise": (velocity_noise, "m/s"),
                "attitude_noise": (attitude_noise, "rad"), "rate_noise": (rate_noise, "rad/s"),
                "insect_variation": (insect_variation, "fraction")}
        for k, (v, unit) in vals.items():
            ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) and math.isfinite(v)
            hi = 0.5 if k == "insect_variation" else None
            if not ok or v < 0 or (hi is not None and v > hi):
                raise FlapgymValueError(f"{k} must be a finite number {'in [0, 0.5]' if hi else '>= 0'} ({unit}), "
                                        f"got {v!r}")
        self.noise_std = np.array([position_noise, velocity_noise, attitude_noise, rate_noise], dtype=float)
        self.insect_variation = float(insect_variation)
        super().__init__(spec, options, attitude_weight=attitude_weight, attitude_scale=attitude_scale, kicks=kicks,
                         kick_window=kick_window, kick_speed=kick_speed, rate_kicks=rate_kicks,
                         rate_kick_window=rate_kick_window, rate_kick_speed=rate_kick_speed)

    def bind(self, num: int) -> None:
        super().bind(num)
        self.noise = np.zeros((num, 12))  # position (m), velocity (m/s), rotation vector (rad), rate (rad/s)
        self.insect_scale = np.ones((num, 4))
        self.row_sims: list[Any] = [None] * num  # None: the engine's (nominal) simulator
        self._rngs: list[Any] = [None] * num
        self._rows = np.arange(num)

    # -- the varied insect ------------------------------------------------------------
    def row_simulator(self, eng: Any, i: int) -> Any:
        """The simulator row ``i`` flies (its varied insect's, or the engine's)."""
        s = self.row_sims[i]
        return eng.sim if s is None else s

    def flight_mass(self, eng, rows):
        if self.insect_variation == 0.0:
            return eng.mass
        return np.array([self.row_simulator(eng, i).mass for i in rows])

    def before_step(self, eng, rows, rngs):
        self._rows = rows  # the rows run_free flies (fly has no rows argument)
        return super().before_step(eng, rows, rngs)

    def run_free(self, eng, kins, states):
        if self.insect_variation == 0.0:
            return eng.sim.run(kins, states)
        parts = [self.row_simulator(eng, i).run(kins[j:j + 1], states[j:j + 1]) for j, i in enumerate(self._rows)]
        return _stack_runs(parts)

    # -- episode ----------------------------------------------------------------------
    def initialize_episode(self, eng, rows, rngs):
        """As the gust task's; then, per row from its generator, the insect's four factors and the
        first observation's noise."""
        super().initialize_episode(eng, rows, rngs)
        h = self.insect_variation
        from flapgym.sim import Simulator

        for i, rng in zip(rows, rngs):
            self._rngs[i] = rng
            if h > 0.0:
                self.insect_scale[i] = rng.uniform(1.0 - h, 1.0 + h, size=4)
                self.row_sims[i] = Simulator(vary_insect(self.insect, self.insect_scale[i]), self.model_options(),
                                             n_samples=self.options.n_samples)
        self._draw_noise(rows)

    def after_step(self, eng, rows, d, raw, actions):
        super().after_step(eng, rows, d, raw, actions)
        raw["insect_scale"] = self.insect_scale[rows].copy()
        self._draw_noise(rows)

    def _draw_noise(self, rows) -> None:
        """The next observation's noise of each row, from the row's generator (nothing drawn when
        every sigma is 0)."""
        if not np.any(self.noise_std):
            return
        sig = np.repeat(self.noise_std, 3)
        for i in rows:
            self.noise[i] = sig * self._rngs[i].standard_normal(12)

    # -- observation ------------------------------------------------------------------
    def get_observation(self, eng, rows):
        """The free hover's observation of the noisy state: position error + n_x, velocity + n_v,
        R exp(hat(n_R)), W + n_W (the held draws); the previous action exact."""
        if not np.any(self.noise_std):
            return super().get_observation(eng, rows)
        from flapgym.physics.so3 import expm_so3

        nz = self.noise[rows]
        e = eng.x[rows] - eng.k[rows, None] * self.target_step + nz[:, 0:3]
        E = expm_so3(nz[:, 6:9])
        # elementwise sums, not BLAS: a row's numbers must not depend on the batch (vector env = sync)
        Rr = np.sum(self.R[rows][:, :, :, None] * E[:, None, :, :], axis=2)
        raw = np.hstack([(eng.v[rows] + nz[:, 3:6]) / self.v_ref, e / self.l, Rr[:, :, 0], Rr[:, :, 1],
                         (self.W[rows] + nz[:, 9:12]) / self.rate_unit, eng.prev_action[rows]])
        lo, hi = eng.obs_bounds()
        obs = np.clip(raw, lo, hi)
        return obs.astype(np.float32), np.any(obs != raw, axis=1)


def _stack_runs(parts: Sequence[Any]) -> Any:
    """One :class:`~flapgym.sim.RunResult` of the rows of one-row results ``parts`` (in order)."""
    from flapgym.sim import RunResult

    p0 = parts[0]
    cat = {k: np.concatenate([getattr(p, k) for p in parts]) for k in
           ("y_T", "J", "energy_integral", "torque_integral", "mean_power", "mean_energy", "status", "ok", "nfev",
            "n_steps", "n_rejected")}
    y = cat["y_T"]
    return RunResult._fast(x_T=y[:, :3], v_T=y[:, 3:6], periods=p0.periods, n_samples=p0.n_samples, t=None, y=None,
                           outputs=None, **cat)
