"""Residual actions: the agent corrects a baseline controller's action (residual RL).

With ``gymnasium.make(id, residual="lqr")`` (or ``"scheduled-lqr"`` on
``flapgym/MonarchCruise-v0``) every wingbeat flies

    a_flown = clip(base(obs) + a, -1, 1)

where ``obs`` is the observation the agent acted on (the engine's last observation of the
row, so sensor noise reaches the base and the agent alike) and ``base`` the baseline:

- ``"lqr"``: the LQR of the task's nominal gait (:func:`flapgym.baselines.lqr.design_lqr`; the
  gust tasks: the task's own inputs; the free hover tasks: the 12-state free-thorax design on
  :data:`~flapgym.baselines.lqr.FREE_ENV_INPUTS`, symmetric and left-right inputs);
- ``"scheduled-lqr"``: the cruise task's interpolated gait plus the LQR of the nearest sweep
  speed (:class:`flapgym.baselines.cruise.ScheduledLQRController`).

So a = 0 flies the baseline exactly, and a linear policy started at zero (ARS's
``zero_policy``) starts as the LQR and learns a correction to it. The observation and the
action space are the env's own; ``info["gait_params"]`` is the flown gait. The base is
designed once per engine (the batched vector env: once for all its rows), well under a
second of CPU once the simulator is compiled.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

from flapgym.errors import FlapgymValueError

__all__ = ["RESIDUAL_BASES", "residual_base", "lqr_controller", "ResidualPolicy", "run_residual"]

#: the baselines an env's actions can be residuals to
RESIDUAL_BASES = ("lqr", "scheduled-lqr")


def lqr_controller(env: Any):
    """The LQR controller of a flight env (or engine) on its nominal gait: the free-thorax
    design on the free hover tasks, the prescribed-thorax one otherwise."""
    from flapgym.baselines.lqr import FREE_ENV_INPUTS, design_lqr

    eng = getattr(env, "engine", None) or getattr(getattr(env, "unwrapped", None), "engine", None) or env
    if eng.options.body == "free":
        d = design_lqr(eng.insect, eng.ref_gait, inputs=FREE_ENV_INPUTS, body="free")
    else:
        d = design_lqr(eng.insect, eng.ref_gait, task=eng.task.name)
    return d.controller(SimpleNamespace(engine=eng))


def residual_base(engine: Any, name: str):
    """The baseline controller ``name`` (:data:`RESIDUAL_BASES`) bound to ``engine``."""
    from flapgym.envs.cruise import CruiseTask
    from flapgym.envs.task import FlightTask

    cruise = isinstance(engine.task, CruiseTask)
    if name == "scheduled-lqr":
        if not cruise:
            raise FlapgymValueError("residual='scheduled-lqr' is the cruise task's (flapgym/MonarchCruise-v0); "
                                    "use residual='lqr' on the gust and free hover tasks")
        from flapgym.baselines.cruise import ScheduledLQRController

        return ScheduledLQRController(SimpleNamespace(engine=engine))
    if name == "lqr":
        if cruise:
            raise FlapgymValueError("the cruise task's residual base is residual='scheduled-lqr' (one LQR per "
                                    "sweep speed), not 'lqr'")
        if not isinstance(engine.task, FlightTask):
            raise FlapgymValueError("residual='lqr' needs a flight task (the one-shot gait env has no state to feed back)")
        return lqr_controller(engine)
    raise FlapgymValueError(f"residual must be None or one of {list(RESIDUAL_BASES)}, got {name!r}")


class ResidualPolicy:
    """A policy trained on a residual env, flown on the plain env: ``predict`` returns
    clip(base(obs) + policy(obs), -1, 1), the action the residual env flies (so the plain env
    with this policy and the residual env with ``policy`` fly the same wingbeats).

    :func:`flapgym.evaluation.robustness.load_controller` wraps a model zip in one when the
    run's ``config.yml`` (next to the zip or one folder up) names a ``residual`` base and the
    env it is flown on has none."""

    def __init__(self, policy: Any, base: Any, name: str):
        self.policy, self.base, self.name = policy, base, str(name)
        self.observation_space = getattr(policy, "observation_space", None)
        self.action_space = getattr(policy, "action_space", None)

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        import numpy as np

        a, state = self.policy.predict(obs, state=state, episode_start=episode_start, deterministic=deterministic)
        o = np.asarray(obs, dtype=np.float32)
        b, _ = self.base.predict(o)
        out = np.clip(np.asarray(b, dtype=float) + np.asarray(a, dtype=float), -1.0, 1.0)
        return out.astype(np.float32), state


def run_residual(model_path: Any) -> str | None:
    """The ``residual`` env keyword a model zip was trained with, from its run's
    ``config.yml`` (agents/train.py writes it next to ``best_model.zip``'s folder), or None."""
    from pathlib import Path

    p = Path(model_path)
    for d in (p.parent, p.parent.parent):
        conf = d / "config.yml"
        if conf.is_file():
            import yaml

            try:
                data = yaml.safe_load(conf.read_text()) or {}
            except (OSError, yaml.YAMLError):
                return None
            kw = data.get("env_kwargs") if isinstance(data, dict) else None
            r = kw.get("residual") if isinstance(kw, dict) else None
            return None if r is None else str(r)
    return None
