"""The free-flight hover ids (flapgym.envs.free_hover): the trim flown at a = 0 stays on its orbit
and earns the documented reward, the wing differences act, termination on a tumble, both
checkers, and the batched vector env equals SyncVectorEnv in every autoreset mode."""

from __future__ import annotations

import gc
import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import flapgym.envs  # noqa: F401  (registers the ids)
from flapgym.envs import FREE_IDS
from flapgym.envs.action import project_wings
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import DIFF_NAMES, Gait

HOVER, GUST, HARD = "flapgym/MonarchFreeHover-v0", "flapgym/MonarchFreeHoverGust-v0", "flapgym/MonarchFreeHoverHard-v0"


@pytest.mark.parametrize("abdomen", [True, False])
def test_zero_action_flies_the_trim_orbit(abdomen):
    env = gym.make(HOVER, reset_noise_scale=0.0, abdomen=abdomen)
    task = env.unwrapped.task
    obs, _ = env.reset(seed=0)
    k = env.action_space.shape[0]
    assert k == (22 if abdomen else 20) and env.unwrapped.action_names[-4:] == DIFF_NAMES
    assert obs.shape == (15 + k,)
    # the observation's attitude block is R0's first two columns, the rate omega0 / (2 pi f_n)
    np.testing.assert_allclose(obs[6:12], np.r_[task.R0[:, 0], task.R0[:, 1]], atol=1e-7)
    np.testing.assert_allclose(obs[12:15], task.W0 / (2 * math.pi * task.f_n), atol=1e-7)
    a = np.zeros(k, np.float32)
    for i in range(5):
        obs, r, term, trunc, info = env.step(a)
        assert not term
        # on the orbit to the integration's accuracy: a free wingbeat at the env's tolerance errs by up
        # to ~2e-5 m/s (docs/performance.md, Free flight), and the unstable orbit (largest multiplier
        # 1.71) grows it; an orbit lost would show errors of order 1 rad and 0.1 m/s
        assert info["attitude_error"] < 5e-5 and np.linalg.norm(info["position_error"]) < 5e-6
        assert np.linalg.norm(info["dv"]) < 5e-5
        # the documented value: alive - energy_weight s(1) = 1 - 0.3 / 2, the other terms ~0
        assert abs(info["reward_energy"] + 0.15) < 1e-5
        assert abs(r - 0.85) < 1e-4
        assert info["is_success"]
        np.testing.assert_array_equal(info["gait_params"][:19], task.ref_gait.params())
        np.testing.assert_array_equal(info["gait_params"][19:], 0.0)


def test_wing_differences_roll_and_tumble_terminates():
    env = gym.make(HOVER, reset_noise_scale=0.0)
    env.reset(seed=0)
    k = env.action_space.shape[0]
    a = np.zeros(k, np.float32)
    a[env.unwrapped.action_names.index("dphi_m")] = 1.0
    obs, r, term, trunc, info = env.step(a)
    # a larger right stroke: the flight leaves the symmetry plane (lateral velocity, roll/yaw rate)
    assert abs(info["v"][1]) > 1e-4 and abs(info["omega"][0]) + abs(info["omega"][2]) > 1e-2
    assert info["gait_params"][19] > 0
    n = 1
    while not term and n < 100:
        obs, r, term, trunc, info = env.step(a)
        n += 1
    assert term and (info["tumbled"] or info["out_of_envelope"])
    if info["tumbled"]:
        assert info["tilt"] > math.pi / 2


def test_project_wings_keeps_each_wing_in_bounds():
    g = Gait.from_params(gym.make(HOVER).unwrapped.task.ref_gait.params())
    rng = np.random.default_rng(1)
    P = np.tile(np.r_[g.params(), np.zeros(4)], (200, 1))
    P[:, 19:] = rng.uniform(-0.3, 0.3, (200, 4))
    Q = project_wings(P)
    for row in Q:
        h = Gait.from_params(row[:19], **dict(zip(DIFF_NAMES, row[19:])))
        assert h._wing_excess() <= 1e-12
    # rows without a difference untouched bit for bit
    np.testing.assert_array_equal(project_wings(P[:, :23] * np.r_[np.ones(19), np.zeros(4)]),
                                  P * np.r_[np.ones(19), np.zeros(4)])


def test_bad_keywords_name_the_field():
    with pytest.raises(FlapgymValueError, match="attitude_scale"):
        gym.make(HOVER, attitude_scale=0.0)
    with pytest.raises(FlapgymValueError, match="rate_kick_speed"):
        gym.make(GUST, rate_kick_speed=(1.0, 0.5))
    with pytest.raises(FlapgymValueError, match="no free orbit"):
        gym.make(HOVER, nominal_gait="monarch-hover")


@pytest.mark.parametrize("env_id", list(FREE_IDS))
def test_checkers_pass(env_id):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    gc.collect()
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        env = gym.make(env_id)
        check_env(env.unwrapped)
        sb3_check_env(env, warn=True)
        env.close()
    assert [str(x.message) for x in w] == []
    assert gym.spec(env_id).max_episode_steps == (100 if env_id == HOVER else 120)


