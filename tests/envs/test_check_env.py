"""Every registered id passes Gymnasium's and SB3's env checkers, made through gymnasium.make, without warnings."""

from __future__ import annotations

import gc
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from flapgym.envs import CRUISE_IDS, ENV_IDS

#: the ids the checkers run on: the paper's tasks and the speed-commanded task
CHECKED_IDS = ENV_IDS + tuple(CRUISE_IDS)


def test_all_ids_registered():
    for env_id in ENV_IDS:
        assert env_id in gym.registry
    assert {"flapgym/MonarchHover-v0", "flapgym/MonarchClimb-v0", "flapgym/HawkmothHover-v0",
            "flapgym/BumblebeeHover-v0", "flapgym/FruitflyHover-v0", "flapgym/MonarchHoverGait-v0"} <= set(ENV_IDS)


@pytest.mark.parametrize("env_id", CHECKED_IDS)
@pytest.mark.parametrize("abdomen", [True, False])
def test_gymnasium_check_env(env_id, abdomen):
    gc.collect()  # an earlier test's garbage in this worker must not warn inside the record
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        env = gym.make(env_id, abdomen=abdomen)
        check_env(env.unwrapped)
        env.close()
    assert [str(x.message) for x in w] == []


@pytest.mark.parametrize("env_id", CHECKED_IDS)
def test_sb3_check_env(env_id):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    gc.collect()
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        env = gym.make(env_id)
        sb3_check_env(env, warn=True)
        env.close()
    assert [str(x.message) for x in w] == []


def test_spaces(env_id):
    env = gym.make(env_id)
    assert env.observation_space.dtype == np.float32 and env.action_space.dtype == np.float32
    assert np.all(np.isfinite(env.observation_space.low)) and np.all(np.isfinite(env.observation_space.high))
    assert np.all(env.action_space.low == -1) and np.all(env.action_space.high == 1)
    k = env.action_space.shape[0]
    assert k == (21 if env_id.endswith("Gait-v0") else 18)
    env_na = gym.make(env_id, abdomen=False)
    assert env_na.action_space.shape[0] == k - 2
    assert "theta_Am" not in env_na.unwrapped.action_names and "theta_A0" in env_na.unwrapped.action_names


def test_max_episode_steps():
    assert gym.spec("flapgym/MonarchHover-v0").max_episode_steps == 100
    env = gym.make("flapgym/MonarchHover-v0", reset_noise_scale=0.0)
    env.reset(seed=0)
    a = env.unwrapped.gait_to_action("monarch-hover")
    for i in range(100):
        _, _, term, trunc, _ = env.step(a)
        assert not term
    assert trunc


def test_render_rgb_array():
    pytest.importorskip("matplotlib")
    env = gym.make("flapgym/MonarchHover-v0", render_mode="rgb_array")
    env.reset(seed=0)
    img0 = env.render()
    env.step(env.action_space.sample())
    img = env.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img0.shape == img.shape and img.std() > 0
    assert env.metadata["render_fps"] > 0
    env.close()


def test_record_video(tmp_path):
    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo

    folder = tmp_path / "videos"
    env = RecordVideo(gym.make("flapgym/MonarchHover-v0", render_mode="rgb_array"), str(folder),
                      episode_trigger=lambda e: True, disable_logger=True)
    env.reset(seed=0)
    for _ in range(3):
        env.step(env.action_space.sample())
    env.close()
    assert list(folder.glob("*.mp4"))
