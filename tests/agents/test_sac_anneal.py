"""SACAnneal (flapgym.rl): the target-entropy / learning-rate schedule of the shipped
SAC config, and train.py reading it from the config's ``callback`` key as rl-zoo3 does."""

import sys
from pathlib import Path

import pytest
import yaml

pytest.importorskip("stable_baselines3")
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "agents"))

from flapgym.rl import SACAnneal  # noqa: E402

KW = dict(target_entropy_start=-36.0, target_entropy_end=-90.0, learning_rate_start=5e-4,
          learning_rate_end=1e-4, steps=60000)


def test_schedule_is_linear_then_constant():
    cb = SACAnneal(**KW)
    assert cb.values(0) == (-36.0, 5e-4)
    te, lr = cb.values(30000)
    assert te == pytest.approx(-63.0, abs=1e-12) and lr == pytest.approx(3e-4, abs=1e-15)
    assert cb.values(60000) == pytest.approx((-90.0, 1e-4))
    assert cb.values(10**6) == pytest.approx((-90.0, 1e-4))


@pytest.mark.parametrize("field,value", [("learning_rate_end", 0.0), ("learning_rate_start", -1e-3),
                                         ("target_entropy_end", float("nan")), ("steps", 0), ("steps", 1.5)])
def test_bad_values_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        SACAnneal(**{**KW, field: value})


def _conf(tmp_path, callback):
    hp = yaml.safe_load((ROOT / "configs" / "agents" / "smoke.yml").read_text())
    hp["flapgym/MonarchHover-v0"]["callback"] = callback
    p = tmp_path / "conf.yml"
    p.write_text(yaml.safe_dump(hp))
    return p


def test_train_applies_the_config_callback(tmp_path):
    import stable_baselines3 as sb3
    import train as T

    kw = {**KW, "steps": 200}
    conf = _conf(tmp_path, [{"flapgym.rl.SACAnneal": kw}])
    out = tmp_path / "run"
    assert T.main(["--algo", "sac", "--timesteps", "150", "--out", str(out), "--conf", str(conf), "--quiet",
                   "--eval-freq", "1000", "--checkpoint-freq", "1000"]) == 0
    m = sb3.SAC.load(out / "final_model.zip", device="cpu")
    te, _ = SACAnneal(**kw).values(150)
    assert m.target_entropy == pytest.approx(te)
    # SAC applied the annealed rate to its optimizers in its last update (SB3 saves their
    # state; it rebuilds lr_schedule from the config on load, and the callback resets it
    # at the start of every learn(), so a resumed run keeps the schedule)
    lr_last = SACAnneal(**kw).values(150)[1]
    assert lr_last < KW["learning_rate_start"]
    for opt in (m.actor.optimizer, m.critic.optimizer, m.ent_coef_optimizer):
        assert opt.param_groups[0]["lr"] == pytest.approx(lr_last)


def test_learning_rate_is_sb3s_linear_schedule_over_absolute_steps():
    """The learning-rate half is SB3's LinearSchedule, end fraction steps / total, so the
    rate at step n is the same however long the run (and after a resume)."""
    import stable_baselines3 as sb3
    from stable_baselines3.common.utils import LinearSchedule

    import flapgym.envs  # noqa: F401

    for total in (100, 300):
        m = sb3.SAC("MlpPolicy", "flapgym/MonarchHover-v0", learning_starts=10**6, policy_kwargs={"net_arch": [8]},
                    buffer_size=1000, device="cpu")
        cb = SACAnneal(**{**KW, "steps": 200})
        m.learn(total, callback=cb)
        assert isinstance(m.lr_schedule, LinearSchedule)
        for n in (0, 50, 150, 200, 250):
            assert m.lr_schedule(1 - n / total) == pytest.approx(cb.values(n)[1], rel=1e-12)
        assert m.target_entropy == pytest.approx(cb.values(total)[0])


def test_bad_callback_entry_is_a_clear_error(tmp_path, capsys):
    import train as T

    for cb, msg in (([{"flapgym.rl.NoSuchThing": {}}], "cannot be imported"),
                    ([{"flapgym.rl.SACAnneal": {**KW, "steps": -1}}], "steps must be")):
        assert T.main(["--algo", "sac", "--timesteps", "10", "--out", str(tmp_path / "x"), "--conf", str(_conf(tmp_path, cb)),
                       "--quiet"]) == 2
        assert msg in capsys.readouterr().err
