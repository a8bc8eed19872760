"""Deprecated alias of :mod:`flapgym.rl` (the SB3 glue moved there; importing this module
imports SB3). Kept so that hyperparameter files and run folders written before the move
(``callback: flapgym.envs.sb3.SACAnneal``) still load."""

import warnings

from flapgym.rl import SACAnneal, SB3VecEnv, make_sb3_vec_env  # noqa: F401

warnings.warn("flapgym.envs.sb3 is deprecated: import from flapgym.rl", DeprecationWarning, stacklevel=2)

__all__ = ["SB3VecEnv", "make_sb3_vec_env", "SACAnneal"]
