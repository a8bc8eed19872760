"""Gymnasium environments: one step per wingbeat of a flapping-wing insect.

Importing this module registers the ids below (string entry points, so nothing heavy
is imported until an env is made)::

    import gymnasium as gym
    import flapgym.envs  # or gym.make("flapgym:flapgym/MonarchHover-v0")
    env = gym.make("flapgym/MonarchHover-v0")
    venv = gym.make_vec("flapgym/MonarchHover-v0", num_envs=64)  # one batched call per step

See :class:`flapgym.envs.flight.FlightEnv` for the spaces, rewards and arguments,
and ``docs/envs.md``. An installed flapgym registers the ids whenever gymnasium is
imported, also in fresh worker processes that never import flapgym (``_flapgym_hook``, run at
interpreter start by the ``flapgym-gymnasium.pth`` the wheel installs; Gymnasium >= 1.0 reads
no entry-point plugins). From a source tree on ``PYTHONPATH``, ``import flapgym`` (before or
after gymnasium) or the ``"flapgym:..."`` form of ``gym.make`` registers them in that process.
"""

from __future__ import annotations

__all__ = ["register_envs", "ENV_IDS", "MAX_EPISODE_STEPS", "REWARD_THRESHOLDS", "GUST_IDS", "GUST_DEFAULTS",
           "GUST_EPISODE_STEPS", "CRUISE_IDS", "CRUISE_DEFAULTS", "CRUISE_EPISODE_STEPS", "FREE_IDS"]

#: wingbeats per episode of every flight id (``Task.max_episode_steps``)
MAX_EPISODE_STEPS = 100

#: id -> (task, kwargs of the entry point)
_FLIGHT_IDS = {
    "flapgym/MonarchHover-v0": "monarch-hover",
    "flapgym/MonarchClimb-v0": "monarch-climb",
    "flapgym/HawkmothHover-v0": "hawkmoth-hover",
    "flapgym/BumblebeeHover-v0": "bumblebee-hover",
    "flapgym/FruitflyHover-v0": "fruitfly-hover",
}
_GAIT_IDS = {"flapgym/MonarchHoverGait-v0": "monarch-hover"}
ENV_IDS: tuple[str, ...] = tuple(_FLIGHT_IDS) + tuple(_GAIT_IDS)
#: ``EnvSpec.reward_threshold``: 0.9 times the return of the task's paper gait flown open loop
#: from its published v0 without reset noise over one episode, rounded down (to 0.1; the
#: one-shot id to 0.01). Past it a policy earns at least 90% of the paper gait's reward per
#: wingbeat. tests/envs/test_success.py recomputes them.
REWARD_THRESHOLDS = {
    "flapgym/MonarchHover-v0": 71.4, "flapgym/MonarchClimb-v0": 75.6, "flapgym/HawkmothHover-v0": 72.3,
    "flapgym/BumblebeeHover-v0": 72.1, "flapgym/FruitflyHover-v0": 71.8, "flapgym/MonarchHoverGait-v0": 0.71,
}

#: The gust task (:mod:`flapgym.envs.gust`): id -> its task class (not in ENV_IDS: the
#: goldens and the reward thresholds cover the paper's tasks)
GUST_IDS = {"flapgym/MonarchHoverGust-v0": "flapgym.envs.gust:HoverGustTask",
            "flapgym/MonarchClimbGust-v0": "flapgym.envs.gust:ClimbGustTask"}
#: wingbeats per gust-task episode (kicks in wingbeats 5-60 leave at least 60 to settle)
GUST_EPISODE_STEPS = 120
#: the gust ids' option defaults: gusts sigma = 0.5 mm/s at rho = 0.9 per wingbeat, no reset
#: noise (episodes start on the nominal gait's orbit); the kicks' defaults are GustTask's
GUST_DEFAULTS = {"gust_std": 0.0005, "gust_correlation": 0.9, "reset_noise_scale": 0.0}

#: The speed-commanded task (:mod:`flapgym.envs.cruise`): id -> its task class (not in ENV_IDS,
#: as the gust ids)
CRUISE_IDS = {"flapgym/MonarchCruise-v0": "flapgym.envs.cruise:CruiseTask"}
#: wingbeats per cruise episode (command steps at boundaries 40-60 and 90-110 leave 40 to settle)
CRUISE_EPISODE_STEPS = 150
#: the cruise id's option defaults: corrections of up to half of each parameter's interval
#: around the scheduled gait (room to reach either neighbouring sweep optimum), episodes start
#: on the scheduled gait's v0
CRUISE_DEFAULTS = {"nominal_scale": 0.5, "reset_noise_scale": 0.0}
#: The free-thorax tasks (:mod:`flapgym.envs.free_hover`): id -> (task class, episode length,
#: option defaults); not in ENV_IDS (the goldens and reward thresholds cover the paper's tasks)
FREE_IDS = {"flapgym/MonarchFreeHover-v0": ("flapgym.envs.free_hover:FreeHoverTask", MAX_EPISODE_STEPS, {}),
            "flapgym/MonarchFreeHoverGust-v0": ("flapgym.envs.free_hover:FreeHoverGustTask", GUST_EPISODE_STEPS,
                                                GUST_DEFAULTS),
            "flapgym/MonarchFreeHoverHard-v0": ("flapgym.envs.free_hover:FreeHoverHardTask", GUST_EPISODE_STEPS,
                                                GUST_DEFAULTS)}


def register_envs() -> None:
    """Register every flapgym id with Gymnasium (idempotent)."""
    from gymnasium.envs.registration import register, registry

    from flapgym.envs.tasks import TASKS

    flight = [(i, TASKS[t].max_episode_steps, REWARD_THRESHOLDS[i], {"task": t}) for i, t in _FLIGHT_IDS.items()]
    flight += [(i, GUST_EPISODE_STEPS, None, {"task": t, **GUST_DEFAULTS}) for i, t in GUST_IDS.items()]
    flight += [(i, CRUISE_EPISODE_STEPS, None, {"task": t, **CRUISE_DEFAULTS}) for i, t in CRUISE_IDS.items()]
    flight += [(i, steps, None, {"task": t, **kw}) for i, (t, steps, kw) in FREE_IDS.items()]
    for env_id, steps, threshold, kwargs in flight:
        if env_id not in registry:
            register(
                id=env_id,
                entry_point="flapgym.envs.flight:FlightEnv",
                vector_entry_point="flapgym.envs.vector:FlightVectorEnv",
                max_episode_steps=steps,
                reward_threshold=threshold,
                kwargs=kwargs,
            )
    for env_id, task in _GAIT_IDS.items():
        if env_id not in registry:
            register(
                id=env_id,
                entry_point="flapgym.envs.flight:GaitEnv",
                vector_entry_point="flapgym.envs.vector:GaitVectorEnv",
                # every step terminates; a TimeLimit of 1 would also flag it truncated
                reward_threshold=REWARD_THRESHOLDS[env_id],
                kwargs={"task": task},
            )


register_envs()
