"""Deterministic evaluation rollouts with flapgym's per-wingbeat figures.

:func:`rollout` flies one deterministic episode through SB3's ``evaluate_policy`` (its
per-step callback collects the env's ``info``); :func:`steady_figures` summarises the last
wingbeats (the steady state): the task's objective J, the periodicity (|dv|, position drift
per wingbeat) and how far the insect is from its start.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["make_eval_env", "rollout", "steady_figures", "optimizer_reference", "STEADY_WINGBEATS"]

STEADY_WINGBEATS = 10  # the wingbeats at the end of a rollout that count as its steady state


def make_eval_env(env_id: str, env_kwargs: dict[str, Any] | None, wingbeats: int, noise: float = 0.0):
    """``gymnasium.make(env_id)`` with ``wingbeats`` steps and reset noise ``noise`` (default
    none: the rollout starts from the task's start)."""
    import gymnasium as gym

    import flapgym.envs  # noqa: F401  (registers the ids)

    kw = dict(env_kwargs or {})
    kw["reset_noise_scale"] = noise
    return gym.make(env_id, max_episode_steps=wingbeats, **kw)


def rollout(model, env, seed: int = 0) -> list[dict[str, Any]]:
    """One deterministic episode of ``model`` on the single env ``env`` (SB3's
    ``evaluate_policy``); one dict per wingbeat with the env's info figures, the velocity
    the wingbeat started from (``v_start``, info ``v0``) and the position error it started
    from (``e_start``: the previous wingbeat's; zero for the first, the task's start)."""
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.vec_env import DummyVecEnv

    venv = DummyVecEnv([lambda: env])
    venv.seed(seed)
    rows: list[dict[str, Any]] = []

    def collect(loc: dict[str, Any], _glob: dict[str, Any]) -> None:
        if rows and rows[-1]["_done"]:
            return  # evaluate_policy steps the other envs on; there is one
        info, a, done = loc["infos"][0], loc["actions"][0], bool(loc["dones"][0])
        e_start = rows[-1]["position_error"] if rows else [0.0, 0.0, 0.0]
        rows.append({
            "reward": float(loc["rewards"][0]), "J": float(info["J"]), "dv": np.asarray(info["dv"]).tolist(),
            "position_error": np.asarray(info["position_error"]).tolist(), "mean_power": float(info["mean_power"]),
            "gait_params": np.asarray(info["gait_params"]).tolist(), "v_start": np.asarray(info["v0"]).tolist(),
            "e_start": list(e_start), "action": np.asarray(a, float).tolist(),
            "terminated": done and not info.get("TimeLimit.truncated", False), "_done": done,
        })

    evaluate_policy(model, venv, n_eval_episodes=1, deterministic=True, callback=collect, warn=False)
    for r in rows:
        del r["_done"]
    return rows


def steady_figures(rows: list[dict[str, Any]], last: int = STEADY_WINGBEATS) -> dict[str, Any]:
    """Figures over the last ``last`` wingbeats (the steady state) of a :func:`rollout`."""
    tail = rows[-last:]
    e = np.array([r["position_error"] for r in rows])
    drift = np.linalg.norm(np.diff(e, axis=0), axis=1) if len(e) > 1 else np.array([np.nan])
    return {
        "wingbeats": len(rows),
        "terminated": rows[-1]["terminated"],
        "J_mean": float(np.mean([r["J"] for r in tail])),
        "dv_max": float(np.max([np.linalg.norm(r["dv"]) for r in tail])),
        "position_drift_per_wingbeat_max": float(np.max(drift[-last:])),
        "position_error_final": float(np.linalg.norm(e[-1])),
        "position_error_max": float(np.max(np.linalg.norm(e[-last:], axis=1))),
        "mean_power": float(np.mean([r["mean_power"] for r in tail])),
        "reward_mean": float(np.mean([r["reward"] for r in tail])),
    }


def optimizer_reference(env_id: str, env_kwargs: dict[str, Any] | None = None) -> tuple[str, float] | None:
    """The optimizer's gait of an env's problem and its J, as the yardstick of a learned gait:
    ``(gait name, J)`` for the shipped optimizer gait of the env's task
    (``flapgym/data/gaits/optimized/<task>[-fixed-abdomen].yaml``, ``flapgym optimize``), J on
    the paper's 1001-sample grid (eq 19); None when the package ships none for that task."""
    import gymnasium as gym

    import flapgym.envs  # noqa: F401  (registers the ids)
    from flapgym.envs.gust import optimizer_gait_path
    from flapgym.model.gait import load_gait
    from flapgym.sim.simulate import simulate

    env = gym.make(env_id, **(env_kwargs or {}))
    try:
        task = env.unwrapped.task
        abdomen = bool(task.options.abdomen)
        path = optimizer_gait_path(task.name, abdomen)
        if path is None:
            return None
        gait = load_gait(path)
        return path.stem, float(simulate(task.insect, gait, abdomen=abdomen, options=task.options.model_options()).J)
    finally:
        env.close()
