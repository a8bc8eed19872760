"""Classical optimizer baseline: multistart SLSQP on the reduced periodic-gait problem.

>>> from flapgym.baselines import optimize, OptimizerSettings
>>> res = optimize("hawkmoth", "hover", settings=OptimizerSettings(starts=2, workers=1))  # doctest: +SKIP
>>> res.status, res.J  # doctest: +SKIP
"""

from flapgym.baselines.optimizer import (
    FEAS_TOL, OptimizeResult, OptimizerSettings, case_name, load_settings, optimize,
)
from flapgym.baselines.problem import TASKS, Problem, ShootingError

__all__ = [
    "optimize", "OptimizerSettings", "OptimizeResult", "Problem", "ShootingError", "TASKS",
    "FEAS_TOL", "case_name", "load_settings",
]