def test_gust_kicks_the_rate():
    env = gym.make(GUST, rate_kicks=(2, 2), rate_kick_window=(1, 2), kicks=(0, 0), gust_std=0.0)
    env.reset(seed=3)
    a = np.zeros(env.action_space.shape, np.float32)
    _, _, _, _, i1 = env.step(a)
    _, _, _, _, i2 = env.step(a)
    for i in (i1, i2):
        assert 0.2 <= np.linalg.norm(i["rate_kick"]) <= 1.0 and not i["kick"].any()


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP, AutoresetMode.DISABLED],
                         ids=lambda m: m.name)
@pytest.mark.parametrize("env_id,kw", [(HOVER, {}), (GUST, {"gust_std": 0.05, "kick_window": (1, 3),
                                                             "rate_kick_window": (1, 3)}),
                                       (HARD, {"gust_std": 0.05, "kick_window": (1, 3), "rate_kick_window": (1, 3)})])
def test_vector_env_is_sync_vector_env(env_id, kw, mode):
    from test_vector_sync import _actions, _assert_same, _pair

    n, steps, seed = 4, 12, 5
    sync, ours = _pair(env_id, n, mode, 4, **kw)
    _assert_same(sync.reset(seed=seed), ours.reset(seed=seed), "reset")
    rng = np.random.default_rng(0)
    ends = 0
    for t in range(steps):
        if mode == AutoresetMode.DISABLED and t > 0:
            done = term | trunc
            if done.any():
                opts = {"reset_mask": done.copy()}
                _assert_same(sync.reset(options=dict(opts)), ours.reset(options=dict(opts)), f"reset_mask {t}")
        a = _actions(ours, rng, n)
        s, o = sync.step(a), ours.step(a)
        for name, x, y in zip(("obs", "reward", "terminated", "truncated", "info"), s, o):
            _assert_same(x, y, f"step {t} {name}")
        obs, rew, term, trunc, info = o
        ends += int((term | trunc).sum())
    assert ends > 0


def test_render_is_refused_not_drawn_wrong():
    with pytest.raises(FlapgymValueError, match="render_mode"):
        gym.make(HOVER, render_mode="rgb_array")
    with pytest.raises(FlapgymValueError, match="render_mode"):
        gym.make_vec(HOVER, num_envs=2, render_mode="rgb_array")


_QUIET = {"position_noise": 0.0, "velocity_noise": 0.0, "attitude_noise": 0.0, "rate_noise": 0.0,
          "insect_variation": 0.0, "kick_speed": (0.02, 0.1), "rate_kick_speed": (0.2, 1.0)}


def test_hard_regime_without_noise_and_variation_is_the_gust_env_bit_for_bit():
    kw = {"kick_window": (1, 6), "rate_kick_window": (1, 6), "gust_std": 0.005}
    a_env, b_env = gym.make(GUST, **kw), gym.make(HARD, **kw, **_QUIET)
    rng = np.random.default_rng(4)
    for seed in (0, 11):
        oa, _ = a_env.reset(seed=seed)
        ob, _ = b_env.reset(seed=seed)
        np.testing.assert_array_equal(oa, ob)
        for t in range(10):
            act = rng.uniform(-0.3, 0.3, a_env.action_space.shape).astype(np.float32)
            oa, ra, ta, _, ia = a_env.step(act)
            ob, rb, tb, _, ib = b_env.step(act)
            np.testing.assert_array_equal(oa, ob)
            assert ra == rb and ta == tb
            for k in ia:
                np.testing.assert_array_equal(ia[k], ib[k], err_msg=k)
            np.testing.assert_array_equal(ib["insect_scale"], 1.0)
            if ta:
                break
    # the defaults double the gust task's kicks
    t = gym.make(HARD).unwrapped.task
    assert t.kick.kick_speed == (0.04, 0.2) and t.rate_kick.kick_speed == (0.4, 2.0)


