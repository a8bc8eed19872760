"""Batched vector environments: N flights stepped in one compiled, multi-threaded call.

``gymnasium.make_vec("flapgym/MonarchHover-v0", num_envs=64)`` builds a
:class:`FlightVectorEnv` (the ids' ``vector_entry_point``). All N wingbeats of a step
go through one call of :func:`flapgym.sim.core.run_batch` (numba ``prange`` over the
flights, so both cores of a 2-core machine work), and the reward/termination are the
same numpy code as the single env's. Sub-env i reset with ``seed = s + i`` (what
``reset(seed=s)`` does) gives the same observations, rewards and infos as a single
env reset with ``seed = s + i`` and fed the same actions.

Autoreset. ``autoreset_mode`` (keyword; default ``AutoresetMode.NEXT_STEP``, the
Gymnasium default, for the flight envs and SAME_STEP for the one-shot gait env): with NEXT_STEP, the step after a sub-env terminated or was
truncated resets it and returns its first observation with reward 0 and
terminated = truncated = False (its action is ignored). With SAME_STEP, a sub-env that
ends is reset in the same step: the returned observation is the new episode's first,
and ``info["final_obs"]`` / ``info["final_info"]`` hold the last ones (masks
``info["_final_obs"]``). Truncation after ``max_episode_steps`` (from the registry)
is done here (the single env gets it from Gymnasium's ``TimeLimit``).

Infos are dicts of arrays with a leading num_envs axis and a boolean ``"_<key>"`` mask
(Gymnasium's vector-info convention); rows that were reset in a NEXT_STEP step have
the mask False.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from flapgym.envs.engine import DEFAULT_N_SAMPLES, DEFAULT_SIM_RTOL, FlightEngine
from flapgym.envs.flight import RENDER_FPS, _engine_kwargs, check_action
from flapgym.envs.tasks import Task
from flapgym.errors import FlapgymValueError

__all__ = ["FlightVectorEnv", "GaitVectorEnv"]


class FlightVectorEnv(VectorEnv):
    """N :class:`~flapgym.envs.flight.FlightEnv` flights in one batched simulator call.

    Same arguments as ``FlightEnv`` plus ``num_envs``, ``max_episode_steps`` (truncation;
    None: never) and ``autoreset_mode``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": RENDER_FPS, "autoreset_mode": AutoresetMode.NEXT_STEP}
    _mode = "flight"
    _default_autoreset = AutoresetMode.NEXT_STEP

    def __init__(self, num_envs: int = 1, task: Task | str = "monarch-hover", *,
                 max_episode_steps: int | None = None,
                 autoreset_mode: AutoresetMode | str | None = None,
                 render_mode: str | None = None, abdomen: bool = True,
                 action_params: Sequence[str] | None = None, reset_noise_scale: float = 0.05,
                 body_rate_frame: str = "paper", wing_centroid: str = "paper",
                 wind: Sequence[float] = (0.0, 0.0, 0.0), gust_std: float | Sequence[float] = 0.0,
                 gust_correlation: float = 0.9, sim_rtol: float = DEFAULT_SIM_RTOL,
                 n_samples: int = DEFAULT_N_SAMPLES, **reward_and_envelope: Any):
        kw = _engine_kwargs(dict(reward_and_envelope))
        unknown = set(kw) - {"reward", "envelope"}
        if unknown:
            raise FlapgymValueError(f"unknown argument(s) {sorted(unknown)}")
        self.num_envs = int(num_envs)
        self.engine = FlightEngine(
            task, self.num_envs, mode=self._mode, abdomen=abdomen, action_params=action_params,
            reset_noise_scale=reset_noise_scale, body_rate_frame=body_rate_frame,
            wing_centroid=wing_centroid, wind=wind, gust_std=gust_std,
            gust_correlation=gust_correlation, sim_rtol=sim_rtol, n_samples=n_samples, **kw,
        )
        self.autoreset_mode = AutoresetMode(self._default_autoreset if autoreset_mode is None else autoreset_mode)
        self.metadata = dict(self.metadata, autoreset_mode=self.autoreset_mode)
        if max_episode_steps is not None and int(max_episode_steps) < 1:
            raise FlapgymValueError(f"max_episode_steps must be >= 1 or None, got {max_episode_steps!r}")
        self.max_episode_steps = None if max_episode_steps is None else int(max_episode_steps)
        k = self.engine.action_dim
        self.single_action_space = spaces.Box(-1.0, 1.0, (k,), np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        lo, hi = self.engine.obs_bounds()
        self.single_observation_space = spaces.Box(lo, hi, dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise FlapgymValueError(f"render_mode must be one of {self.metadata['render_modes']} or None")
        self.render_mode = render_mode
        self._rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self._elapsed = np.zeros(self.num_envs, dtype=np.int64)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._renderer = None

    @property
    def np_random(self):  # one generator per sub-env; this is the first
        return self._rngs[0]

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
        if options and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"], dtype=bool)
            if mask.shape != (n,):
                raise FlapgymValueError(f"options['reset_mask'] must have shape ({n},)")
        rows = np.flatnonzero(mask)
        for i in rows:
            if seeds[i] is not None:
                self._rngs[i] = seeding.np_random(seeds[i])[0]
        self.engine.reset_rows(rows, [self._rngs[i] for i in rows])
        self._elapsed[rows] = 0
        self._autoreset[rows] = False
        obs, _ = self.engine.observe()
        info = {"v0": self.engine.v.copy(), "wind": self.engine.wind_mean + self.engine.gust,
                "_v0": mask.copy(), "_wind": mask.copy()}
        return obs, info

    def step(self, actions: Any):
        n = self.num_envs
        a, clipped = check_action(actions, (n, self.engine.action_dim))
        reward = np.zeros(n)
        terminated = np.zeros(n, bool)
        truncated = np.zeros(n, bool)
        reset_rows = np.flatnonzero(self._autoreset) if self.autoreset_mode == AutoresetMode.NEXT_STEP else np.zeros(0, np.int64)
        if reset_rows.size:
            self.engine.reset_rows(reset_rows, [self._rngs[i] for i in reset_rows])
            self._elapsed[reset_rows] = 0
        active = np.ones(n, bool)
        active[reset_rows] = False
        rows = np.flatnonzero(active)
        info: dict[str, Any] = {}
        if rows.size:
            out = self.engine.step(a[rows], rows, [self._rngs[i] for i in rows])
            reward[rows] = out["reward"]
            terminated[rows] = out["terminated"]
            self._elapsed[rows] += 1
            if self.max_episode_steps is not None:
                truncated[rows] = (self._elapsed[rows] >= self.max_episode_steps) & ~terminated[rows]
            for key, val in out["info"].items():
                full = np.zeros((n,) + val.shape[1:], dtype=val.dtype)
                full[rows] = val
                info[key] = full
                info["_" + key] = active.copy()
            info["action_clipped"] = clipped & active
            info["_action_clipped"] = active.copy()
        done = terminated | truncated
        obs, _ = self.engine.observe()
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            self._autoreset = done.copy()
        else:  # SAME_STEP
            ended = np.flatnonzero(done)
            if ended.size:
                final_obs = obs.copy()
                final_info = {k: v.copy() for k, v in info.items()}
                self.engine.reset_rows(ended, [self._rngs[i] for i in ended])
                self._elapsed[ended] = 0
                obs, _ = self.engine.observe()
                info["final_obs"] = final_obs
                info["_final_obs"] = done.copy()
                info["final_info"] = final_info
                info["_final_info"] = done.copy()
        return obs, reward, terminated, truncated, info

    def render(self):
        if self.render_mode is None:
            return None
        from flapgym.envs.render import Renderer

        if self._renderer is None:
            self._renderer = Renderer(self.engine)
        return self._renderer.draw(0)

    def close_extras(self, **kwargs: Any) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class GaitVectorEnv(FlightVectorEnv):
    """N one-shot :class:`~flapgym.envs.flight.GaitEnv` bandits in one batched call: N gait
    evaluations per step. Every step terminates every sub-env, so the default autoreset
    here is SAME_STEP (with NEXT_STEP every other step would only reset)."""

    metadata = dict(FlightVectorEnv.metadata, autoreset_mode=AutoresetMode.SAME_STEP)
    _mode = "gait"
    _default_autoreset = AutoresetMode.SAME_STEP
