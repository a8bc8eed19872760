"""Issue 3 must-show 1 and 2: the seven paper cases with default settings (slow).

    pytest -m slow tests/baselines/test_paper_cases.py          # about 15-30 min on 2 cores

No hand-picked starts: every case starts from the seeded Sobol design. Each must give a
gait periodic to 1e-5 (m, m/s) when re-simulated at rel 1e-10, inside all bounds and
nonlinear constraints, with J <= 1.005 x the paper's (monarch, Table 1) or 1.01 x
(Table 3), within 15 minutes of wall time.
"""

from __future__ import annotations

import numpy as np
import pytest

import flapgym
from flapgym.baselines import OptimizerSettings, optimize
from flapgym.sim.simulate import ModelOptions

CASES = [
    ("monarch", "hover", True, 0.0298, 1.005),
    ("monarch", "hover", False, 0.0313, 1.005),
    ("monarch", "climb", True, 0.5870, 1.005),
    ("monarch", "climb", False, 0.5899, 1.005),
    ("hawkmoth", "hover", True, 0.1282, 1.01),
    ("bumblebee", "hover", True, 9.436e-4, 1.01),
    ("fruitfly", "hover", True, 1.018e-6, 1.01),
]


@pytest.mark.slow
@pytest.mark.parametrize("insect, task, abdomen, J_paper, factor", CASES,
                         ids=[f"{c[0]}-{c[1]}{'' if c[2] else '-fixed-abdomen'}" for c in CASES])
def test_paper_case(insect, task, abdomen, J_paper, factor, tmp_path):
    res = optimize(insect, task, abdomen, OptimizerSettings(), out=tmp_path)
    assert res.status == 0, res.message
    assert res.wall_s < 15 * 60
    assert res.J <= factor * J_paper
    g = flapgym.load_gait(tmp_path / "best_gait.yaml")
    assert not g.violations(flapgym.load_insect(insect).f_n)
    if not abdomen:
        assert g.theta_Am == 0.0
    r = flapgym.simulate(insect, g, options=ModelOptions().tight(1e-10))
    assert np.max(np.abs(r.dx)) <= 1e-5 and np.max(np.abs(r.dv)) <= 1e-5
    assert r.J == pytest.approx(res.J, rel=1e-9)
