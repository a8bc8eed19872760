"""The free hover's MPC expert (flapgym.baselines.mpc): it holds the trim from the orbit, its plan
costs no more than the LQR's action over the same two wingbeats (the optimisation's identity), in
the linear regime without the energy and velocity-change terms its first action is the LQR's
(the terminal weight is the Riccati cost-to-go), its rows are independent, and the protocol and
the CLI take it by name."""

from __future__ import annotations

import math

import numpy as np
import pytest

FREE = "flapgym/MonarchFreeHover-v0"


@pytest.fixture(scope="module")
def setup():
    import gymnasium as gym

    import flapgym.envs  # noqa: F401
    from flapgym.baselines.mpc import MPCController

    venv = gym.make_vec(FREE, num_envs=3, reset_noise_scale=0.0)
    mpc = MPCController(venv)
    obs, _ = venv.reset(seed=[0, 1, 2])
    yield venv, mpc, obs
    venv.close()


def _perturbed(mpc, obs):
    """Three observations off the orbit: a velocity kick, a rate kick, a position error."""
    eng = mpc.engine
    o = np.array(obs, dtype=float)
    o[0, 0:3] += np.array([0.03, 0.02, -0.03]) / eng.v_ref
    o[1, 12:15] += np.array([0.5, 0.3, -0.4]) / eng.task.rate_unit
    o[2, 3:6] += np.array([0.004, 0.002, -0.003]) / eng.l
    return o.astype(np.float32)


def test_from_the_orbit_the_mpc_holds_the_trim(setup):
    venv, mpc, obs = setup
    a, _ = mpc.predict(obs, episode_start=np.ones(3, bool))
    assert a.shape == (3, 22) and a.dtype == np.float32
    # a = 0 is the trim; what remains is the energy term's pull and the float32 observation
    assert np.abs(a).max() < 1e-3
    assert np.all(a[:, np.setdiff1d(np.arange(22), mpc.cols)] == 0.0)


def test_mpc_plan_costs_no_more_than_the_lqr_over_the_two_wingbeats(setup):
    venv, mpc, obs = setup
    o = _perturbed(mpc, obs)
    mpc.predict(o, episode_start=np.ones(3, bool))
    u0, u1 = mpc.last_plan
    l0, l1 = mpc.lqr_plan(o)
    c_mpc, c_lqr = mpc.plan_cost(o, u0, u1), mpc.plan_cost(o, l0, l1)
    assert np.all(np.isfinite(c_mpc)) and np.all(c_mpc <= c_lqr)
    assert np.any(c_mpc < c_lqr * (1 - 1e-4))  # and it does optimise: not the LQR's plan itself


def test_linear_regime_without_energy_the_first_action_is_the_lqr(setup):
    from flapgym.baselines.mpc import MPCController

    venv, mpc, obs = setup
    lin = MPCController(venv, mpc.design, energy_weight=0.0, iterations=2)
    eng = mpc.engine
    o = np.array(obs, dtype=float)
    o[:, 0] += np.array([1.0, -1.0, 0.5]) * 2e-3 / eng.v_ref  # 2 mm/s: the bounds far, the map near linear
    o[:, 12:15] += np.array([0.02, -0.01, 0.02]) / eng.task.rate_unit
    o = o.astype(np.float32)
    a, _ = lin.predict(o, episode_start=np.ones(3, bool))
    ref = lin.lqr_inputs(lin.states(o))
    scale = np.abs(ref).max(axis=1, keepdims=True)
    assert np.abs(a[:, lin.cols] - ref).max(axis=1).max() / scale.min() < 0.05


def test_rows_are_independent_and_episode_start_resets_one_row(setup):
    venv, mpc, obs = setup
    o = _perturbed(mpc, obs)
    both, _ = mpc.predict(o[:2], episode_start=np.ones(2, bool))
    one, _ = mpc.predict(o[1:2], episode_start=np.ones(1, bool))
    assert np.array_equal(both[1], one[0])
    single, _ = mpc.predict(o[1], episode_start=np.ones(1, bool))
    assert single.shape == (22,) and np.array_equal(single, one[0])
    # warm-started rows differ from a fresh start; a reset row is the fresh one again
    mpc.predict(o[:2], episode_start=np.ones(2, bool))
    warm, _ = mpc.predict(o[:2], episode_start=np.array([True, False]))
    fresh, _ = mpc.predict(o[:2], episode_start=np.ones(2, bool))
    assert np.array_equal(warm[0], fresh[0]) and not np.array_equal(warm[1], fresh[1])


def test_bad_settings_name_the_field(setup):
    from flapgym.baselines.mpc import MPCController
    from flapgym.errors import FlapgymValueError

    venv, mpc, _ = setup
    for kw, field in (({"iterations": 0}, "iterations"), ({"energy_weight": -1.0}, "energy_weight"),
                      ({"fd_step": 0.0}, "fd_step"), ({"trust": math.nan}, "trust")):
        with pytest.raises(FlapgymValueError, match=field):
            MPCController(venv, mpc.design, **kw)


def test_mpc_refuses_a_prescribed_thorax_env():
    import gymnasium as gym

    from flapgym.baselines.mpc import MPCController
    from flapgym.errors import FlapgymValueError

    with pytest.raises(FlapgymValueError, match="free hover"):
        MPCController(gym.make("flapgym/MonarchHoverGust-v0"))


def test_cli_refuses_mpc_on_a_prescribed_env(capsys):
    from flapgym.cli import main

    assert main(["robustness", "--controller", "mpc", "--env", "flapgym/MonarchHoverGust-v0", "--trials", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--controller mpc" in err[0] and "MonarchFreeHover" in err[0]


def test_protocol_takes_mpc_by_name_and_it_holds_where_open_loop_tumbles():
    from flapgym.evaluation.robustness import evaluate

    kw = {"kick_window": (2, 8), "rate_kick_window": (2, 8), "kick_speed": (0.02, 0.05), "rate_kick_speed": (0.2, 0.5)}
    mp = evaluate("mpc", "flapgym/MonarchFreeHoverGust-v0", trials=2, seed=7, steps=20, env_kwargs=kw)
    ol = evaluate("open-loop", "flapgym/MonarchFreeHoverGust-v0", trials=2, seed=7, steps=20, env_kwargs=kw)
    sm, so = mp.summary(bootstrap=20), ol.summary(bootstrap=20)
    assert sm["controller"] == "mpc" and sm["terminated"] == 0 and so["terminated"] == 2
    assert sm["attitude_error_rms_deg"] < so["attitude_error_rms_deg"]
