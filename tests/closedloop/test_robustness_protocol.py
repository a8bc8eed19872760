"""The robustness protocol: its statistics, its settling rule, and that it takes any controller."""

from __future__ import annotations

import json

import numpy as np
import pytest

from flapgym.errors import FlapgymValueError
from flapgym.evaluation.robustness import SuccessCriterion, _settle, _trial_seeds, evaluate, wilson_interval


def test_wilson_interval():
    # k = 0: the upper end is z^2 / (n + z^2)
    z2 = 1.959963984540054 ** 2
    assert wilson_interval(0, 64) == pytest.approx((0.0, z2 / (64 + z2)), abs=1e-15)
    lo, hi = wilson_interval(288, 320)  # the peers' 90 % of 320
    assert lo == pytest.approx(0.8618, abs=5e-4) and hi == pytest.approx(0.9283, abs=5e-4)
    a, b = wilson_interval(7, 20)
    c, d = wilson_interval(13, 20)
    assert a == pytest.approx(1 - d, abs=1e-14) and b == pytest.approx(1 - c, abs=1e-14)


def test_settle_rule():
    crit = SuccessCriterion()
    K = 40
    T = np.full(K, 0.1)
    e = np.full(K, 0.001)
    dv = np.full(K, 1e-4)
    e[10:15] = 0.05  # kick at boundary 10 (index 9); out of the band at boundaries 11..15
    assert _settle(e, dv, T, 10, crit) == (6.0, pytest.approx(0.6))  # settled at boundary 16
    dv[30] = 2e-3  # leaving the band later moves the settle point past it
    assert _settle(e, dv, T, 10, crit)[0] == 22.0
    dv[-1] = 2e-3  # out of the band at the last boundary: never settled
    assert np.isnan(_settle(e, dv, T, 10, crit)[0])


def test_trial_seeds_distinct_across_protocol_seeds():
    s = [x for seed in range(5) for x in _trial_seeds(seed, 64)]
    assert len(set(s)) == len(s)


def test_trials_do_not_depend_on_batch_size():
    kw = dict(kick_window=(2, 4))
    a = evaluate("open-loop", trials=3, seed=2, num_envs=3, steps=8, env_kwargs=kw)
    b = evaluate("open-loop", trials=3, seed=2, num_envs=2, steps=8, env_kwargs=kw)
    assert np.array_equal(a.position_error, b.position_error) and a.kicks == b.kicks


def test_lqr_returns_to_the_target_where_open_loop_cannot():
    """A velocity kick displaces the insect; open loop has translation multipliers exactly 1,
    so the displacement stays, while the LQR brings it back."""
    kw = dict(kicks=(1, 1), kick_window=(2, 2), kick_speed=(0.15, 0.15), gust_std=0.0)
    ol = evaluate("open-loop", trials=2, seed=0, steps=40, env_kwargs=kw)
    lq = evaluate("lqr", trials=2, seed=0, steps=40, env_kwargs=kw)
    assert np.all(ol.position_error[:, -1] > 0.01)
    assert np.all(lq.position_error[:, -1] < 0.1 * ol.position_error[:, -1])
    assert lq.success.all() and not ol.success.any()


def test_bad_arguments():
    with pytest.raises(FlapgymValueError, match="trials"):
        evaluate("open-loop", trials=0)
    with pytest.raises(FlapgymValueError, match="unknown env id"):
        evaluate("open-loop", env_id="flapgym/Nope-v0", trials=1)
    with pytest.raises(FlapgymValueError, match="controller must be"):
        evaluate("pid", trials=1, steps=1)


