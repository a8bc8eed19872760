"""Seeded determinism of single envs, and the vector env equals N single envs."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest



def _rollout(env_id, seed, actions, **kw):
    env = gym.make(env_id, **kw)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rews = []
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        out.append(obs)
        rews.append(r)
        if term or trunc:
            obs, _ = env.reset()
            out.append(obs)
    return np.array(out), np.array(rews)


@pytest.mark.parametrize("env_id", ["flapgym/MonarchHover-v0", "flapgym/FruitflyHover-v0", "flapgym/MonarchHoverGait-v0"])
def test_same_seed_same_numbers(env_id):
    env = gym.make(env_id)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (50,) + env.action_space.shape).astype(np.float32)
    o1, r1 = _rollout(env_id, 3, actions)
    o2, r2 = _rollout(env_id, 3, actions)
    np.testing.assert_array_equal(o1, o2)
    np.testing.assert_array_equal(r1, r2)
    assert np.all(np.isfinite(o1)) and np.all(np.isfinite(r1))


def test_different_seeds_differ():
    actions = np.random.default_rng(0).uniform(-1, 1, (50, 18)).astype(np.float32)
    o1, r1 = _rollout("flapgym/MonarchHover-v0", 3, actions)
    o2, r2 = _rollout("flapgym/MonarchHover-v0", 4, actions)
    assert not np.array_equal(o1[0], o2[0])
    assert not np.array_equal(r1, r2)


def test_gusts_seeded():
    actions = np.random.default_rng(1).uniform(-1, 1, (20, 18)).astype(np.float32)
    o1, r1 = _rollout("flapgym/MonarchHover-v0", 5, actions, gust_std=0.2)
    o2, r2 = _rollout("flapgym/MonarchHover-v0", 5, actions, gust_std=0.2)
    o3, r3 = _rollout("flapgym/MonarchHover-v0", 6, actions, gust_std=0.2)
    np.testing.assert_array_equal(r1, r2)
    assert not np.array_equal(r1, r3)


@pytest.mark.parametrize("env_id,kw", [
    ("flapgym/MonarchHover-v0", {}),
    ("flapgym/MonarchClimb-v0", {"gust_std": 0.1, "wind": (0.3, 0.0, -0.1)}),
    ("flapgym/BumblebeeHover-v0", {"abdomen": False}),
])
def test_vector_env_equals_single_envs(env_id, kw):
    n, steps, seed = 4, 25, 11
    venv = gym.make_vec(env_id, num_envs=n, **kw)
    assert type(venv.unwrapped).__name__ == "FlightVectorEnv"
    envs = [gym.make(env_id, **kw) for _ in range(n)]
    rng = np.random.default_rng(2)
    # near the hover gait for some rows (long episodes), random for the others (quick ends)
    a_ref = envs[0].unwrapped.gait_to_action(envs[0].unwrapped.engine.ref_gait)
    vo, _ = venv.reset(seed=seed)
    so = [e.reset(seed=seed + i)[0] for i, e in enumerate(envs)]
    np.testing.assert_array_equal(vo, np.array(so))
    need_reset = [False] * n
    n_ends = 0
    for t in range(steps):
        acts = rng.uniform(-1, 1, (n, venv.single_action_space.shape[0]))
        acts[:2] = np.clip(a_ref + 0.02 * rng.standard_normal((2, acts.shape[1])), -1, 1)
        acts = acts.astype(np.float32)
        vo, vr, vterm, vtrunc, vinfo = venv.step(acts)
        for i, e in enumerate(envs):
            if need_reset[i]:  # NEXT_STEP autoreset: this step resets sub-env i
                o, _ = e.reset()
                r, term, trunc = 0.0, False, False
                need_reset[i] = False
                assert not vinfo["_J"][i]
            else:
                o, r, term, trunc, info = e.step(acts[i])
                need_reset[i] = term or trunc
                n_ends += term or trunc
                assert vinfo["_J"][i]
                for key in ("J", "reward_energy", "reward_continuity", "dv", "gait_params"):
                    np.testing.assert_array_equal(vinfo[key][i], info[key])
            np.testing.assert_array_equal(vo[i], o)
            assert vr[i] == r and vterm[i] == term and vtrunc[i] == trunc
    assert n_ends > 0  # autoreset exercised


def test_vector_same_step_autoreset():
    from gymnasium.vector import AutoresetMode

    venv = gym.make_vec("flapgym/MonarchHover-v0", num_envs=3, autoreset_mode=AutoresetMode.SAME_STEP)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    venv.reset(seed=0)
    ended = 0
    for _ in range(15):
        obs, r, term, trunc, info = venv.step(venv.action_space.sample())
        if np.any(term | trunc):
            ended += 1
            assert np.all(info["_final_obs"] == (term | trunc))
            i = int(np.flatnonzero(term | trunc)[0])
            # the returned observation starts a new episode: zero position error
            assert np.all(obs[i, 3:6] == 0)
    assert ended > 0
