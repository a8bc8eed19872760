"""agents/train.py on the speed-commanded task: the shipped default (ARS, linear policy) runs
one iteration (16 candidates x one 150-wingbeat episode) and saves a policy of the env's spaces;
its validation flies fixed episodes, starting from the scheduled LQR itself."""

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
    # validation every 1200 steps: at 0, at 1200 (mid-iteration, the start policy still) and at the end
    assert T.main(["--env", "flapgym/MonarchCruise-v0", "--timesteps", "300", "--seed", "0", "--out", str(out),
                   "--validation-episodes", "2", "--validation-freq", "1200", "--quiet"]) == 0
    cfg = yaml.safe_load((out / "config.yml").read_text())
    assert cfg["algo"] == "ars" and cfg["env_kwargs"] == {"residual": "scheduled-lqr"}  # residual RL
    assert cfg["validation"] == {"episodes": 2, "every_steps": 1200}  # the flags over the residual default (32)
    assert T.default_validation_episodes(cfg["env_kwargs"]) == 32 and T.default_validation_episodes({}) == 0
    _check_validation(out)
    from sb3_contrib import ARS

    model = ARS.load(str(out / "final_model.zip"), device="cpu")
    assert model.observation_space.shape == (25,) and model.action_space.shape == (18,)
    assert model.num_timesteps >= 300


def _check_validation(out):
    """The validation log: the same policy on the same resets scores the same, bit for bit
    (common random numbers); the first evaluation is the scheduled LQR flown on the plain env
    from the same reset seeds; best_by_validation holds the best-scoring evaluation."""
    import json

    import gymnasium as gym
    import numpy as np

    from flapgym.baselines.cruise import cruise_controller
    from flapgym.evaluation.robustness import first_episode_returns, trial_seeds

    recs = [json.loads(line) for line in (out / "validation.jsonl").read_text().splitlines()]
    assert [r["timesteps"] for r in recs[:2]] == [0, 1200] and recs[-1]["final"]
    assert recs[0]["returns"] == recs[1]["returns"]
    best = max(range(len(recs)), key=lambda i: recs[i]["mean_return"])
    assert recs[best]["best"] and sum(r["best"] for r in recs) >= 1
    assert (out / "best_by_validation" / "best_model.zip").exists()
    summary = json.loads((out / "train_summary.json").read_text())
    assert summary["validation"]["best_mean_return"] == recs[best]["mean_return"]

    env = gym.make_vec("flapgym/MonarchCruise-v0", num_envs=2)
    try:
        ctrl = cruise_controller("scheduled-lqr", env)
        ret = first_episode_returns(env, lambda obs, first: ctrl.predict(obs)[0], trial_seeds(7000, 2))
    finally:
        env.close()
    np.testing.assert_allclose(recs[0]["returns"], ret, rtol=1e-5)  # float32 rewards in SB3


def test_validation_resume_keeps_the_best_and_skips_the_start(tmp_path):
    """A resumed run reads the best record from validation.jsonl (not the last one), skips a
    line cut short by a kill, does not fly the start evaluation again and refuses a log of
    other validation episodes."""
    import json

    from flapgym.rl import ValidationCallback

    log = tmp_path / "validation.jsonl"
    recs = [{"timesteps": t, "final": False, "seed": 7000, "mean_return": m, "returns": [m, m], "lengths": [150, 150],
             "best": b} for t, m, b in ((0, 100.0, True), (2400, 101.5, True), (4800, 99.0, False))]
    log.write_text("".join(json.dumps(r) + "\n" for r in recs) + '{"timesteps": 72')  # the last cut by a kill
    cb = ValidationCallback("flapgym/MonarchCruise-v0", {"residual": "scheduled-lqr"}, tmp_path, eval_freq=10,
                            episodes=2)
    cb._init_callback()
    assert cb.best == 101.5 and cb.best_record["timesteps"] == 2400 and len(cb.records) == 3
    assert log.read_text().endswith("\n")  # the next record starts a line of its own
    cb._on_training_start()  # a resumed run: nothing flown, nothing appended
    assert len(log.read_text().splitlines()) == 4
    other = ValidationCallback("flapgym/MonarchCruise-v0", {"residual": "scheduled-lqr"}, tmp_path, eval_freq=10,
                               episodes=3)
    with pytest.raises(ValueError, match="other validation episodes"):
        other._init_callback()
    with pytest.raises(ValueError, match="validation episodes must be >= 1"):
        ValidationCallback("flapgym/MonarchCruise-v0", {}, tmp_path, eval_freq=10, episodes=0)


def test_resume_refuses_other_validation_episodes(tmp_path, capsys):
    """The best so far was chosen on the run's validation episodes: a resume with another
    number is refused before anything is written."""
    import yaml

    import train as T

    out = tmp_path / "run"
    out.mkdir()
    (out / "config.yml").write_text(yaml.safe_dump({"env_id": "flapgym/MonarchCruise-v0", "algo": "ars",
                                                    "validation": {"episodes": 8, "every_steps": 50000}}))
    before = (out / "config.yml").read_text()
    assert T.main(["--env", "flapgym/MonarchCruise-v0", "--out", str(out), "--resume", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "validates on 8 episodes, 32 now; pass --validation-episodes 8" in err, err
    assert (out / "config.yml").read_text() == before and sorted(p.name for p in out.iterdir()) == ["config.yml"]
