"""``flapgym simulate --body free`` (issue 28, item 7): the JSON carries the thorax states."""

import json

import numpy as np

from flapgym.cli import main


def test_simulate_free_json_states(capsys):
    assert main(["simulate", "--gait", "monarch-hover", "--body", "free", "--samples", "101", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["settings"]["body"] == "free" and d["settings"]["body_rate_frame"] == "paper"
    for key in ("initial_state", "final_state"):
        s = d[key]
        assert set(s) == {"x", "R", "v", "omega"}
        R = np.array(s["R"])
        assert R.shape == (3, 3) and np.abs(R.T @ R - np.eye(3)).max() < 1e-12
    # the initial state is the gait's thorax law at t = 0 (pitch theta_B(0), rate theta_B'(0) about e2)
    R0 = np.array(d["initial_state"]["R"])
    assert abs(np.arctan2(R0[0, 2], R0[0, 0]) - 0.981168) < 5e-7
    assert np.allclose(d["initial_state"]["omega"], [0.0, 18.49680, 0.0], atol=5e-6)
    # the last sample (dense output) and the integrator's end state agree to rounding
    assert np.allclose(d["final_state"]["x"], d["x_T"], rtol=1e-12, atol=1e-18)
    assert np.allclose(d["final_state"]["v"], d["v_T"], rtol=1e-12, atol=1e-18)


def test_simulate_free_explicit_initial_state(capsys):
    assert main(["simulate", "--gait", "monarch-hover", "--body", "free", "--samples", "11", "--json",
                 "--R0", "1", "0", "0", "0", "1", "0", "0", "0", "1", "--omega0", "0", "0", "0"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["initial_state"]["R"] == np.eye(3).tolist() and d["initial_state"]["omega"] == [0.0, 0.0, 0.0]


def test_simulate_prescribed_json_states(capsys):
    assert main(["simulate", "--gait", "monarch-hover", "--samples", "101", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["settings"]["body"] == "prescribed"
    R0 = np.array(d["initial_state"]["R"])
    assert abs(np.arctan2(R0[0, 2], R0[0, 0]) - 0.981168) < 5e-7
    assert np.allclose(d["final_state"]["x"], d["x_T"], rtol=1e-12, atol=1e-18)
