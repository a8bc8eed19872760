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


def test_simulate_free_passive_json_states(capsys):
    """With the passive abdomen the states gain theta_A, theta_A' (from the gait's law at t = 0,
    eq 8) and the settings state the spring-damper (the paper's fit for the hover gait)."""
    from flapgym import paper
    from flapgym.physics.kinematics import angles_of
    import flapgym

    assert main(["simulate", "--gait", "monarch-hover", "--body", "free", "--passive-abdomen", "--samples", "51",
                 "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["settings"]["abdomen"] == "passive" and d["settings"]["body"] == "free"
    assert tuple(d["settings"]["spring"].values()) == paper.SPRING_DAMPER["hover"]
    for key in ("initial_state", "final_state"):
        assert set(d[key]) == {"x", "R", "v", "omega", "theta_A", "theta_A_dot"}
    a = angles_of(flapgym.load_gait("monarch-hover").kin(), 0.0)
    assert (d["initial_state"]["theta_A"], d["initial_state"]["theta_A_dot"]) == (a[12], a[13])
    assert d["final_state"]["theta_A"] != d["initial_state"]["theta_A"]
    assert len(d["dv"]) == 3


def test_floquet_free_passive_json(capsys):
    """14 tangent coordinates: 11 multipliers, the abdomen's modes named."""
    assert main(["floquet", "--gait", "monarch-hover", "--body", "free", "--passive-abdomen", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["abdomen"] == "passive" and np.array(d["monodromy"]).shape == (14, 14)
    assert len(d["moduli"]) == 11 and "abdomen" in d["labels"]
    assert d["body_rate_frame"] == "paper" and d["thorax_row"] == "paper"
