"""Stable-Baselines3 glue for flapgym (needs ``pip install flapgym[rl]``).

Importing this subpackage imports SB3 and torch; ``import flapgym`` and the envs never do.

- :class:`SB3VecEnv`, :func:`make_sb3_vec_env`: the batched vector env as an SB3 ``VecEnv``.
- :class:`SACAnneal`: SAC's target entropy and learning rate lowered over training
  (rl-zoo3 reads it from a hyperparameter file's ``callback`` key as ``flapgym.rl.SACAnneal``).
- :class:`SteadyEvalCallback`: keeps the policy with the lowest steady J (the task's
  objective) among periodic evaluations that hold the start.
- :class:`ValidationCallback`: keeps the policy with the highest mean return on a fixed set
  of validation episodes (the same resets at every evaluation).
- :class:`AtomicCheckpoint`, :func:`load_latest_checkpoint`: checkpoints every N steps and
  every few minutes of wall time, written atomically; resume falls back past a corrupt one.
- :class:`WallClockBudget`: stop training when a wall-time budget is spent.
- :func:`rollout`, :func:`steady_figures`: a deterministic episode (SB3's ``evaluate_policy``)
  with flapgym's per-wingbeat figures, and its steady-state summary.
"""

from flapgym.rl.callbacks import (AtomicCheckpoint, LearningStartsNotice, SACAnneal, SteadyEvalCallback,
                                  ValidationCallback, WallClockBudget, load_latest_checkpoint)
from flapgym.rl.evaluation import rollout, steady_figures
from flapgym.rl.vec_env import SB3VecEnv, make_sb3_vec_env

__all__ = ["SB3VecEnv", "make_sb3_vec_env", "SACAnneal", "SteadyEvalCallback", "ValidationCallback", "AtomicCheckpoint",
           "load_latest_checkpoint", "WallClockBudget", "LearningStartsNotice", "rollout", "steady_figures"]
