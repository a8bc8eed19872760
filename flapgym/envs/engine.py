"""The loop: N flights of one task, stepped one wingbeat at a time.

:class:`FlightEngine` holds the state of N independent flights (position, velocity,
wingbeat count, the previous gait) and runs the loop of one step: the action map turns the
actions into gaits, the task's ``before_step`` hook applies its disturbances, the simulator
flies one wingbeat of every row in one call, and the task turns the result into reward
terms, termination, the next state, the observation and ``info``. Everything a task decides
lives in the task object (:mod:`flapgym.envs.task`); the Gymnasium classes
(:mod:`flapgym.envs.flight`, :mod:`flapgym.envs.vector`) only adapt the engine to their APIs.

The simulator call (:meth:`flapgym.sim.Simulator.run`) flies every row in one call of the
compiled driver: the single-thread path for N = 1, the multi-threaded batch for N > 1, bit
for bit the same per-row numbers. A wind is handled exactly there: the equations of motion
do not depend on position, so flying in wind is the wind-free flight in the frame moving
with the air, shifted back (docs/envs.md, Wind).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from flapgym.envs import rewards as R
from flapgym.envs.options import DEFAULT_N_SAMPLES, DEFAULT_SIM_RTOL, EnvOptions, Envelope, RewardConfig
from flapgym.envs.rewards import REWARD_TERMS
from flapgym.envs.task import FlightTask, GaitTask, Task, make_task
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import kin_rows
from flapgym.sim import Simulator

__all__ = ["FlightEngine", "RewardConfig", "Envelope", "EnvOptions", "REWARD_TERMS", "DEFAULT_SIM_RTOL",
           "DEFAULT_N_SAMPLES"]


class FlightEngine:
    """N flights of one task, stepped one wingbeat at a time.

    ``task``: a :class:`~flapgym.envs.task.Task` object, or task data (a spec, shipped name,
    mapping or YAML file) for a ``kind`` task (default :class:`FlightTask`). ``options``: an
    :class:`~flapgym.envs.options.EnvOptions` or flat keywords (those of ``gymnasium.make``).
    """

    def __init__(self, task: Task | Any = None, num: int = 1, *, options: EnvOptions | None = None,
                 kind: type[Task] = FlightTask, **kwargs: Any):
        if isinstance(task, Task):
            if options is not None or kwargs:
                raise FlapgymValueError("pass options to the task object, not to the engine, when giving a Task")
            self.task = task
        else:
            self.task = make_task(task, options, kind, **kwargs)
        if not (isinstance(num, (int, np.integer)) and num >= 1):
            raise FlapgymValueError(f"num must be >= 1, got {num!r}")
        self.num = n = int(num)
        t = self.task
        opt = t.options
        self.sim = Simulator(t.insect, t.model_options(), n_samples=opt.n_samples)
        #: the model options at the env's tolerance
        self.options = self.sim.options
        self.mass = self.sim.mass
        t.bind(n)
        self.x, self.v = np.zeros((n, 3)), np.zeros((n, 3))
        self.k = np.zeros(n, dtype=np.int64)
        self.prev_boundary = np.tile(t.ref_boundary, (n, 1))
        self.prev_action = np.tile(t.ref_action, (n, 1))
        self.last_kins = np.tile(t.ref_gait.kin(), (n, 1))
        self.last_y0 = np.zeros((n, 6))
        self.last_wind = np.zeros((n, 3))
        self._obs_bounds = t.observation_bounds()
        #: each row's last observation (what reset or step returned; a residual base reads it)
        self.obs = np.zeros((n, self.obs_dim), dtype=np.float32)
        #: the controller the actions are corrections to (``residual`` option), or None
        self.residual = None
        if opt.residual is not None:
            from flapgym.envs.residual import residual_base

            self.residual = residual_base(self, opt.residual)

    # -- what the task and its data provide (kept here for callers of the engine) -------
    insect = property(lambda self: self.task.insect)
    ref_gait = property(lambda self: self.task.ref_gait)
    ref_action = property(lambda self: self.task.ref_action)
    map = property(lambda self: self.task.map)
    x_f = property(lambda self: self.task.target_step)
    f_n = property(lambda self: self.task.f_n)
    l = property(lambda self: self.task.l)  # noqa: E741
    v_ref = property(lambda self: self.task.v_ref)
    abdomen = property(lambda self: self.task.abdomen)
    reward_cfg = property(lambda self: self.task.cfg)
    position_scale = property(lambda self: self.task.position_scale)
    position_far_scale = property(lambda self: self.task.position_far_scale)
    velocity_scale = property(lambda self: self.task.velocity_scale)
    n_samples = property(lambda self: self.sim.n_samples)

    @property
    def action_dim(self) -> int:
        return self.task.map.dim

    @property
    def obs_dim(self) -> int:
        return int(self._obs_bounds[0].size)

    def obs_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self._obs_bounds

    def wind(self, rows: Sequence[int]) -> np.ndarray:
        """The wind of the rows' disturbances now (m/s NED, (n, 3))."""
        return self.task.current_wind(np.asarray(rows, dtype=np.int64))

    # -- the loop ---------------------------------------------------------------------
    def reset_rows(self, rows: Sequence[int], rngs: Sequence[np.random.Generator]) -> np.ndarray:
        """Reset the given rows (each with its own generator); returns their observations."""
        rows = np.asarray(rows, dtype=np.int64)
        self.task.initialize_episode(self, rows, rngs)
        obs = self.observe(rows)[0]
        self.obs[rows] = obs
        return obs

    def observe(self, rows: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Observations (n, obs_dim) float32 of the rows (all by default) and per-row flags
        whether any entry was clipped to the observation bounds."""
        rows = np.arange(self.num) if rows is None else np.asarray(rows, dtype=np.int64)
        return self.task.get_observation(self, rows)

    def step(self, actions: np.ndarray, rows: np.ndarray | None = None,
             rngs: Sequence[np.random.Generator] | None = None) -> dict[str, Any]:
        """One wingbeat of the given rows (all by default). ``actions`` (n, k) float64,
        already finite and in [-1, 1]; ``rngs`` one generator per row (disturbances). With a
        ``residual`` base the wingbeat flies clip(base(obs) + action, -1, 1), obs the row's
        last observation (:mod:`flapgym.envs.residual`).

        Returns a dict of arrays with a leading n axis: ``obs``, ``reward``, ``terminated``
        and ``info`` (a dict of arrays).
        """
        rows = np.arange(self.num) if rows is None else np.asarray(rows, dtype=np.int64)
        task = self.task
        if self.residual is not None:
            base = np.asarray(self.residual.predict(self.obs[rows])[0], dtype=float)
            actions = np.clip(actions + base, -1.0, 1.0)
        params, v0_action = task.action_gaits(self, rows, actions)
        kins = kin_rows(params[:, :19], params[:, 19:] if params.shape[1] > 19 else None)
        wind = task.before_step(self, rows, rngs)
        x0, v0 = task.start_state(self, rows, v0_action)
        states = task.sim_states(self, rows, x0, v0)
        res = task.fly(self, kins, states, wind)
        self.last_kins[rows], self.last_wind[rows] = kins, (0.0 if wind is None else wind)
        self.last_y0[rows] = states[:, :6]  # the air-frame start (what the renderer flies)
        if wind is not None:
            self.last_y0[rows, 3:] -= wind
        with np.errstate(invalid="ignore", over="ignore"):  # a failed row's numbers are NaN or inf
            data, raw = task.measure(self, rows, params, kins, x0, v0, wind, res)
            terms = R.evaluate(task.reward_terms, data)
            terminated, success = task.get_termination(data), task.is_success(data)
        task.after_step(self, rows, data, raw, actions)
        obs, clipped = self.observe(rows)
        self.obs[rows] = obs
        info: dict[str, Any] = dict(terms)
        info.update(raw, obs_clipped=clipped, wingbeat=self.k[rows].copy(), is_success=success)
        return {"obs": obs, "reward": R.total(terms, task.reward_terms), "terminated": terminated, "info": info}


__all__ += ["GaitTask"]
