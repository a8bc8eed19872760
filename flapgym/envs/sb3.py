"""Stable-Baselines3 adapter for the batched vector env (SB3 does not take a Gymnasium VectorEnv).

    from flapgym.envs.sb3 import make_sb3_vec_env
    from stable_baselines3 import PPO
    venv = make_sb3_vec_env("flapgym/MonarchHover-v0", num_envs=16, seed=0)
    PPO("MlpPolicy", venv).learn(10_000)

:class:`SB3VecEnv` drives a :class:`~flapgym.envs.vector.FlightVectorEnv` in SAME_STEP
autoreset mode, which is SB3's convention: a sub-env that ends is reset in the same
step, its last observation is ``infos[i]["terminal_observation"]`` and
``infos[i]["TimeLimit.truncated"]`` says whether the time limit ended it. All N
wingbeats of a step still go through one batched simulator call. Needs
stable-baselines3 (``pip install flapgym[rl]``); importing this module imports it.

:class:`SACAnneal` is a training callback (rl-zoo3 reads it from a hyperparameter file's
``callback`` key) that lowers SAC's target entropy and learning rate over training.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

__all__ = ["SB3VecEnv", "make_sb3_vec_env", "SACAnneal"]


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
        return [getattr(self.venv, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        return [getattr(self.venv, method_name)(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [self.venv.render()] + [None] * (self.num_envs - 1)


def make_sb3_vec_env(env_id: str, num_envs: int = 8, seed: int | None = None, **kwargs: Any) -> SB3VecEnv:
    """``gymnasium.make_vec(env_id, num_envs, autoreset_mode=SAME_STEP, **kwargs)`` as an SB3 VecEnv."""
    import gymnasium as gym
    from gymnasium.vector import AutoresetMode

    import flapgym.envs  # noqa: F401

    venv = SB3VecEnv(gym.make_vec(env_id, num_envs=num_envs, autoreset_mode=AutoresetMode.SAME_STEP, **kwargs))
    if seed is not None:
        venv.seed(seed)
    return venv


class SACAnneal(BaseCallback):
    """Anneal SAC's target entropy and learning rate linearly with the step count.

    From ``target_entropy_start`` / ``learning_rate_start`` at step 0 to
    ``target_entropy_end`` / ``learning_rate_end`` at step ``steps``, constant after.
    The values are a function of ``model.num_timesteps`` only, so a resumed run
    continues the same schedule and a fixed seed gives the same run. The learning
    rate applies to the actor, critic and entropy-coefficient optimizers (SAC's
    ``lr_schedule``). In an rl-zoo3 hyperparameter file::

        callback:
          - flapgym.envs.sb3.SACAnneal:
              target_entropy_start: -36.0
              target_entropy_end: -90.0
              learning_rate_start: 0.0005
              learning_rate_end: 0.0001
              steps: 60000

    Why: a SAC policy's mean settles where the entropy-smoothed Q is best; with the
    exploration noise of early training that is not the energy optimum, and lowering
    the noise late in training moves the deterministic gait closer to it (docs/agents.md).
    """

    def __init__(self, target_entropy_start: float, target_entropy_end: float, learning_rate_start: float,
                 learning_rate_end: float, steps: int, verbose: int = 0):
        super().__init__(verbose)
        vals = dict(target_entropy_start=target_entropy_start, target_entropy_end=target_entropy_end,
                    learning_rate_start=learning_rate_start, learning_rate_end=learning_rate_end)
        for k, v in vals.items():
            if not (isinstance(v, (int, float)) and np.isfinite(v)):
                raise ValueError(f"SACAnneal: {k} must be a finite number, got {v!r}")
        for k in ("learning_rate_start", "learning_rate_end"):
            if vals[k] <= 0:
                raise ValueError(f"SACAnneal: {k} must be > 0, got {vals[k]!r}")
        if not (isinstance(steps, int) and steps >= 1):
            raise ValueError(f"SACAnneal: steps must be an integer >= 1, got {steps!r}")
        self.te0, self.te1 = float(target_entropy_start), float(target_entropy_end)
        self.lr0, self.lr1 = float(learning_rate_start), float(learning_rate_end)
        self.steps = steps

    def values(self, num_timesteps: int) -> tuple[float, float]:
        """(target entropy, learning rate) at ``num_timesteps``."""
        frac = min(1.0, max(0.0, num_timesteps / self.steps))
        return self.te0 + frac * (self.te1 - self.te0), self.lr0 + frac * (self.lr1 - self.lr0)

    def _apply(self) -> None:
        te, lr = self.values(self.model.num_timesteps)
        self.model.target_entropy = te
        self.model.lr_schedule = _Constant(lr)

    def _on_training_start(self) -> None:
        if not hasattr(self.model, "target_entropy"):
            raise TypeError(f"SACAnneal works with SAC, not {type(self.model).__name__}")
        self._apply()

    def _on_step(self) -> bool:
        self._apply()
        return True


class _Constant:
    """A picklable constant schedule (SB3 saves ``lr_schedule`` with the model)."""

    def __init__(self, value: float):
        self.value = value

    def __call__(self, progress_remaining: float) -> float:
        return self.value
