"""Every keyword of the flapgym environments, in one options object.

``gymnasium.make(id, **kwargs)``, ``gymnasium.make_vec(id, num_envs, **kwargs)`` and
:class:`~flapgym.envs.engine.FlightEngine` all take the same flat keywords;
:meth:`EnvOptions.from_kwargs` turns them into one validated, frozen :class:`EnvOptions`
(reward weights and scales in :class:`RewardConfig`, the flight envelope in
:class:`Envelope`). An ``EnvOptions`` can also be passed whole: ``options=EnvOptions(...)``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

from flapgym.errors import FlapgymValueError

__all__ = ["EnvOptions", "RewardConfig", "Envelope", "DEFAULT_SIM_RTOL", "DEFAULT_N_SAMPLES"]

#: Integrator tolerance the environments use by default (the paper's reference runs at 2e-7):
#: J within 0.1% of the 1001-sample, rtol 2e-7 reference (tests/envs/test_accuracy.py).
DEFAULT_SIM_RTOL = 1e-6
#: Loosest integrator tolerance the environments accept (``sim_rtol``).
MAX_SIM_RTOL = 1e-3
#: Samples per wingbeat for the objective's trapezoid (the reference uses 1001).
DEFAULT_N_SAMPLES = 101


@dataclass(frozen=True)
class RewardConfig:
    """Reward weights and scales; the env docstring's reward table (generated from
    :data:`flapgym.envs.rewards.TERMS`) gives the formula of each term.

    Every cost c >= 0 enters through the saturation s(c) = c / (1 + c) in [0, 1), so with
    ``alive_bonus >= energy + torque + velocity + position + continuity`` weights
    every wingbeat's reward lies in [0, alive_bonus]: ending an episode (no reward
    afterwards) never pays better than flying on. Why the defaults are what they are:
    docs/envs.md (Reward design).
    """

    alive_bonus: float = 1.0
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
    # the energy term sees int E dt + m g (dz - x_f,z) T / 2 (env docstring, Rewards)
    detrend_energy: bool = True
    # "cost": the position term charges each wingbeat's end distance; "potential": it charges
    # the change of that cost over the wingbeat (potential-based shaping: an episode's
    # position terms sum to the cost of its last distance minus that of its first)
    position_shaping: str = "cost"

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
        if self.position_shaping not in ("cost", "potential"):
            raise FlapgymValueError(f"position_shaping must be 'cost' or 'potential', got {self.position_shaping!r}")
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

    def __post_init__(self) -> None:
        for k in ("max_speed", "max_position_error"):
            v = getattr(self, k)
            if v is not None and not (_is_real(v) and math.isfinite(v) and v > 0):
                raise FlapgymValueError(f"{k} must be > 0 (or None for the default), got {v!r}")


def _is_real(v: Any) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def _vec3(name: str, v: Any, msg: str) -> tuple[float, float, float]:
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise FlapgymValueError(f"{name} must be {msg}, got {v!r}") from None
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise FlapgymValueError(f"{name} must be {msg}, got {v!r}")
    return tuple(float(x) for x in a)


@dataclass(frozen=True)
class EnvOptions:
    """All options of a flapgym environment (the keywords of ``gymnasium.make``).

    - ``abdomen`` (True): False holds theta_Am = 0 and drops theta_Am, theta_Aa from the action.
    - ``action_params`` (None): the gait parameters the agent sets (others from the task's gait).
    - ``nominal_gait`` (None): a gait (name, YAML file or :class:`~flapgym.model.gait.Gait`);
      the action is then a bounded correction around it (``nominal_scale``, fraction of each
      parameter's interval; a = 0 flies the nominal gait), see :mod:`flapgym.envs.action`.
    - ``reset_noise_scale`` (0.05): reset velocity noise, v_ref U(-1, 1) on x and z.
    - ``body_rate_frame``, ``wing_centroid`` ("paper"): model options
      (:class:`flapgym.sim.ModelOptions`).
    - ``wind`` (m/s NED), ``gust_std`` (m/s, one number for x and z or three),
      ``gust_correlation`` (per wingbeat): constant wind and AR(1) gusts.
    - ``sim_rtol``, ``n_samples``: integrator tolerance and samples per wingbeat.
    - ``success_velocity_tol`` (m/s; None: 1.6e-3 l f_n, monarch 1.0 mm/s) and
      ``success_position_tol`` (m; None: l / 6, monarch 1.0 cm): ``info["is_success"]``.
    - ``residual`` (None): a baseline controller whose action the agent's action corrects
      (``"lqr"`` on the gust and free hover tasks, ``"scheduled-lqr"`` on the cruise task):
      the wingbeat flies clip(base(obs) + a, -1, 1), so a = 0 is that controller
      (:mod:`flapgym.envs.residual`; residual RL).
    - ``reward`` (:class:`RewardConfig`), ``envelope`` (:class:`Envelope`).
    """

    abdomen: bool = True
    action_params: tuple[str, ...] | None = None
    nominal_gait: Any = None
    nominal_scale: float = 0.1
    reset_noise_scale: float = 0.05
    body_rate_frame: str = "paper"
    wing_centroid: str = "paper"
    wind: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gust_std: Any = 0.0
    gust_correlation: float = 0.9
    sim_rtol: float = DEFAULT_SIM_RTOL
    n_samples: int = DEFAULT_N_SAMPLES
    success_velocity_tol: float | None = None
    success_position_tol: float | None = None
    residual: str | None = None
    reward: RewardConfig = field(default_factory=RewardConfig)
    envelope: Envelope = field(default_factory=Envelope)

    def __post_init__(self) -> None:
        if not isinstance(self.abdomen, (bool, np.bool_)):
            raise FlapgymValueError(f"abdomen must be True or False, got {self.abdomen!r}")
        object.__setattr__(self, "abdomen", bool(self.abdomen))
        if self.action_params is not None:
            if isinstance(self.action_params, str):
                raise FlapgymValueError(f"action_params must be a list of parameter names, got {self.action_params!r}")
            object.__setattr__(self, "action_params", tuple(self.action_params))
            if not self.action_params:
                from flapgym.envs.action import ACTION_PARAMS

                raise FlapgymValueError(f"action_params must name at least one gait parameter (an empty action "
                                        f"space), or be None for the task's default; allowed: {', '.join(ACTION_PARAMS)}")
        if not (_is_real(self.nominal_scale) and 0 < self.nominal_scale <= 1):
            raise FlapgymValueError(f"nominal_scale must be in (0, 1] (fraction of each parameter's interval), "
                                    f"got {self.nominal_scale!r}")
        r = self.reset_noise_scale
        if not (_is_real(r) and math.isfinite(r) and r >= 0):
            raise FlapgymValueError(f"reset_noise_scale must be >= 0, got {r!r}")
        object.__setattr__(self, "wind", _vec3("wind", self.wind, "3 finite numbers (m/s, NED)"))
        try:
            gs = np.asarray(self.gust_std, dtype=float)
        except (TypeError, ValueError):
            gs = np.full(2, np.nan)
        g3 = np.array([gs, 0.0, gs]) if gs.ndim == 0 else gs
        if g3.shape != (3,) or not np.all(np.isfinite(g3)) or np.any(g3 < 0):
            raise FlapgymValueError(f"gust_std must be >= 0 (m/s; one number for x and z, or 3), got {self.gust_std!r}")
        object.__setattr__(self, "gust_std", tuple(float(x) for x in g3))
        c = self.gust_correlation
        if not (_is_real(c) and 0.0 <= c < 1.0):
            raise FlapgymValueError(f"gust_correlation must be in [0, 1), got {c!r}")
        if not (isinstance(self.n_samples, (int, np.integer)) and not isinstance(self.n_samples, bool)
                and self.n_samples >= 3):
            raise FlapgymValueError(f"n_samples must be an integer >= 3, got {self.n_samples!r}")
        for k in ("success_velocity_tol", "success_position_tol"):
            v = getattr(self, k)
            if v is not None and not (_is_real(v) and math.isfinite(v) and v > 0):
                raise FlapgymValueError(f"{k} must be > 0 (or None for the default), got {v!r}")
        if self.residual is not None:
            from flapgym.envs.residual import RESIDUAL_BASES

            if self.residual not in RESIDUAL_BASES:
                raise FlapgymValueError(f"residual must be None or one of {list(RESIDUAL_BASES)}, got {self.residual!r}")
        rt = self.sim_rtol
        if not (_is_real(rt) and math.isfinite(rt) and 0 < rt <= MAX_SIM_RTOL):
            raise FlapgymValueError(f"sim_rtol must be a number in (0, {MAX_SIM_RTOL:g}], got {rt!r}")
        # the model options validate body_rate_frame and wing_centroid
        self.model_options()

    def model_options(self):
        """The simulator's :class:`~flapgym.sim.ModelOptions` at ``sim_rtol`` (absolute
        tolerances scaled alike)."""
        from flapgym.sim import ModelOptions

        return ModelOptions(body_rate_frame=self.body_rate_frame, wing_centroid=self.wing_centroid).tight(
            float(self.sim_rtol))

    @property
    def has_wind(self) -> bool:
        return any(self.wind) or any(self.gust_std)

    @classmethod
    def keywords(cls) -> tuple[str, ...]:
        """Every flat keyword ``from_kwargs`` accepts."""
        own = tuple(f.name for f in dataclasses.fields(cls) if f.name not in ("reward", "envelope"))
        return own + tuple(RewardConfig.__dataclass_fields__) + tuple(Envelope.__dataclass_fields__)

    @classmethod
    def from_kwargs(cls, options: "EnvOptions | None" = None, **kw: Any) -> "EnvOptions":
        """Options from flat keywords (reward weights, envelope limits and the rest side by side),
        on top of ``options`` if given. Unknown keywords raise, naming them."""
        base = options if options is not None else cls()
        if not isinstance(base, EnvOptions):
            raise FlapgymValueError(f"options must be an EnvOptions, got {type(base).__name__}")
        rew = {k: kw.pop(k) for k in list(kw) if k in RewardConfig.__dataclass_fields__}
        env = {k: kw.pop(k) for k in list(kw) if k in Envelope.__dataclass_fields__}
        own = {f.name for f in dataclasses.fields(cls)} - {"reward", "envelope"}
        unknown = sorted(set(kw) - own)
        if unknown:
            raise FlapgymValueError(f"unknown argument(s) {unknown}; allowed: {sorted(cls.keywords())}")
        reward = dataclasses.replace(base.reward, **rew) if rew else base.reward
        envelope = dataclasses.replace(base.envelope, **env) if env else base.envelope
        if not kw and reward is base.reward and envelope is base.envelope:
            return base
        return dataclasses.replace(base, reward=reward, envelope=envelope, **kw)

    def to_kwargs(self) -> dict[str, Any]:
        """The flat keywords that rebuild these options."""
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name not in ("reward", "envelope")}
        d.update(dataclasses.asdict(self.reward))
        d.update(dataclasses.asdict(self.envelope))
        return d


def merge(options: EnvOptions | Mapping[str, Any] | None, kw: Mapping[str, Any]) -> EnvOptions:
    """``options`` (an EnvOptions, a mapping of keywords or None) updated with keywords ``kw``."""
    if isinstance(options, Mapping):
        return EnvOptions.from_kwargs(None, **{**dict(options), **dict(kw)})
    return EnvOptions.from_kwargs(options, **dict(kw))
