"""Tasks: what a flight is asked to do, and everything that follows from it.

In the style of dm_control's ``Task``: a task object owns its reset distribution
(:meth:`Task.initialize_episode`), its disturbances (:meth:`Task.make_disturbances`, applied in
:meth:`Task.before_step` / :meth:`Task.after_step`), its observation, its reward terms
(:attr:`Task.reward_terms`, rows of :data:`flapgym.envs.rewards.TERMS`), its termination
(:meth:`Task.get_termination`) and its success criterion (:meth:`Task.is_success`). The engine
(:class:`flapgym.envs.engine.FlightEngine`) only runs the loop; the Gymnasium classes only adapt
the engine to their APIs.

- :class:`FlightTask`: one wingbeat per step; the state (x, xdot) carries over between
  wingbeats (hover, forward climbing: the task data's target x_f per wingbeat).
- :class:`GaitTask`: the optimizer's problem as a one-step bandit; the action also sets v0.

Task data (insect, reference gaits, x_f, J_ref, episode length) comes from a task spec
(:func:`flapgym.envs.tasks.load_task`). Adding a task: docs/extending.md.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from flapgym.envs import rewards as R
from flapgym.envs.action import ACTION_PARAMS, ACTION_PARAMS_NO_ABDOMEN, GaitMap, NominalGaitMap
from flapgym.envs.disturbances import Disturbance, Wind
from flapgym.envs.options import EnvOptions
from flapgym.envs.tasks import TaskSpec, load_task
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import check_gait, load_gait
from flapgym.model.insect import load_insect
from flapgym.physics import layout as L
from flapgym.physics.kinematics import angles_of

__all__ = ["Task", "FlightTask", "GaitTask", "make_task", "V0_PARAMS"]

G = 9.81
V0_PARAMS = ("v0_x", "v0_y", "v0_z")
# angles(kin, t) tuple positions of the values and rates compared at a wingbeat boundary
_ANGLE_IDX = (0, 3, 6, 9, 12)
_RATE_IDX = (1, 4, 7, 10, 13)


def boundary(kin: np.ndarray) -> np.ndarray:
    """beta, the five angles and their rates at phase 0. The kinematics are T-periodic
    (psi_N is an integer), so these are also the values at the end of a wingbeat of this
    gait: a gait change's jump is boundary(new) - boundary(previous)."""
    a = angles_of(kin, 0.0)
    return np.array([kin[L.K_BETA]] + [a[j] for j in _ANGLE_IDX] + [a[j] for j in _RATE_IDX])


def _norm(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.sum(a * a, axis=1))



def _checked(gait, insect, what: str):
    """``gait`` if it keeps the Table 1 bounds for ``insect`` (:func:`flapgym.model.gait.check_gait`,
    the validation of every entry point), else a FlapgymValueError naming ``what``."""
    try:
        return check_gait(gait, insect)
    except FlapgymValueError as e:
        raise FlapgymValueError(f"{what}: {str(e).split('; --allow-out-of-bounds')[0]}") from None

