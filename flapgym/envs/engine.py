"""The task layer: reset distribution, one-wingbeat step, reward and termination for N flights.

:class:`FlightEngine` holds N independent flights of one :class:`~flapgym.envs.tasks.Task`
and steps them together: the actions become gaits (:class:`~flapgym.envs.action.GaitMap`),
the simulator flies one wingbeat of each (one call of the compiled driver,
:func:`flapgym.sim.core.run_wingbeats` for N = 1, the multi-threaded
:func:`flapgym.sim.core.run_batch` for N > 1; both run the same per-row code, so a
row's numbers do not depend on N), and the results become observations, rewards
and termination flags with numpy over the batch. The Gymnasium classes
(:mod:`flapgym.envs.flight`, :mod:`flapgym.envs.vector`) only adapt this to their APIs.

Wind. A wind velocity w (m/s, NED, constant within a wingbeat) is added to the air
velocity: the aerodynamic forces see xdot - w. Because the equations of motion do
not depend on position, flying in wind is the simulator's wind-free flight in the
frame moving with the air (u = xdot - w), shifted back: x(t) = x_u(t) + w t,
xdot = u + w. Joint torques are unchanged by the constant-velocity shift; the
energy of eq 20 is the ground-frame energy, E = E_u + w . p_u + m |w|^2 / 2 - m g w_z t
(p_u the linear momentum in the air frame), whose integral over a wingbeat is
exactly ``int E_u dt + m w . (x_u(T) - x_u(0)) + m |w|^2 T / 2 - m g w_z T^2 / 2``
because the body-relative part positions are T-periodic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from flapgym.envs.action import ACTION_PARAMS, ACTION_PARAMS_NO_ABDOMEN, GaitMap, kin_rows
from flapgym.envs.tasks import Task, load_task
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import load_gait
from flapgym.model.insect import load_insect
from flapgym.physics import layout as L
from flapgym.physics.kinematics import angles
from flapgym.sim.core import S_EINT, S_LEN, S_MEANP, S_STATUS, S_TINT, run_batch, run_wingbeats
from flapgym.sim.models import MODEL_PRESCRIBED
from flapgym.sim.simulate import W1, W2, ModelOptions, _atol, pack_insect

__all__ = ["FlightEngine", "RewardConfig", "Envelope", "REWARD_TERMS", "DEFAULT_SIM_RTOL", "DEFAULT_N_SAMPLES"]

G = 9.81
#: Integrator tolerance the environments use by default (the paper's reference runs at 2e-7):
#: J within 0.1% of the 1001-sample, rtol 2e-7 reference (tests/envs/test_accuracy.py).
DEFAULT_SIM_RTOL = 1e-6
#: Samples per wingbeat for the objective's trapezoid (the reference uses 1001).
DEFAULT_N_SAMPLES = 101
#: info keys of the reward terms, in the order they are summed.
REWARD_TERMS = (
    "reward_alive", "reward_energy", "reward_torque", "reward_velocity",
    "reward_position", "reward_continuity", "reward_termination",
)
# angles(kin, t) tuple positions of the values and rates compared at a wingbeat boundary
_ANGLE_IDX = (0, 3, 6, 9, 12)
_RATE_IDX = (1, 4, 7, 10, 13)
ANGLE_NAMES = ("beta", "phi", "theta", "psi", "theta_B", "theta_A")
RATE_NAMES = ("phi_dot", "theta_dot", "psi_dot", "theta_B_dot", "theta_A_dot")


@dataclass(frozen=True)
class RewardConfig:
    """Reward weights and scales; see the env docstring (Rewards) for the formula.

    Every cost c >= 0 enters through the saturation s(c) = c / (1 + c) in [0, 1), so with
    ``alive_bonus >= energy + torque + velocity + position + continuity`` weights
    every wingbeat's reward lies in [0, alive_bonus]: ending an episode (no reward
    afterwards) never pays better than flying on.
    """

    alive_bonus: float = 1.0
    # J carries 0.6 of the weight: with 0.2 each, a gait 15% above the optimum lost only
    # ~0.013 per wingbeat and SAC agents stalled 13-22% above it
    energy_weight: float = 0.3
    torque_weight: float = 0.3
    velocity_weight: float = 0.15
    position_weight: float = 0.15
    continuity_weight: float = 0.1
    termination_penalty: float = 0.0
    velocity_scale: float | None = None  # m/s; None: 0.05 l f_n (monarch 0.031 m/s)
    position_scale: float | None = None  # m; None: 0.25 l (monarch 0.015 m)
    position_far_scale: float | None = None  # m; None: 2.5 l (monarch 0.15 m)
    angle_scale: float = 0.05  # rad; rates are scaled by 2 pi f_n angle_scale
    # the energy term sees int E dt + m g (dz - x_f,z) T / 2: the potential energy's linear trend
    # over a wingbeat that misses the task's vertical displacement is taken out, so sinking
    # does not lower the energy cost (see the env docstring, Rewards)
    detrend_energy: bool = True

    def __post_init__(self) -> None:
        for k in ("alive_bonus", "energy_weight", "torque_weight", "velocity_weight", "position_weight",
                  "continuity_weight", "termination_penalty", "angle_scale"):
            v = getattr(self, k)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise FlapgymValueError(f"{k} must be a finite number >= 0, got {v!r}")
        for k in ("velocity_scale", "position_scale", "position_far_scale"):
            v = getattr(self, k)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise FlapgymValueError(f"{k} must be > 0 (or None for the default), got {v!r}")
        if self.angle_scale <= 0:
            raise FlapgymValueError(f"angle_scale must be > 0, got {self.angle_scale!r}")
        if not isinstance(self.detrend_energy, bool):
            raise FlapgymValueError(f"detrend_energy must be True or False, got {self.detrend_energy!r}")


@dataclass(frozen=True)
class Envelope:
    """Flight envelope: an episode terminates when a wingbeat ends outside it.

    ``max_speed`` (m/s, |xdot| at the wingbeat boundary; None: 6 l f_n) and
    ``max_position_error`` (m, |x - target path|; None: 5 l).
    """

    max_speed: float | None = None
    max_position_error: float | None = None


def _sat(c: np.ndarray) -> np.ndarray:
    return c / (1.0 + c)


def _norm(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.sum(a * a, axis=1))


class FlightEngine:
    """N flights of one task, stepped one wingbeat at a time.

    ``mode="flight"``: the state (x, xdot) carries over between wingbeats, the
    kinematic phase restarts each wingbeat. ``mode="gait"``: one-shot; the action
    also sets v0 and the episode is that single wingbeat (the optimizer's problem).
    """

    def __init__(
        self,
        task: Task | str,
        num: int = 1,
        *,
        mode: str = "flight",
        abdomen: bool = True,
        action_params: Sequence[str] | None = None,
        reward: RewardConfig = RewardConfig(),
        envelope: Envelope = Envelope(),
        reset_noise_scale: float = 0.05,
        body_rate_frame: str = "paper",
        wing_centroid: str = "paper",
        sim_rtol: float = DEFAULT_SIM_RTOL,
        n_samples: int = DEFAULT_N_SAMPLES,
        wind: Sequence[float] = (0.0, 0.0, 0.0),
        gust_std: float | Sequence[float] = 0.0,
        gust_correlation: float = 0.9,
    ):
        if mode not in ("flight", "gait"):
            raise FlapgymValueError(f"mode must be 'flight' or 'gait', got {mode!r}")
        if not isinstance(abdomen, (bool, np.bool_)):
            raise FlapgymValueError(f"abdomen must be True or False, got {abdomen!r}")
        self.task = load_task(task)
        self.num = int(num)
        if self.num < 1:
            raise FlapgymValueError(f"num must be >= 1, got {num!r}")
        self.mode = mode
        self.abdomen = bool(abdomen)
        self.reward_cfg = reward
        self.insect = load_insect(self.task.insect)
        self.f_n = self.insect.f_n
        self.l = self.insect.l
        self.v_ref = self.l * self.f_n  # m/s, the observation's velocity unit
        self.ref_gait = load_gait(self.task.reference_gait(self.abdomen))
        if not self.abdomen:
            self.ref_gait = self.ref_gait.without_abdomen()
        if action_params is None:
            action_params = ACTION_PARAMS if self.abdomen else ACTION_PARAMS_NO_ABDOMEN
            if mode == "gait":
                action_params = tuple(action_params) + ("v0_x", "v0_y", "v0_z")
        self.map = GaitMap(self.f_n, action_params, self.ref_gait, abdomen=self.abdomen)
        self.J_scale = self.task.J_scale(self.abdomen)
        self.x_f = np.asarray(self.task.x_f, dtype=float)
        self.velocity_scale = reward.velocity_scale or 0.05 * self.v_ref
        self.position_scale = reward.position_scale or 0.25 * self.l
        self.position_far_scale = reward.position_far_scale or 2.5 * self.l
        self.rate_scale = 2.0 * math.pi * self.f_n * reward.angle_scale
        self.max_speed = envelope.max_speed or 6.0 * self.v_ref
        self.max_position_error = envelope.max_position_error or 5.0 * self.l
        if not (math.isfinite(reset_noise_scale) and reset_noise_scale >= 0):
            raise FlapgymValueError(f"reset_noise_scale must be >= 0, got {reset_noise_scale!r}")
        self.reset_noise_scale = float(reset_noise_scale)
        self.wind_mean = np.asarray(wind, dtype=float)
        if self.wind_mean.shape != (3,) or not np.all(np.isfinite(self.wind_mean)):
            raise FlapgymValueError(f"wind must be 3 finite numbers (m/s, NED), got {wind!r}")
        gs = np.asarray(gust_std, dtype=float)
        self.gust_std = np.array([gs, 0.0, gs]) if gs.ndim == 0 else gs
        if self.gust_std.shape != (3,) or not np.all(np.isfinite(self.gust_std)) or np.any(self.gust_std < 0):
            raise FlapgymValueError(f"gust_std must be >= 0 (m/s; one number for x and z, or 3), got {gust_std!r}")
        if not (0.0 <= gust_correlation < 1.0):
            raise FlapgymValueError(f"gust_correlation must be in [0, 1), got {gust_correlation!r}")
        self.gust_correlation = float(gust_correlation)
        self.has_wind = bool(np.any(self.wind_mean != 0) or np.any(self.gust_std != 0))
        if not (isinstance(n_samples, (int, np.integer)) and n_samples >= 3):
            raise FlapgymValueError(f"n_samples must be an integer >= 3, got {n_samples!r}")
        self.n_samples = int(n_samples)
        self.options = ModelOptions(body_rate_frame=body_rate_frame, wing_centroid=wing_centroid).tight(float(sim_rtol))
        self.ins = pack_insect(self.insect, self.options)
        self.atol = _atol(self.ins, self.options)
        self.atols = np.ascontiguousarray(np.tile(self.atol, (self.num, 1)))
        self.mass = float(self.ins[L.I_M])
        # single-row buffers for run_wingbeats
        self._t = np.empty(self.n_samples)
        self._y = np.empty((self.n_samples, 6))
        self._o = np.empty((self.n_samples, L.O_LEN))
        # state
        n = self.num
        self.x = np.zeros((n, 3))
        self.v = np.zeros((n, 3))
        self.k = np.zeros(n, dtype=np.int64)
        self.gust = np.zeros((n, 3))
        ref_kin = self.ref_gait.kin()
        self.ref_boundary = self._boundary(ref_kin)
        self.ref_action = self.map.to_action(self.ref_gait)
        self.prev_boundary = np.tile(self.ref_boundary, (n, 1))
        self.prev_action = np.tile(self.ref_action, (n, 1))
        self.last_kins = np.tile(ref_kin, (n, 1))
        self.last_y0 = np.zeros((n, 6))
        self.last_wind = np.zeros((n, 3))

    # -- spaces -----------------------------------------------------------------------
    @property
    def action_dim(self) -> int:
        return self.map.dim

    @property
    def obs_dim(self) -> int:
        return 1 if self.mode == "gait" else 6 + self.action_dim

    def obs_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        b = getattr(self, "_obs_bounds", None)
        if b is None:
            b = self._obs_bounds = self._make_obs_bounds()
        return b

    def _make_obs_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        if self.mode == "gait":
            return np.zeros(1, np.float32), np.ones(1, np.float32)
        hi = np.concatenate([
            np.full(3, 2.0 * self.max_speed / self.v_ref),
            np.full(3, 2.0 * self.max_position_error / self.l),
            np.ones(self.action_dim),
        ]).astype(np.float32)
        return -hi, hi

    # -- reset ------------------------------------------------------------------------
    def reset_rows(self, rows: Sequence[int], rngs: Sequence[np.random.Generator]) -> np.ndarray:
        """Reset the given rows (each with its own generator); returns their observations."""
        v0 = np.asarray(self.ref_gait.v0, dtype=float)
        s = self.reset_noise_scale * self.v_ref
        for i, rng in zip(rows, rngs):
            noise = rng.uniform(-1.0, 1.0, size=3)
            noise[1] = 0.0  # symmetric flight: no lateral velocity
            self.x[i] = 0.0
            self.v[i] = v0 + s * noise
            self.k[i] = 0
            self.prev_boundary[i] = self.ref_boundary
            self.prev_action[i] = self.ref_action
            if np.any(self.gust_std != 0):
                self.gust[i] = self.gust_std * rng.standard_normal(3)
            else:
                self.gust[i] = 0.0
        return self.observe(np.asarray(rows, dtype=np.int64))[0]

    def observe(self, rows: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Observations (n, obs_dim) float32 of the rows (all by default) and per-row flags
        whether any entry was clipped to the observation bounds."""
        rows = np.arange(self.num) if rows is None else np.asarray(rows, dtype=np.int64)
        if self.mode == "gait":
            return np.zeros((rows.size, 1), np.float32), np.zeros(rows.size, bool)
        e = self.x[rows] - self.k[rows, None] * self.x_f
        raw = np.hstack([self.v[rows] / self.v_ref, e / self.l, self.prev_action[rows]])
        lo, hi = self.obs_bounds()
        obs = np.clip(raw, lo, hi)
        return obs.astype(np.float32), np.any(obs != raw, axis=1)

    # -- step -------------------------------------------------------------------------
    def _boundary(self, kin: np.ndarray) -> np.ndarray:
        """beta, the five angles and their rates at phase 0. The kinematics are T-periodic
        (psi_N is an integer), so these are also the values at the end of a wingbeat of
        this gait: a gait change's jump is boundary(new) - boundary(previous)."""
        a = angles(kin, 0.0)
        return np.array([kin[L.K_BETA]] + [a[j] for j in _ANGLE_IDX] + [a[j] for j in _RATE_IDX])

    def _simulate(self, kins: np.ndarray, y0s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = kins.shape[0]
        y_end = np.empty((n, 6))
        scal = np.empty((n, S_LEN))
        rtol, ms = self.options.rtol, self.options.max_steps
        if n == 1:
            T = 1.0 / kins[0, L.K_F]
            run_wingbeats(MODEL_PRESCRIBED, kins[0], self.ins, y0s[0], T, 1, self.n_samples, rtol,
                          self.atol, T / 40.0, ms, W1, W2, True, self._t, self._y, self._o,
                          y_end[0], scal[0])
        else:
            h0s = (1.0 / kins[:, L.K_F]) / 40.0
            run_batch(MODEL_PRESCRIBED, kins, self.ins, y0s, 1, self.n_samples, rtol,
                      self.atols[:n], h0s, ms, W1, W2, True, y_end, scal)
        return y_end, scal

    def step(self, actions: np.ndarray, rows: np.ndarray | None = None,
             rngs: Sequence[np.random.Generator] | None = None) -> dict[str, Any]:
        """One wingbeat of the given rows (all by default). ``actions`` (n, k) float64,
        already finite and in [-1, 1]; ``rngs`` one generator per row (gusts).

        Returns a dict of arrays with a leading n axis: ``obs``, ``reward``,
        ``terminated`` and ``info`` (a dict of arrays).
        """
        rows = np.arange(self.num) if rows is None else np.asarray(rows, dtype=np.int64)
        n = rows.size
        cfg = self.reward_cfg
        P, V0 = self.map(actions)
        kins = kin_rows(P)
        T = 1.0 / P[:, 0]
        # wind for this wingbeat (gusts: AR(1) per wingbeat)
        if np.any(self.gust_std != 0) and rngs is not None:
            rho = self.gust_correlation
            for i, rng in zip(rows, rngs):
                self.gust[i] = rho * self.gust[i] + math.sqrt(1 - rho * rho) * self.gust_std * rng.standard_normal(3)
        wind = self.wind_mean + self.gust[rows]
        x_now, v_now, k_now = self.x[rows], self.v[rows], self.k[rows]
        v_start = V0 if self.mode == "gait" else v_now
        x_start = np.zeros((n, 3)) if self.mode == "gait" else x_now
        y0s = np.ascontiguousarray(np.hstack([x_start, v_start - wind]))
        self.last_kins[rows], self.last_y0[rows], self.last_wind[rows] = kins, y0s, wind
        y_end, scal = self._simulate(kins, y0s)
        status = scal[:, S_STATUS].astype(np.int64)
        eint = scal[:, S_EINT]
        tint = scal[:, S_TINT]
        if self.has_wind:
            dxu = y_end[:, :3] - y0s[:, :3]
            m = self.mass
            eint = eint + m * np.sum(wind * dxu, axis=1) + 0.5 * m * np.sum(wind * wind, axis=1) * T \
                - 0.5 * m * G * wind[:, 2] * T * T
        with np.errstate(invalid="ignore", over="ignore"):
            ok = (status == 0) & np.all(np.isfinite(y_end), axis=1) & np.isfinite(eint) & np.isfinite(tint)
            status = np.where((status == 0) & ~ok, -1, status)
            x_T = y_end[:, :3] + wind * T[:, None]
            v_T = y_end[:, 3:] + wind
            J = W1 * np.abs(eint) + W2 * np.abs(tint)
            dx = x_T - x_start - self.x_f
            dv = v_T - v_start
            # the energy the reward charges: eq 20's integral with the linear trend of the
            # potential -m g z taken out over a wingbeat whose vertical displacement misses the
            # task's (dx[:, 2] = 0 for a periodic gait, so then it is the eq-19 energy exactly)
            eint_reward = eint + self.mass * G * dx[:, 2] * T / 2 if cfg.detrend_energy else eint
            if self.mode == "gait":
                e = dx
                boundary = np.zeros((n, self.ref_boundary.size))
                jump = np.zeros((n, self.ref_boundary.size))
            else:
                e = x_T - (k_now[:, None] + 1) * self.x_f
                boundary = np.array([self._boundary(kins[i]) for i in range(n)])
                jump = boundary - self.prev_boundary[rows]
            c_cont = np.sqrt(np.sum((jump[:, :6] / cfg.angle_scale) ** 2, axis=1)
                             + np.sum((jump[:, 6:] / self.rate_scale) ** 2, axis=1))
            speed = _norm(v_T)
            pos_err = _norm(e)
            out_of_envelope = ok & ((speed > self.max_speed) | (pos_err > self.max_position_error))
            terms = {
                "reward_alive": np.full(n, cfg.alive_bonus),
                "reward_energy": -cfg.energy_weight * _sat(W1 * np.abs(eint_reward) / self.J_scale),
                "reward_torque": -cfg.torque_weight * _sat(W2 * np.abs(tint) / self.J_scale),
                "reward_velocity": -cfg.velocity_weight * _sat(_norm(dv) / self.velocity_scale),
                # two scales: the near one rewards holding the target precisely, the far one
                # keeps a gradient back to it from anywhere in the flight envelope
                "reward_position": -0.5 * cfg.position_weight * (_sat(pos_err / self.position_scale)
                                                                 + _sat(pos_err / self.position_far_scale)),
                "reward_continuity": -cfg.continuity_weight * _sat(c_cont),
            }
        all_ok = bool(ok.all())
        if not all_ok:
            for key in terms:
                terms[key] = np.where(ok, terms[key], 0.0)
        ended = ~ok | out_of_envelope
        terminated = ended | (self.mode == "gait")
        terms["reward_termination"] = np.where(ended, -cfg.termination_penalty, 0.0)
        reward = np.zeros(n)
        for key in REWARD_TERMS:
            reward = reward + terms[key]
        # state update (failed rows keep their last finite state)
        okc = ok[:, None]
        if self.mode == "flight":
            if all_ok:
                self.x[rows], self.v[rows], self.k[rows] = x_T, v_T, k_now + 1
                self.prev_boundary[rows], self.prev_action[rows] = boundary, actions
            else:
                self.x[rows] = np.where(okc, x_T, x_now)
                self.v[rows] = np.where(okc, v_T, v_now)
                self.k[rows] = k_now + ok
                self.prev_boundary[rows] = np.where(okc, boundary, self.prev_boundary[rows])
                self.prev_action[rows] = np.where(okc, actions, self.prev_action[rows])
        obs, clipped = self.observe(rows)
        raw = dict(J=J, energy_integral=eint, energy_integral_reward=eint_reward, torque_integral=tint,
                   mean_power=scal[:, S_MEANP],
                   dx=dx, dv=dv, position_error=e, speed=speed, x=x_T, v=v_T)
        if not all_ok:  # a failed simulation has no physical quantities
            raw = {k: np.where(ok if val.ndim == 1 else okc, val, np.nan) for k, val in raw.items()}
        info: dict[str, Any] = dict(terms)
        info.update(raw)
        info.update(
            gait_params=P, v0=v_start.copy(), wind=wind,
            angle_jump=jump[:, :6], rate_jump=jump[:, 6:], continuity_jump=c_cont,
            sim_status=status, sim_failed=~ok, out_of_envelope=out_of_envelope,
            obs_clipped=clipped, wingbeat=self.k[rows].copy(),
        )
        return {"obs": obs, "reward": reward, "terminated": terminated, "info": info}
