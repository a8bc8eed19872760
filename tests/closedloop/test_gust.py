"""The gust task: corrections around the nominal gait, kicks, and the ids that must not change."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import flapgym
import flapgym.envs  # noqa: F401
from flapgym.errors import FlapgymValueError
from flapgym.envs import GUST_IDS
from flapgym.envs.action import ACTION_PARAMS, NominalGaitMap
from flapgym.envs.gust import optimizer_gait, optimizer_gait_path
from flapgym.model.gait import PARAM_NAMES, load_gait
from flapgym.model.insect import load_insect


def test_ids_registered_outside_env_ids():
    from flapgym.envs import ENV_IDS

    for i in GUST_IDS:
        assert i in gym.registry and i not in ENV_IDS
        assert gym.registry[i].max_episode_steps >= 100


def test_default_nominal_is_the_shipped_optimizer_gait():
    ref = load_gait(optimizer_gait_path("monarch-hover"))
    for env_id in ("flapgym/MonarchHoverGust-v0", "flapgym/MonarchClimbGust-v0"):
        t = gym.make(env_id).unwrapped.task
        g = optimizer_gait(t.name)
        assert np.array_equal(t.ref_gait.params(), g.params()) and t.ref_gait.v0 == g.v0
        assert np.all(t.ref_action == 0)  # episodes start on the nominal gait, its action 0
    assert np.array_equal(optimizer_gait("monarch-hover").params(), ref.params())
    assert "monarch-hover-optimized" not in flapgym.gait_names()  # goldens iterate gait_names()
    with pytest.raises(FlapgymValueError, match="no shipped optimizer gait"):
        optimizer_gait("hawkmoth-hover")


def test_nominal_map_admissible_and_zero_is_nominal():
    """The optimizer gait has phi_K beyond the env's 0.01 margin: the map widens that interval
    to contain it, and a = 0 flies it bit for bit."""
    f_n = load_insect("monarch").f_n
    g = optimizer_gait("monarch-hover")
    m = NominalGaitMap(f_n, ACTION_PARAMS, g, scale=0.5)
    P, V = m(np.zeros((1, m.dim)))
    assert np.array_equal(P[0], g.params()) and np.array_equal(V[0], g.v0)
    rng = np.random.default_rng(1)
    A = rng.uniform(-1, 1, size=(300, m.dim))
    A[:50] = np.sign(A[:50])  # corners
    P, _ = m(A)
    for p in P:
        assert m.gait(p, g.v0).violations(f_n) == []
    # inverse on the interior (no clipping): beta, theta_0 and phi_m have room both ways
    a = np.zeros(m.dim)
    for n in ("beta", "theta_0", "phi_m"):
        a[m.names.index(n)] = 0.3
    P, _ = m(a[None])
    assert np.allclose(m.params_to_action(P)[0], a, atol=1e-12)
    # a zero entry keeps its parameter exactly while others move
    P, _ = m(a[None])
    keep = [PARAM_NAMES.index(n) for n in ACTION_PARAMS if n not in ("beta", "theta_0", "phi_m")]
    assert np.array_equal(P[0, keep], g.params()[keep])


def test_zero_action_flies_the_nominal_and_kicks_are_seen():
    env = gym.make("flapgym/MonarchHoverGust-v0", gust_std=0.0, kick_window=(2, 6), kicks=(2, 2))
    eng = env.unwrapped.engine
    obs, _ = env.reset(seed=3)
    g = eng.task.map.nominal
    assert np.allclose(obs[:3] * eng.v_ref, g.v0, rtol=1e-6, atol=1e-7) and np.all(obs[6:] == 0)
    kicks = []
    for k in range(8):
        obs, r, term, trunc, info = env.step(np.zeros(18, np.float32))
        assert np.array_equal(info["gait_params"], g.params())
        # the observation carries the kick; info["v"] is the wingbeat's end velocity before it
        assert np.allclose(obs[:3] * eng.v_ref - info["v"], info["kick"], atol=2e-7)
        if np.any(info["kick"]):
            kicks.append(k + 1)
            s = np.linalg.norm(info["kick"])
            assert 0.02 <= s <= 0.2 and info["kick"][1] == 0.0
    assert len(kicks) == 2 and all(2 <= k <= 6 for k in kicks) and info["last_kick_wingbeat"] == kicks[-1]


def test_vector_rows_equal_single_envs():
    venv = gym.make_vec("flapgym/MonarchHoverGust-v0", num_envs=2)
    single = gym.make("flapgym/MonarchHoverGust-v0")
    ov, _ = venv.reset(seed=10)
    os_, _ = single.reset(seed=11)
    assert np.array_equal(ov[1], os_)
    rng = np.random.default_rng(0)
    for _ in range(12):
        a = rng.uniform(-0.2, 0.2, size=(2, 18)).astype(np.float32)
        ov, rv, *_ , iv = venv.step(a)
        os_, rs, *_ , is_ = single.step(a[1])
        assert np.array_equal(ov[1], os_) and rv[1] == rs
        assert np.array_equal(iv["kick"][1], is_["kick"])


def test_bad_disturbance():
    with pytest.raises(FlapgymValueError, match="kick_speed"):
        gym.make("flapgym/MonarchHoverGust-v0", kick_speed=(0.3, 0.1))
    with pytest.raises(FlapgymValueError, match="kick_window"):
        gym.make("flapgym/MonarchHoverGust-v0", kicks=(1, 5), kick_window=(5, 7))
    with pytest.raises(FlapgymValueError, match="pair of integers"):
        gym.make("flapgym/MonarchHoverGust-v0", kicks=2)
    with pytest.raises(FlapgymValueError, match="kick_speed must be two numbers"):
        gym.make("flapgym/MonarchHoverGust-v0", kick_speed=("a", 0.1))


def test_gust_task_keywords_and_defaults():
    """The task's own keywords reach GustTask through gym.make; the ids' option defaults are
    in the registry; the gust task is the monarch's (the optimizer gaits are)."""
    from flapgym.envs import GUST_DEFAULTS
    from flapgym.envs.gust import HoverGustTask
    from flapgym.envs.options import EnvOptions

    assert HoverGustTask.keywords() == ("kicks", "kick_window", "kick_speed")
    t = gym.make("flapgym/MonarchClimbGust-v0", kick_speed=(0.3, 0.4)).unwrapped.task
    assert t.kick.kick_speed == (0.3, 0.4) and t.name == "monarch-climb"
    for k, v in GUST_DEFAULTS.items():
        assert getattr(t.options, k) == (v if k != "gust_std" else (v, 0.0, v))
    with pytest.raises(FlapgymValueError, match="unknown argument"):
        gym.make("flapgym/MonarchHoverGust-v0", kick_sped=(0.1, 0.2))
    with pytest.raises(FlapgymValueError, match="monarch"):
        HoverGustTask("hawkmoth-hover", EnvOptions(nominal_gait="hawkmoth-hover"))