def test_hard_regime_row_flies_its_own_insect():
    """Each row's insect has m_B, m_A, m_R and l scaled by its own factors in [0.9, 1.1], drawn at
    reset from the row's seed; the row's wingbeat is that insect's (the same numbers as its own
    Simulator gives), its energy detrended with its own mass."""
    from flapgym.envs.free_hover import vary_insect
    from flapgym.model.insect import load_insect
    from flapgym.sim import Simulator

    venv = gym.make_vec(HARD, num_envs=3, position_noise=0.0, velocity_noise=0.0, attitude_noise=0.0, rate_noise=0.0,
                        kicks=(0, 0), rate_kicks=(0, 0), gust_std=0.0)
    eng = venv.unwrapped.engine
    task = eng.task
    venv.reset(seed=[5, 6, 7])
    f = task.insect_scale.copy()
    assert np.all((f >= 0.9) & (f <= 1.1)) and len({tuple(r) for r in f}) == 3
    nominal = load_insect("monarch")
    for i in range(3):
        ins = task.row_simulator(eng, i).insect
        assert ins.m == pytest.approx(nominal.m_B * f[i, 0] + nominal.m_A * f[i, 1] + 2 * nominal.m_R * f[i, 2],
                                      rel=1e-14)
        assert task.row_simulator(eng, i).mass == ins.m and ins.l == nominal.l * f[i, 3]
        # the wing is scaled geometrically: area s^2 S, chord s c(r / s)
        assert ins.S == pytest.approx(nominal.S * f[i, 3] ** 2, rel=1e-12)
        assert ins.chord(0.5 * ins.l) == pytest.approx(f[i, 3] * nominal.chord(0.5 * nominal.l), rel=1e-12)
    states = eng.task.sim_states(eng, np.arange(3), eng.x.copy(), eng.v.copy())
    _, _, _, _, info = venv.step(np.zeros(venv.action_space.shape, np.float32))
    for i in range(3):
        own = Simulator(vary_insect(nominal, f[i]), task.model_options(), n_samples=task.options.n_samples)
        r = own.run(eng.last_kins[i], states[i])
        np.testing.assert_array_equal(info["x"][i], r.x_T[0])
        assert info["J"][i] == r.J[0]
        dz = info["dx"][i, 2]
        T = 1.0 / info["gait_params"][i, 0]
        assert info["energy_integral_reward"][i] == r.energy_integral[0] + own.mass * 9.81 * dz * T / 2
    np.testing.assert_array_equal(info["insect_scale"], f)
    venv.reset(seed=[5, 6, 7])
    np.testing.assert_array_equal(task.insect_scale, f)  # the seed fixes the insect


def test_hard_regime_observation_noise_is_held_and_seeded():
    env = gym.make(HARD, insect_variation=0.0)
    eng, task = env.unwrapped.engine, env.unwrapped.task
    obs, _ = env.reset(seed=2)
    again, _ = eng.observe(np.array([0]))
    np.testing.assert_array_equal(obs, again[0])  # observing again draws nothing new
    clean = gym.make(HARD, **{**_QUIET, "kick_speed": (0.04, 0.2), "rate_kick_speed": (0.4, 2.0)})
    c0, _ = clean.reset(seed=2)
    nz = task.noise[0]
    k = env.action_space.shape[0]
    # position error / l, velocity / v_ref, rate / (2 pi f_n): the clean observation plus the held draw
    np.testing.assert_allclose(obs[3:6] - c0[3:6], nz[0:3] / task.l, atol=1e-6)
    np.testing.assert_allclose(obs[0:3] - c0[0:3], nz[3:6] / task.v_ref, atol=1e-6)
    np.testing.assert_allclose(obs[12:15] - c0[12:15], nz[9:12] / task.rate_unit, atol=1e-6)
    np.testing.assert_array_equal(obs[15:], c0[15:])  # the previous action is observed exactly
    # the attitude: R0 exp(hat(n)), still two orthonormal columns, rotated from R0's by |n|
    c1, c2 = obs[6:9].astype(float), obs[9:12].astype(float)
    assert abs(c1 @ c1 - 1) < 1e-6 and abs(c2 @ c2 - 1) < 1e-6 and abs(c1 @ c2) < 1e-6
    r0 = np.c_[task.R0[:, 0], task.R0[:, 1]]
    ang = np.arccos(np.clip((np.trace(r0.T @ np.c_[c1, c2]) + np.cross(c1, c2) @ task.R0[:, 2] - 1) / 2, -1, 1))
    assert ang == pytest.approx(np.linalg.norm(nz[6:9]), abs=1e-5)
    assert np.all(nz != 0) and k == 22
    env2 = gym.make(HARD, insect_variation=0.0)
    o2, _ = env2.reset(seed=2)
    np.testing.assert_array_equal(obs, o2)  # the row's generator: the seed reproduces the noise
    a = np.zeros(k, np.float32)
    np.testing.assert_array_equal(env.step(a)[0], env2.step(a)[0])


def test_hard_regime_noise_has_the_documented_sigmas():
    from flapgym.envs.free_hover import HARD_NOISE

    venv = gym.make_vec(HARD, num_envs=200, insect_variation=0.0)
    venv.reset(seed=0)
    nz = venv.unwrapped.engine.task.noise
    sig = np.sqrt(np.mean(nz ** 2, axis=0))  # 200 draws per entry: within ~5 % x 4
    want = np.repeat([HARD_NOISE[k] for k in ("position_noise", "velocity_noise", "attitude_noise", "rate_noise")], 3)
    np.testing.assert_allclose(sig, want, rtol=0.2)
    assert HARD_NOISE["attitude_noise"] == pytest.approx(np.radians(1.0))


def test_hard_regime_bad_keywords_name_the_field():
    for k, v in (("rate_noise", -0.1), ("attitude_noise", float("inf")), ("insect_variation", 0.6),
                 ("position_noise", True)):
        with pytest.raises(FlapgymValueError, match=k):
            gym.make(HARD, **{k: v})