class Task:
    """Base task: data, scales, action map and disturbances; the hooks the engine calls.

    ``spec``: a task spec, shipped name, mapping or YAML file; ``options``: the env's
    :class:`~flapgym.envs.options.EnvOptions`. Subclasses override the hooks.
    """

    #: the reward terms, in summation order (a subclass may add its own rows)
    reward_terms: tuple[R.Term, ...] = R.TERMS
    #: the task data a subclass flies when none is given
    default_spec: str = "monarch-hover"

    def __init__(self, spec: TaskSpec | str | Any = None, options: EnvOptions | None = None):
        self.spec = load_task(self.default_spec if spec is None else spec)
        if self.spec.speed is not None:  # x_f = U_vec / f would follow the action's f: not modelled here yet
            raise FlapgymValueError(f"task {self.spec.name}: a speed task (speed = {self.spec.speed:g} m/s) is for the "
                                    f"optimizer (flapgym optimize --task cruise); the environments fly x_f tasks")
        self.options = opt = options if options is not None else EnvOptions()
        self.abdomen = opt.abdomen
        self.insect = load_insect(self.spec.insect)
        self.f_n, self.l = self.insect.f_n, self.insect.l
        self.v_ref = self.l * self.f_n  # m/s, the observation's velocity unit
        self.ref_gait = load_gait(self.spec.gait if self.abdomen else self.spec.gait_fixed_abdomen)
        _checked(self.ref_gait, self.insect, f"task {self.spec.name!r}: reference gait")  # the one validation
        if not self.abdomen:
            self.ref_gait = self.ref_gait.without_abdomen()
        self.J_scale = float(self.spec.J_ref if self.abdomen else self.spec.J_ref_fixed_abdomen)
        self.target_step = np.asarray(self.spec.x_f, dtype=float)  # x_f as an array (m per wingbeat)
        cfg = self.cfg = opt.reward
        self.velocity_scale = cfg.velocity_scale or 0.05 * self.v_ref
        self.position_scale = cfg.position_scale or 0.25 * self.l
        self.position_far_scale = cfg.position_far_scale or 2.5 * self.l
        self.rate_scale = 2.0 * math.pi * self.f_n * cfg.angle_scale
        self.max_speed = opt.envelope.max_speed or 6.0 * self.v_ref
        self.max_position_error = opt.envelope.max_position_error or 5.0 * self.l
        self.success_velocity_tol = opt.success_velocity_tol or 1.6e-3 * self.v_ref
        self.success_position_tol = opt.success_position_tol or self.l / 6.0
        self.reset_noise_scale = float(opt.reset_noise_scale)
        self.map = self.make_action_map()
        self.disturbances: list[Disturbance] = list(self.make_disturbances())
        self.sets_wind = any(d.sets_wind for d in self.disturbances)
        self.ref_boundary = boundary(self.ref_gait.kin())
        self.ref_action = self.map.to_action(self.ref_gait)

    # -- data ------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def x_f(self) -> tuple[float, float, float]:
        """The target displacement per wingbeat (m, NED), from the task data."""
        return self.spec.x_f

    @property
    def max_episode_steps(self) -> int:
        return int(self.spec.max_episode_steps)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.spec.name!r})"

    @classmethod
    def keywords(cls) -> tuple[str, ...]:
        """The task's own keywords: the keyword-only arguments of its constructor (a
        subclass's parameters; ``gymnasium.make`` passes them on, the rest are options)."""
        import inspect

        return tuple(n for n, p in inspect.signature(cls.__init__).parameters.items() if p.kind is p.KEYWORD_ONLY)

    # -- construction hooks -----------------------------------------------------------
    def default_action_params(self) -> tuple[str, ...]:
        return ACTION_PARAMS if self.abdomen else ACTION_PARAMS_NO_ABDOMEN

    def make_action_map(self) -> GaitMap:
        """The action map: absolute onto the admissible set, or a bounded correction around
        ``options.nominal_gait``."""
        opt = self.options
        names = opt.action_params if opt.action_params is not None else self.default_action_params()
        if opt.nominal_gait is None:
            return GaitMap(self.f_n, names, self.ref_gait, abdomen=self.abdomen)
        nominal = _checked(load_gait(opt.nominal_gait), self.insect, "nominal_gait")
        if not self.abdomen:
            nominal = nominal.without_abdomen()
        return NominalGaitMap(self.f_n, names, nominal, scale=opt.nominal_scale, abdomen=self.abdomen)

    def action_gaits(self, eng: Any, rows: np.ndarray, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The gaits (params (n, 19), v0 (n, 3)) the rows' actions (n, k) fly: the action map's."""
        return self.map(actions)

    def make_disturbances(self) -> Sequence[Disturbance]:
        """This task's disturbances; the default: the wind and gusts of the options."""
        opt = self.options
        return [Wind(opt.wind, opt.gust_std, opt.gust_correlation)] if opt.has_wind else []

    def bind(self, num: int) -> None:
        for d in self.disturbances:
            d.bind(num)

    def model_options(self) -> Any:
        """The simulator's :class:`~flapgym.sim.ModelOptions` (default: the options' model,
        the prescribed thorax)."""
        return self.options.model_options()

    def sim_states(self, eng: Any, rows: np.ndarray, x0: np.ndarray, v0: np.ndarray) -> np.ndarray:
        """The simulator's start states (n, 6) = (x, xdot) (a task with more state extends them)."""
        return np.hstack([x0, v0])

    def fly(self, eng: Any, kins: np.ndarray, states: np.ndarray, wind: np.ndarray | None) -> Any:
        """One wingbeat of every row: :meth:`flapgym.sim.Simulator.run` (the one simulation entry)."""
        return eng.sim.run(kins, states, wind=wind)

    # -- spaces -----------------------------------------------------------------------
    def observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def get_observation(self, eng: Any, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Observations (n, obs_dim) float32 and per-row flags whether any entry was clipped."""
        raise NotImplementedError

    # -- episode hooks ----------------------------------------------------------------
    def initialize_episode(self, eng: Any, rows: np.ndarray, rngs: Sequence[np.random.Generator]) -> None:
        """The reset distribution: x = 0, xdot = the reference gait's v0 plus
        ``reset_noise_scale`` v_ref U(-1, 1) on x and z; then each disturbance's draw."""
        v0 = np.asarray(self.ref_gait.v0, dtype=float)
        s = self.reset_noise_scale * self.v_ref
        for i, rng in zip(rows, rngs):
            noise = rng.uniform(-1.0, 1.0, size=3)
            noise[1] = 0.0  # symmetric flight: no lateral velocity
            eng.x[i] = 0.0
            eng.v[i] = v0 + s * noise
            eng.k[i] = 0
            eng.prev_boundary[i] = self.ref_boundary
            eng.prev_action[i] = self.ref_action
        for d in self.disturbances:
            d.initialize_episode(eng, rows, rngs)

    def before_step(self, eng: Any, rows: np.ndarray, rngs: Sequence[np.random.Generator] | None) -> np.ndarray | None:
        """The disturbances' wind (n, 3) for this wingbeat (None: no wind); kicks may change the state."""
        if not self.disturbances:
            return None
        wind = np.zeros((rows.size, 3))
        for d in self.disturbances:
            wind = d.before_step(eng, rows, rngs, wind)
        return wind if self.sets_wind else None

    def current_wind(self, rows: np.ndarray) -> np.ndarray:
        w = np.zeros((np.size(rows), 3))
        for d in self.disturbances:
            w = w + d.current_wind(rows)
        return w

    def start_state(self, eng: Any, rows: np.ndarray, v0_action: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x, xdot) at the start of the wingbeat, inertial."""
        raise NotImplementedError

    def position_error(self, eng: Any, rows: np.ndarray, x_T: np.ndarray, dx: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def boundary_jump(self, eng: Any, rows: np.ndarray, kins: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(boundary values of this wingbeat, their jump from the previous one), (n, 11) each."""
        raise NotImplementedError

    def measure(self, eng: Any, rows: np.ndarray, params: np.ndarray, kins: np.ndarray, x0: np.ndarray,
                v0: np.ndarray, wind: np.ndarray | None, res: Any) -> tuple[R.StepData, dict[str, Any]]:
        """The wingbeat's reward inputs (:class:`StepData`) and its raw quantities for ``info``
        (the engine calls it under ``np.errstate(invalid="ignore", over="ignore")``)."""
        cfg = self.cfg
        T = 1.0 / params[:, 0]
        ok, eint, tint = res.ok, res.energy_integral, res.torque_integral
        status = np.where((res.status == 0) & ~ok, -1, res.status)  # -1: finished but not finite
        x_T, v_T = res.x_T, res.v_T
        dx = x_T - x0 - self.target_step
        dv = v_T - v0
        # the energy the reward charges: eq 20's integral with the linear trend of the
        # potential -m g z taken out over a wingbeat whose vertical displacement misses the
        # task's (dx[:, 2] = 0 for a periodic gait, so then it is the eq-19 energy exactly)
        eint_reward = eint + self.flight_mass(eng, rows) * G * dx[:, 2] * T / 2 if cfg.detrend_energy else eint
        e = self.position_error(eng, rows, x_T, dx)
        bnd, jump = self.boundary_jump(eng, rows, kins)
        c_cont = np.sqrt(np.sum((jump[:, :6] / cfg.angle_scale) ** 2, axis=1)
                         + np.sum((jump[:, 6:] / self.rate_scale) ** 2, axis=1))
        speed = _norm(v_T)
        pos_err = _norm(e)
        out_of_envelope = ok & ((speed > self.max_speed) | (pos_err > self.max_position_error))
        d = R.StepData(cfg=cfg, ok=ok, ended=~ok | out_of_envelope, energy_integral_reward=eint_reward,
                       torque_integral=tint, dv=dv, dv_norm=_norm(dv), position_error=pos_err,
                       position_error_start=_norm(e - dx), continuity_jump=c_cont,
                       J_scale=self.J_scale, velocity_scale=self.velocity_scale,
                       position_scale=self.position_scale, position_far_scale=self.position_far_scale,
                       extra={"boundary": bnd, "out_of_envelope": out_of_envelope})
        raw = dict(J=res.J, energy_integral=eint, energy_integral_reward=eint_reward, torque_integral=tint,
                   mean_power=res.mean_power, dx=dx, dv=dv, position_error=e, speed=speed, x=x_T, v=v_T)
        if not bool(ok.all()):  # a failed simulation has no physical quantities
            okc = ok[:, None]
            raw = {k: np.where(ok if val.ndim == 1 else okc, val, np.nan) for k, val in raw.items()}
        raw.update(gait_params=params, v0=v0.copy(), wind=np.zeros_like(v0) if wind is None else wind,
                   angle_jump=jump[:, :6], rate_jump=jump[:, 6:], continuity_jump=c_cont,
                   sim_status=status, sim_failed=~ok, out_of_envelope=out_of_envelope)
        return d, raw

    def flight_mass(self, eng: Any, rows: np.ndarray) -> Any:
        """The mass (kg) the rows fly with: the engine's insect's (a task that varies the insect
        per row returns one per row)."""
        return eng.mass

    def get_termination(self, d: R.StepData) -> np.ndarray:
        """Terminated rows: the simulation failed or the wingbeat ended outside the envelope."""
        return d.ended

    def is_success(self, d: R.StepData) -> np.ndarray:
        """The wingbeat is periodic and on target: simulated, inside the envelope, |xdot(T) - xdot(0)|
        <= success_velocity_tol and position error <= success_position_tol."""
        return ~d.ended & (d.dv_norm <= self.success_velocity_tol) & (d.position_error <= self.success_position_tol)

    def after_step(self, eng: Any, rows: np.ndarray, d: R.StepData, raw: dict[str, Any], actions: np.ndarray) -> None:
        for dist in self.disturbances:
            dist.after_step(eng, rows, d)


class FlightTask(Task):
    """One wingbeat per step; the state carries over, the kinematic phase restarts each
    wingbeat. The target path is x(0) + k x_f after k wingbeats (hover: x_f = 0)."""

    def observation_bounds(self):
        k = self.map.dim
        hi = np.concatenate([
            np.full(3, 2.0 * self.max_speed / self.v_ref),
            np.full(3, 2.0 * self.max_position_error / self.l),
            np.ones(k),
        ]).astype(np.float32)
        return -hi, hi

    def get_observation(self, eng, rows):
        e = eng.x[rows] - eng.k[rows, None] * self.target_step
        raw = np.hstack([eng.v[rows] / self.v_ref, e / self.l, eng.prev_action[rows]])
        lo, hi = eng.obs_bounds()
        obs = np.clip(raw, lo, hi)
        return obs.astype(np.float32), np.any(obs != raw, axis=1)

    def start_state(self, eng, rows, v0_action):
        return eng.x[rows], eng.v[rows]

    def position_error(self, eng, rows, x_T, dx):
        return x_T - (eng.k[rows][:, None] + 1) * self.target_step

    def boundary_jump(self, eng, rows, kins):
        bnd = np.array([boundary(kins[i]) for i in range(kins.shape[0])])
        return bnd, bnd - eng.prev_boundary[rows]

    def after_step(self, eng, rows, d, raw, actions):
        """The wingbeat's end state starts the next one (failed rows keep their last finite state)."""
        x_T, v_T, bnd = raw["x"], raw["v"], d.extra["boundary"]
        if bool(d.ok.all()):
            eng.x[rows], eng.v[rows], eng.k[rows] = x_T, v_T, eng.k[rows] + 1
            eng.prev_boundary[rows], eng.prev_action[rows] = bnd, actions
        else:
            okc = d.ok[:, None]
            eng.x[rows] = np.where(okc, x_T, eng.x[rows])
            eng.v[rows] = np.where(okc, v_T, eng.v[rows])
            eng.k[rows] = eng.k[rows] + d.ok
            eng.prev_boundary[rows] = np.where(okc, bnd, eng.prev_boundary[rows])
            eng.prev_action[rows] = np.where(okc, actions, eng.prev_action[rows])
        super().after_step(eng, rows, d, raw, actions)


class GaitTask(Task):
    """The one-shot gait problem: the action is one wingbeat's gait and its initial velocity
    v0; the episode is that wingbeat (the optimizer's problem). A periodic gait
    (x(T) - x(0) = x_f, xdot(T) = xdot(0)) of low J earns the most. No state carries over, so
    there is no boundary jump (the continuity term is 0)."""

    def default_action_params(self):
        return tuple(super().default_action_params()) + V0_PARAMS

    def observation_bounds(self):
        return np.zeros(1, np.float32), np.ones(1, np.float32)

    def get_observation(self, eng, rows):
        return np.zeros((rows.size, 1), np.float32), np.zeros(rows.size, bool)

    def start_state(self, eng, rows, v0_action):
        return np.zeros((rows.size, 3)), v0_action

    def position_error(self, eng, rows, x_T, dx):
        return dx

    def boundary_jump(self, eng, rows, kins):
        z = np.zeros((kins.shape[0], self.ref_boundary.size))
        return z, z

    def get_termination(self, d):
        return np.ones(d.n, bool)


def _task_class(ref: str) -> type[Task] | None:
    """``"package.module:Class"`` -> the Task subclass (None if ``ref`` is not of that form)."""
    mod, sep, name = ref.partition(":")
    if not sep or not mod or not name.isidentifier() or "/" in mod or "\\" in mod:
        return None
    import importlib

    try:
        cls = getattr(importlib.import_module(mod), name)
    except (ImportError, AttributeError) as e:
        raise FlapgymValueError(f"task {ref!r}: cannot import it ({e})") from None
    if not (isinstance(cls, type) and issubclass(cls, Task)):
        raise FlapgymValueError(f"task {ref!r} is not a flapgym.envs.task.Task subclass")
    return cls


def make_task(task: Any = None, options: EnvOptions | None = None, kind: type[Task] = FlightTask,
              **kwargs: Any) -> Task:
    """A task object from ``task``:

    - a :class:`Task` object: itself;
    - a :class:`Task` subclass or its import path ``"package.module:Class"`` (what a
      registration passes, so that ``import flapgym.envs`` stays cheap): ``Class(options=options)``
      on the class's ``default_spec``;
    - task data (a spec, shipped name, mapping or YAML file; None: ``kind.default_spec``):
      ``kind(task, options)``.

    ``kwargs``: flat keywords; those the task class declares (:meth:`Task.keywords`, e.g. the
    gust task's ``kicks``) go to its constructor, the rest update ``options``.
    """
    from flapgym.envs.options import merge

    if isinstance(task, Task):
        if kwargs:
            raise FlapgymValueError("pass options to the task object, not to the engine, when giving a Task")
        return task
    if isinstance(task, str):
        task = _task_class(task) or task
    if isinstance(task, type):
        if not issubclass(task, Task):
            raise FlapgymValueError(f"task class {task.__name__} is not a flapgym.envs.task.Task subclass")
        cls, args = task, ()
    else:
        cls, args = kind, (task,)
    own = {k: kwargs.pop(k) for k in cls.keywords() if k in kwargs}
    return cls(*args, options=merge(options, kwargs), **own)
