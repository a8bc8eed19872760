"""LQR on the wingbeat map: the identities that fix it.

- The closed-loop multipliers eig(A - B K) predicted from the linearisation equal the ones
  measured by central differences of the closed-loop wingbeat map through the simulator
  (chain rule at the orbit; within 1e-3).
- P solves the discrete algebraic Riccati equation.
- The saturated corrections stay in the admissible set (Table 1 bounds, nonlinear constraints).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from flapgym.baselines.lqr import LQRWeights, design_lqr
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import Gait
from flapgym.model.insect import load_insect


@pytest.fixture(scope="module")
def design():
    return design_lqr()


def test_predicted_multipliers_match_measured(design):
    from flapgym.baselines.lqr import _max_match

    meas = design.measured_multipliers()
    assert _max_match(design.predicted_multipliers, meas) < 1e-3
    # the controller does something: the two longitudinal translation multipliers leave 1
    pred = np.sort(np.abs(design.predicted_multipliers))
    assert np.sum(np.abs(pred - 1.0) < 1e-9) == 1  # only the lateral translation stays at 1
    assert np.max(np.abs(design.open_loop_multipliers)) == pytest.approx(1.0, abs=1e-9)


def test_dare_solution(design):
    assert design.riccati_residual() < 1e-9
    assert np.all(np.linalg.eigvalsh(design.P) > 0)
    # K is the LQR gain of P (not some other matrix)
    from flapgym.baselines.lqr import LONGITUDINAL

    a, b = design.A[np.ix_(LONGITUDINAL, LONGITUDINAL)], design.B[LONGITUDINAL]
    K = np.linalg.solve(design.R + b.T @ design.P @ b, b.T @ design.P @ a)
    assert np.allclose(K, design.K[:, LONGITUDINAL], rtol=1e-12, atol=0)
    assert np.all(design.K[:, [1, 4]] == 0)


def test_saturation_keeps_gait_admissible(design):
    f_n = load_insect("monarch").f_n
    rng = np.random.default_rng(0)
    S = rng.normal(size=(200, 6)) * np.array([0.5, 0.5, 0.5, 3.0, 3.0, 3.0])  # far outside the linear range
    for p in design.gait_params(S):
        g = Gait.from_params(p)
        assert g.violations(f_n) == []
    # small states are not saturated: the correction is exactly -K s
    s = np.array([[1e-4, 0, -2e-4, 1e-3, 0, 5e-4]])
    p = design.gait_params(s)[0]
    from flapgym.model.gait import PARAM_NAMES

    idx = [PARAM_NAMES.index(n) for n in design.inputs]
    assert np.allclose(p[idx] - design.gait.params()[idx], -(design.K @ s[0]), rtol=1e-12, atol=1e-15)


def test_bad_weights_and_inputs():
    with pytest.raises(FlapgymValueError, match="position_scale"):
        LQRWeights(position_scale=0.0)
    with pytest.raises(FlapgymValueError, match="unknown LQR input"):
        design_lqr(inputs=("beta", "nope"))


def test_cli_json(capsys):
    from flapgym.cli import main

    assert main(["lqr", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for k in ("K", "predicted_multipliers", "measured_multipliers", "open_loop_multipliers"):
        assert k in out
    assert out["max_multiplier_difference"] < 1e-3
    assert len(out["K"]) == 3 and len(out["K"][0]) == 6


def test_cli_help_defaults_are_the_library_defaults():
    """The CLI states the defaults without importing the simulator; they must be the library's."""
    from flapgym.baselines.lqr import DEFAULT_INPUTS
    from flapgym.cli import build_parser

    p = build_parser()
    sub = next(a for a in p._actions if a.dest == "command").choices["lqr"]
    helps = {a.dest: a.help for a in sub._actions}
    w = LQRWeights()
    assert f"default {' '.join(DEFAULT_INPUTS)})" in helps["inputs"]
    for k in ("position_scale", "velocity_scale", "input_scale", "attitude_scale", "rate_scale"):
        assert f"(default {getattr(w, k)})" in helps[k]
    from flapgym.baselines.lqr import FREE_INPUTS

    assert f"--body free adds the wing differences {' '.join(FREE_INPUTS[len(DEFAULT_INPUTS):])};" in helps["inputs"]
