"""The LQR on the free thorax's 12-state wingbeat map with left-right wing differences as inputs
(issue 29, item 1; docs/closed_loop.md, Free thorax).

Identities asserted: the mirror symmetry of the symmetric orbit makes the symmetric inputs'
lateral rows of B exactly zero and the differences' longitudinal rows zero to round-off, so
the symmetric inputs cannot reach the six lateral states (rank <= 6, the unreachable states
exactly y, roll, yaw, sideslip and their rates); the Kalman-decomposition rank of a map with a
known unreachable mode; the gains solve the Riccati equation, and the closed-loop multipliers
eig(A - B K) are those measured through the simulator.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from flapgym.baselines.lqr import FREE_INPUTS, FREE_STATES, _max_match, controllability, design_lqr
from flapgym.cli import main
from flapgym.errors import FlapgymValueError

LATERAL = [FREE_STATES.index(n) for n in ("y", "dR1", "dR3", "v2", "W1", "W3")]
LONGITUDINAL = [i for i in range(12) if i not in LATERAL]


def test_controllability_of_a_known_map():
    """diag(0.5, 2, 1) driven on states 0 and 2 only: state 1 (multiplier 2) is unreachable,
    rank 2, not stabilisable; driven on all three (distinct multipliers), rank 3."""
    A = np.diag([0.5, 2.0, 1.0])
    c = controllability(A, np.array([[1.0], [0.0], [1.0]]), names=("a", "b", "c"))
    assert c["rank"] == 2 and c["unreachable"] == ["b"] and not c["stabilisable"]
    assert [u["multiplier"] for u in c["uncontrollable"]] == [pytest.approx(2.0, abs=1e-12)]
    c = controllability(A, np.ones((3, 1)), names=("a", "b", "c"))
    assert c["rank"] == 3 and c["uncontrollable"] == [] and c["stabilisable"]
    c = controllability(np.diag([0.5, 0.9]), np.array([[1.0], [0.0]]), names=("a", "b"))
    assert c["rank"] == 1 and c["stabilisable"]  # the unreachable mode decays


@pytest.fixture(scope="module")
def design():
    return design_lqr(body="free")


def test_free_lqr_inputs_and_symmetry(design):
    assert design.inputs == FREE_INPUTS and design.A.shape == (12, 12) and design.B.shape == (12, 7)
    B = design.B
    sym = [design.inputs.index(n) for n in ("beta", "phi_m", "theta_0")]
    diff = [design.inputs.index(n) for n in ("dphi_m", "dphi_0", "dtheta_0", "dpsi_0")]
    # a symmetric change keeps the mirror-symmetric flight exactly in the x-z plane
    assert np.all(B[np.ix_(LATERAL, sym)] == 0.0)
    # the longitudinal end state is even in a difference: central differences cancel it
    assert np.abs(B[np.ix_(LONGITUDINAL, diff)]).max() <= 1e-6 * np.abs(B).max()
    assert np.abs(B[np.ix_(LATERAL, diff)]).max() > 1e-3 * np.abs(B).max()


def test_free_lqr_controllability_and_gains(design):
    c = design.settings["controllability"]
    s, a = c["symmetric"], c["all"]
    assert s["rank"] <= 6 and s["rank"] + len(s["uncontrollable"]) == 12
    assert set(s["unreachable"]) == {"y", "dR1", "dR3", "v2", "W1", "W3"}
    # the lateral position and the heading are neutral (multiplier 1) and out of reach
    assert sum(abs(u["modulus"] - 1.0) < 1e-6 for u in s["uncontrollable"]) == 2 and not s["stabilisable"]
    assert a["rank"] == 12 and a["stabilisable"]
    assert design.riccati_residual() < 1e-9
    pred = design.predicted_multipliers
    assert np.abs(pred).max() < 1.0 < np.abs(design.open_loop_multipliers).max()
    meas = design.measured_multipliers()
    assert _max_match(pred, meas) <= 1e-3


def test_free_lqr_symmetric_inputs_alone_are_refused():
    with pytest.raises(FlapgymValueError, match=r"not stabilisable .* rank [0-6]/12, the inputs cannot move y, dR1, dR3"):
        design_lqr(body="free", inputs=("beta", "phi_m", "theta_0"))


def test_cli_lqr_body_free(capsys):
    assert main(["lqr", "--body", "free", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["body"] == "free" and out["states"] == list(FREE_STATES)
    assert out["controllability"]["symmetric"]["rank"] <= 6 and out["controllability"]["all"]["rank"] == 12
    assert out["max_multiplier_difference"] <= 1e-3
    assert main(["lqr", "--body", "free"]) == 0
    text = capsys.readouterr().out
    assert "controllability rank of the 12-state map, symmetric inputs beta phi_m theta_0: 6/12" in text
    assert "all inputs beta phi_m theta_0 dphi_m dphi_0 dtheta_0 dpsi_0: 12/12" in text
