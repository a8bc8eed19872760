"""agents/train.py on the speed-commanded task: the shipped default (ARS, linear policy) runs
one iteration (16 candidates x one 150-wingbeat episode) and saves a policy of the env's spaces."""

import sys
from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("sb3_contrib")
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "agents"))


def test_train_runs_on_the_cruise_task(tmp_path):
    import yaml

    import train as T

    out = tmp_path / "cruise"
    assert T.main(["--env", "flapgym/MonarchCruise-v0", "--timesteps", "300", "--seed", "0", "--out", str(out),
                   "--quiet"]) == 0
    cfg = yaml.safe_load((out / "config.yml").read_text())
    assert cfg["algo"] == "ars" and cfg["env_kwargs"] == {"residual": "scheduled-lqr"}  # residual RL
    from sb3_contrib import ARS

    model = ARS.load(str(out / "final_model.zip"), device="cpu")
    assert model.observation_space.shape == (25,) and model.action_space.shape == (18,)
    assert model.num_timesteps >= 300
