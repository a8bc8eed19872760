"""Batched vector environments: N flights stepped in one compiled, multi-threaded call.

``gymnasium.make_vec("flapgym/MonarchHover-v0", num_envs=64)`` builds a
:class:`FlightVectorEnv` (the ids' ``vector_entry_point``). All N wingbeats of a step
go through one simulator call (numba ``prange`` over the flights, so both cores of a
2-core machine work), and the reward/termination are the same task code as the single
env's. The vector env behaves as Gymnasium's ``SyncVectorEnv`` of N single envs (made by
``gymnasium.make``, so with its ``TimeLimit``): same observations, rewards, flags and infos
with their ``"_<key>"`` masks, in all three autoreset modes (``tests/envs/test_vector_sync.py``):

- ``NEXT_STEP`` (default of the flight ids): the step after a sub-env terminated or was
  truncated resets it and returns its first observation with reward 0 and terminated =
  truncated = False (its action is ignored; its info holds the reset's ``v0`` and ``wind``);
- ``SAME_STEP`` (default of the one-shot gait id): a sub-env that ends is reset in the same
  step; ``info["final_obs"]`` (object array) and ``info["final_info"]`` hold its last
  observation and info;
- ``DISABLED``: stepping a sub-env that ended raises until it is reset with
  ``reset(options={"reset_mask": mask})``.

Sub-env i reset with ``seed = s + i`` (what ``reset(seed=s)`` does) draws what a single env
reset with ``seed = s + i`` draws. Truncation after ``max_episode_steps`` (from the registry)
is done here, as the ``TimeLimit`` wrapper does it for the single env (truncated is set even
if the last step also terminated).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from flapgym.envs.engine import FlightEngine
from flapgym.envs.flight import RENDER_FPS, check_action, check_reset_options
from flapgym.envs.options import EnvOptions
from flapgym.envs.task import FlightTask, GaitTask, Task
from flapgym.errors import FlapgymValueError

__all__ = ["FlightVectorEnv", "GaitVectorEnv"]


def _masked(n: int, rows: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    full = np.zeros((n,) + values.shape[1:], dtype=values.dtype)
    full[rows] = values
    mask = np.zeros(n, bool)
    mask[rows] = True
    return full, mask


class FlightVectorEnv(VectorEnv):
    """N :class:`~flapgym.envs.flight.FlightEnv` flights in one batched simulator call.

    Same arguments as ``FlightEnv`` plus ``num_envs``, ``max_episode_steps`` (truncation;
    None: never) and ``autoreset_mode``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": RENDER_FPS, "autoreset_mode": AutoresetMode.NEXT_STEP}
    task_class: type[Task] = FlightTask
    _default_autoreset = AutoresetMode.NEXT_STEP

    def __init__(self, num_envs: int = 1, task: Task | Any = None, *,
                 max_episode_steps: int | None = None,
                 autoreset_mode: AutoresetMode | str | None = None,
                 render_mode: str | None = None, options: EnvOptions | None = None, **kwargs: Any):
        if not (isinstance(num_envs, (int, np.integer)) and not isinstance(num_envs, bool) and num_envs >= 1):
            raise FlapgymValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        self.num_envs = int(num_envs)
        self.engine = FlightEngine(task, self.num_envs, options=options, kind=self.task_class, **kwargs)
        self.autoreset_mode = AutoresetMode(self._default_autoreset if autoreset_mode is None else autoreset_mode)
        self.metadata = dict(self.metadata, autoreset_mode=self.autoreset_mode,
                             render_fps=max(1, int(round(float(self.engine.task.ref_gait.f)))))
        if max_episode_steps is not None and int(max_episode_steps) < 1:
            raise FlapgymValueError(f"max_episode_steps must be >= 1 or None, got {max_episode_steps!r}")
        self.max_episode_steps = None if max_episode_steps is None else int(max_episode_steps)
        k = self.engine.action_dim
        self.single_action_space = spaces.Box(-1.0, 1.0, (k,), np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        lo, hi = self.engine.obs_bounds()
        self.single_observation_space = spaces.Box(lo, hi, dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        if self.engine.options.body == "free":  # the renderer draws the prescribed thorax: no render modes
            self.metadata = dict(self.metadata, render_modes=[])
        if render_mode is not None and self.engine.options.body == "free":
            raise FlapgymValueError("render_mode must be None for a free-thorax env (the renderer draws the thorax's "
                                    "prescribed law, not the free attitude)")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise FlapgymValueError(f"render_mode must be one of {self.metadata['render_modes']} or None")
        self.render_mode = render_mode
        self._rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self._elapsed = np.zeros(self.num_envs, dtype=np.int64)
        self._ended = np.zeros(self.num_envs, dtype=bool)  # terminated or truncated at the last step
        self._started = False  # step() before the first reset() is refused, as the single env does
        self._renderer = None

    @property
    def task(self) -> Task:
        return self.engine.task

    @property
    def np_random(self):  # one generator per sub-env; this is the first
        return self._rngs[0]

    def _reset_info(self, rows: np.ndarray) -> dict[str, Any]:
        n = self.num_envs
        v0, m = _masked(n, rows, self.engine.v[rows].copy())
        wind, _ = _masked(n, rows, self.engine.wind(rows))
        return {"v0": v0, "_v0": m, "wind": wind, "_wind": m.copy()}

    def _reset_rows(self, rows: np.ndarray) -> None:
        self.engine.reset_rows(rows, [self._rngs[i] for i in rows])
        self._elapsed[rows] = 0
        self._ended[rows] = False

    def reset(self, *, seed: int | Sequence[int | None] | None = None, options: dict[str, Any] | None = None):
        n = self.num_envs
        if seed is None:
            seeds = [None] * n
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise FlapgymValueError(f"seed must be an int or a list of {n} seeds, got {len(seeds)}")
        mask = np.ones(n, bool)
        check_reset_options(options, ("reset_mask",))
        if options and "reset_mask" in options:
            mask = options["reset_mask"]
            if not isinstance(mask, np.ndarray):
                raise TypeError(f"options['reset_mask'] must be a numpy array, got {type(mask)}")
            if mask.shape != (n,):
                raise FlapgymValueError(f"options['reset_mask'] must have shape ({n},), got {mask.shape}")
            if mask.dtype != np.bool_:
                raise TypeError(f"options['reset_mask'] must have dtype bool, got {mask.dtype}")
            if not mask.any():
                raise FlapgymValueError("options['reset_mask'] must have at least one True entry")
        rows = np.flatnonzero(mask)
        for i in rows:
            if seeds[i] is not None:
                self._rngs[i] = seeding.np_random(seeds[i])[0]
        self._reset_rows(rows)
        self._started = True
        obs = self.engine.obs.copy()
        return obs, self._reset_info(rows)

    def step(self, actions: Any):
        if not self._started:
            raise RuntimeError("call reset() before step(): the episodes have not started")
        n = self.num_envs
        a, clipped = check_action(actions, (n, self.engine.action_dim))
        mode = self.autoreset_mode
        if mode == AutoresetMode.DISABLED and self._ended.any():
            raise RuntimeError(f"sub-env(s) {np.flatnonzero(self._ended).tolist()} ended (terminated or truncated); "
                               "with AutoresetMode.DISABLED reset them first: reset(options={'reset_mask': mask})")
        restart = np.flatnonzero(self._ended) if mode == AutoresetMode.NEXT_STEP else np.zeros(0, np.int64)
        if restart.size:
            self._reset_rows(restart)
        active = np.ones(n, bool)
        active[restart] = False
        rows = np.flatnonzero(active)
        reward = np.zeros(n)
        terminated = np.zeros(n, bool)
        truncated = np.zeros(n, bool)
        info: dict[str, Any] = {}
        if rows.size:
            out = self.engine.step(a[rows], rows, [self._rngs[i] for i in rows])
            reward[rows] = out["reward"]
            terminated[rows] = out["terminated"]
            self._elapsed[rows] += 1
            if self.max_episode_steps is not None:
                truncated[rows] = self._elapsed[rows] >= self.max_episode_steps
            for key, val in out["info"].items():
                info[key], info["_" + key] = _masked(n, rows, val)
            info["action_clipped"], info["_action_clipped"] = _masked(n, rows, clipped[rows])
        if restart.size:  # the reset's info of the restarted rows
            self._merge(info, restart, self._reset_info(restart))
        done = terminated | truncated
        self._ended = done.copy()
        obs = self.engine.obs.copy()
        if mode == AutoresetMode.SAME_STEP and done.any():
            ended = np.flatnonzero(done)
            final_obs = np.full(n, None, dtype=object)
            for i in ended:
                final_obs[i] = obs[i].copy()
            final_info = {}
            for key in [k for k in info if not k.startswith("_")]:
                final_info[key], final_info["_" + key] = _masked(n, ended, info[key][ended])
                # an ended row's step info moves to final_info; its top-level info is the reset's
                info[key][ended] = 0
                info["_" + key][ended] = False
                if not info["_" + key].any():
                    del info[key], info["_" + key]
            self._reset_rows(ended)
            obs = self.engine.obs.copy()
            info["final_obs"], info["_final_obs"] = final_obs, done.copy()
            info["final_info"], info["_final_info"] = final_info, done.copy()
            self._merge(info, ended, self._reset_info(ended))
        return obs, reward, terminated, truncated, info

    @staticmethod
    def _merge(info: dict[str, Any], rows: np.ndarray, extra: dict[str, Any]) -> None:
        """Put ``extra``'s values of ``rows`` into ``info`` (creating keys), masks set for ``rows``."""
        for key, val in extra.items():
            if key.startswith("_"):
                continue
            if key in info:
                info[key][rows] = val[rows]
                info["_" + key][rows] = True
            else:
                info[key], info["_" + key] = val, extra["_" + key].copy()

    def render(self):
        """A tuple of one RGB frame per sub-env (as Gymnasium's vector envs), or None without a render_mode."""
        if self.render_mode is None:
            return None
        from flapgym.envs.render import Renderer

        if self._renderer is None:
            self._renderer = Renderer(self.engine)
        return tuple(self._renderer.draw(i) for i in range(self.num_envs))

    def close_extras(self, **kwargs: Any) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class GaitVectorEnv(FlightVectorEnv):
    """N one-shot :class:`~flapgym.envs.flight.GaitEnv` bandits in one batched call: N gait
    evaluations per step. Every step terminates every sub-env, so the default autoreset
    here is SAME_STEP (with NEXT_STEP every other step would only reset)."""

    metadata = dict(FlightVectorEnv.metadata, autoreset_mode=AutoresetMode.SAME_STEP)
    task_class = GaitTask
    _default_autoreset = AutoresetMode.SAME_STEP
