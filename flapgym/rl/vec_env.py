"""Stable-Baselines3 adapter for the batched vector env (SB3 does not take a Gymnasium VectorEnv).

    from flapgym.rl import make_sb3_vec_env
    from stable_baselines3 import PPO
    venv = make_sb3_vec_env("flapgym/MonarchHover-v0", num_envs=16, seed=0)
    PPO("MlpPolicy", venv).learn(10_000)

:class:`SB3VecEnv` drives a :class:`~flapgym.envs.vector.FlightVectorEnv` in SAME_STEP
autoreset mode, which is SB3's convention: a sub-env that ends is reset in the same
step, its last observation is ``infos[i]["terminal_observation"]`` and
``infos[i]["TimeLimit.truncated"]`` says whether the time limit ended it. All N
wingbeats of a step still go through one batched simulator call. Needs
stable-baselines3 (``pip install flapgym[rl]``); importing this module imports it.

The N sub-envs are rows of one batched env, not N objects, so ``get_attr``/``set_attr``
read or write the batched env's attribute (one value, listed once per requested index),
``env_method("reset", indices=...)`` resets exactly those rows (one masked reset, returning
``(obs_i, info_i)`` per index) and any other ``env_method`` is called once on the batched
env, its result listed once per requested index.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

__all__ = ["SB3VecEnv", "make_sb3_vec_env"]


class SB3VecEnv(VecEnv):
    """An SB3 ``VecEnv`` over a flapgym vector env (``autoreset_mode`` SAME_STEP)."""

    def __init__(self, vector_env: Any):
        from gymnasium.vector import AutoresetMode

        self.venv = vector_env.unwrapped
        if self.venv.autoreset_mode != AutoresetMode.SAME_STEP:
            raise ValueError("SB3VecEnv needs a vector env made with autoreset_mode=AutoresetMode.SAME_STEP "
                             "(make_sb3_vec_env does this)")
        super().__init__(self.venv.num_envs, self.venv.single_observation_space, self.venv.single_action_space)
        self._actions: np.ndarray | None = None

    def reset(self):
        seeds = self._seeds if any(s is not None for s in self._seeds) else None
        obs, info = self.venv.reset(seed=seeds)
        self.reset_infos = [{k: info[k][i] for k in info if not k.startswith("_")} for i in range(self.num_envs)]
        self._reset_seeds()
        self._reset_options()
        return obs

    def seed_rows(self, seeds: Sequence[int | None]) -> None:
        """The seeds of the next :meth:`reset`, one per row (``seed(s)`` gives row i the seed
        s + i; a repeated value gives rows the same draw: common random numbers)."""
        seeds = list(seeds)
        if len(seeds) != self.num_envs:
            raise ValueError(f"seeds must have one entry per row ({self.num_envs}), got {len(seeds)}")
        self._seeds = [None if s is None else int(s) for s in seeds]

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        obs, rew, term, trunc, info = self.venv.step(self._actions)
        dones = term | trunc
        infos: list[dict[str, Any]] = []
        final = info.get("final_info", info)
        for i in range(self.num_envs):
            src = final if dones[i] else info
            d = {k: src[k][i] for k in src if not k.startswith("_") and k not in ("final_obs", "final_info")}
            if dones[i]:
                d["terminal_observation"] = info["final_obs"][i]
                d["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
            infos.append(d)
        return obs, rew.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        value = getattr(self.venv, attr_name)
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        idx = list(self._get_indices(indices))
        if method_name == "reset":
            return self._reset_rows(idx, *method_args, **method_kwargs)
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result for _ in idx]

    def _reset_rows(self, idx: list[int], *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Reset only the rows ``idx`` (a masked reset of the batched env)."""
        mask = np.zeros(self.num_envs, dtype=bool)
        mask[idx] = True
        seeds = None if seed is None else [seed + j if mask[j] else None for j in range(self.num_envs)]
        obs, info = self.venv.reset(seed=seeds, options={**(options or {}), "reset_mask": mask})
        return [(obs[i], {k: info[k][i] for k in info if not k.startswith("_")}) for i in idx]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        frames = self.venv.render()  # a tuple of frames, one per row, as Gymnasium's vector envs
        return list(frames) if frames is not None else [None] * self.num_envs


def make_sb3_vec_env(env_id: str, num_envs: int = 8, seed: int | None = None, **kwargs: Any) -> SB3VecEnv:
    """``gymnasium.make_vec(env_id, num_envs, autoreset_mode=SAME_STEP, **kwargs)`` as an SB3 VecEnv."""
    import gymnasium as gym
    from gymnasium.vector import AutoresetMode

    import flapgym.envs  # noqa: F401  (registers the ids)

    venv = SB3VecEnv(gym.make_vec(env_id, num_envs=num_envs, autoreset_mode=AutoresetMode.SAME_STEP, **kwargs))
    if seed is not None:
        venv.seed(seed)
    return venv