def test_protocol_accepts_an_sb3_model(tmp_path, capsys):
    """Smoke test: a (barely trained) SAC model saved to a zip goes through the CLI."""
    pytest.importorskip("stable_baselines3")
    import gymnasium as gym
    from stable_baselines3 import SAC

    from flapgym.cli import main

    env = gym.make("flapgym/MonarchHoverGust-v0")
    model = SAC("MlpPolicy", env, learning_starts=20, batch_size=16, buffer_size=200,
                policy_kwargs={"net_arch": [16, 16]}, seed=0, device="cpu")
    model.learn(40)
    path = tmp_path / "sac.zip"
    model.save(path)
    rc = main(["robustness", "--controller", str(path), "open-loop", "--trials", "2", "--num-envs", "2", "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    r = out["results"][f"{tmp_path.name}/sac.zip"]  # a model is named by its run folder and file
    for k in ("trials", "success_rate", "success_ci", "settle_wingbeats_median", "settle_s_median",
              "position_error_rms", "position_error_mean", "J_ratio", "kick_magnitudes"):
        assert k in r
    assert r["trials"] == 2 and len(r["kick_magnitudes"]) == 2


def test_free_trial_fails_when_the_attitude_leaves_the_band_after_settling():
    """The free-thorax rule: settled in position and velocity, the trial succeeds only if the
    attitude error stays within attitude_tol_deg from the settle boundary on; before it (the
    recovery) it may be larger. The angular-velocity settle is the settle rule on |W - omega0|."""
    from flapgym.evaluation.robustness import _trial

    crit = SuccessCriterion()
    K, last = 40, 10
    T = np.full(K, 0.1)
    e, dv = np.full(K, 0.001), np.full(K, 1e-4)
    e[10:15] = 0.05  # out of the position band at boundaries 11..15: settled at boundary 16
    att = np.full(K, np.radians(1.0))
    rate = np.full(K, 0.01)
    rate[10:20] = 0.5  # the rate back in its band from boundary 21 on
    sw, ss, ok, rs = _trial(e, dv, T, last, crit, att, rate)
    assert (sw, ok, rs) == (6.0, True, 11.0)
    att[12] = np.radians(20.0)  # boundary 13, before the settle boundary: allowed
    assert _trial(e, dv, T, last, crit, att, rate)[2]
    att[15] = np.radians(5.0)  # the settle boundary itself, at the band's edge: allowed
    assert _trial(e, dv, T, last, crit, att, rate)[2]
    att[30] = np.radians(5.01)  # boundary 31, after it: the trial fails, its settle time unchanged
    sw, ss, ok, rs = _trial(e, dv, T, last, crit, att, rate)
    assert (sw, ok) == (6.0, False)
    assert _trial(e, dv, T, last, SuccessCriterion(attitude_tol_deg=6.0), att, rate)[2]
    rate[-1] = 0.2  # out of the rate band at the last boundary: the rate never settles
    assert np.isnan(_trial(e, dv, T, last, crit, att, rate)[3])
    # without the free records the rule is the prescribed one
    assert _trial(e, dv, T, last, crit)[:3] == (6.0, pytest.approx(0.6), True)


def test_success_criterion_names_a_bad_field():
    for kw, name in (({"attitude_tol_deg": 0.0}, "attitude_tol_deg"), ({"attitude_tol_deg": 200.0}, "attitude_tol_deg"),
                     ({"rate_tol": -1.0}, "rate_tol"), ({"position_tol": float("nan")}, "position_tol"),
                     ({"settle_within": 0}, "settle_within")):
        with pytest.raises(FlapgymValueError, match=name):
            SuccessCriterion(**kw)


def test_open_loop_on_the_orbit_without_disturbances_succeeds_at_once():
    """From the trim's orbit with no kicks and no gusts the free trim stays on its orbit (to the
    integration's accuracy) over a few wingbeats: every trial settles at the first boundary in
    position, velocity and rate, the attitude error is ~0, and it succeeds."""
    kw = {"kicks": (0, 0), "rate_kicks": (0, 0), "gust_std": 0.0}
    r = evaluate("open-loop", "flapgym/MonarchFreeHoverGust-v0", trials=2, seed=3, steps=6, env_kwargs=kw)
    assert r.success.all() and not r.terminated.any()
    assert np.all(r.settle_wingbeats == 1.0) and np.all(r.rate_settle_wingbeats == 1.0)
    assert np.nanmax(r.attitude_error) < 1e-3 and np.nanmax(r.rate_error) < 1e-2
    s = r.summary(bootstrap=20)
    assert s["rate_settle_wingbeats_median"] == 1.0 and s["rate_settled"] == 2
    assert s["criterion"]["attitude_tol_deg"] == 5.0 and s["criterion"]["rate_tol_rad_per_s"] == 0.1
