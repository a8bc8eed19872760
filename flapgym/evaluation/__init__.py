"""Closed-loop evaluation: corrections around a nominal gait (:mod:`.nominal`), the gust task
(:mod:`.gust`) and the robustness protocol (:mod:`.robustness`). See docs/closed_loop.md.

This package module stays light: the ids are registered with string entry points.
"""

from __future__ import annotations

__all__ = ["GUST_IDS", "GUST_EPISODE_STEPS", "register_gust_envs"]

#: wingbeats per gust-task episode (kicks in wingbeats 5-60 leave at least 60 to settle)
GUST_EPISODE_STEPS = 120
#: gust-task id -> flight task
GUST_IDS = {"flapgym/MonarchHoverGust-v0": "monarch-hover", "flapgym/MonarchClimbGust-v0": "monarch-climb"}


def register_gust_envs() -> None:
    """Register the gust ids with Gymnasium (idempotent)."""
    from gymnasium.envs.registration import register, registry

    for env_id, task in GUST_IDS.items():
        if env_id not in registry:
            register(id=env_id, entry_point="flapgym.evaluation.gust:GustEnv",
                     vector_entry_point="flapgym.evaluation.gust:GustVectorEnv",
                     max_episode_steps=GUST_EPISODE_STEPS, kwargs={"task": task})
