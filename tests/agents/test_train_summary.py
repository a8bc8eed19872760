"""The last line of agents/train.py: the best model's J against the optimizer's gait of the
env's problem, which ships with the package (flapgym/data/gaits/optimized/)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from flapgym.rl.evaluation import optimizer_reference

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "agents"))
import train  # noqa: E402

SELECTION = {"dv_max": 1e-3, "drift_max": 1e-4, "position_error_max": 0.02}


def _summary(J, dv, drift, err, ref=("monarch-hover", 0.02865)):
    b = {"timesteps": 1600, "J_mean": J, "dv_max": dv, "position_drift_per_wingbeat_max": drift,
         "position_error_max": err, "criteria_met": dv <= 1e-3 and drift <= 1e-4 and err <= 0.02}
    return {"best_model": b, "final_model": b, "selection": SELECTION,
            "optimizer": None if ref is None else {"gait": ref[0], "J": ref[1]}}


@pytest.mark.parametrize("env_id, kwargs, gait", [
    ("flapgym/MonarchHover-v0", {}, "monarch-hover"),
    ("flapgym/MonarchHover-v0", {"abdomen": False}, "monarch-hover-fixed-abdomen"),
    ("flapgym/MonarchClimb-v0", {}, "monarch-climb"),
    ("flapgym/MonarchHoverGust-v0", {}, "monarch-hover"),
])
def test_the_reference_is_the_shipped_optimizer_gait(env_id, kwargs, gait):
    """Its J is the one `flapgym optimize` recorded in the gait file (re-simulated at rel 1e-10)."""
    import re

    name, J = optimizer_reference(env_id, kwargs)
    notes = (ROOT / "flapgym" / "data" / "gaits" / "optimized" / f"{gait}.yaml").read_text()
    recorded = float(re.search(r"J = ([0-9.]+)", notes).group(1))
    assert name == gait and J == pytest.approx(recorded, rel=2e-5)


def test_no_reference_for_a_task_without_a_shipped_gait():
    assert optimizer_reference("flapgym/HawkmothHover-v0") is None
    line = train.against_optimizer(_summary(0.13, 1e-6, 1e-7, 0.004, ref=None))
    assert line == "best model: J 0.13, periodic, 4 mm from the start (flapgym ships no optimizer gait for this task)"


def test_last_line_states_J_against_the_optimizer():
    s = _summary(0.0294, 2e-7, 1e-8, 0.004)
    assert train.describe(s).splitlines()[-1] == \
        "best model: J 0.0294 = 1.026x the optimizer's 0.02865, periodic, 4 mm from the start"
    far = train.against_optimizer(_summary(0.0333, 9e-8, 2e-8, 0.23))
    assert far.startswith("best model: J 0.0333 = 1.162x the optimizer's 0.02865, periodic, 230 mm from the start")
    assert "more than the 20 mm" in far
    drifting = train.against_optimizer(_summary(0.075, 0.52, 0.026, 0.115))
    assert "not periodic (max |dv| 0.52 m/s, drift 0.026 m/wingbeat), 115 mm" in drifting
