"""The rendered frame: no matplotlib warnings per frame, equal scale, two distinct wing colours,
real-time frame rate per insect (one frame per wingbeat)."""

from __future__ import annotations

import logging

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("matplotlib")

from flapgym.envs.render import WING_COLOURS, render_fps  # noqa: E402
from flapgym.model.gait import load_gait  # noqa: E402


@pytest.fixture(scope="module")
def frames():
    env = gym.make("flapgym/MonarchHover-v0", render_mode="rgb_array")
    logger = logging.getLogger("matplotlib")
    records: list[logging.LogRecord] = []
    handler = logging.Handler(level=logging.DEBUG)
    handler.emit = records.append
    logger.addHandler(handler)
    try:
        env.reset(seed=0)
        out = [env.render()]
        for _ in range(2):
            env.step(env.action_space.sample())
            out.append(env.render())
        ax = env.unwrapped._renderer.ax
        geometry = (ax.get_xlim(), ax.get_ylim(), tuple(ax.get_window_extent().size))
    finally:
        logger.removeHandler(handler)
        env.close()
    return out, records, geometry


def test_frames_log_nothing(frames):
    out, records, _ = frames
    assert [f.shape for f in out] == [(360, 640, 3)] * 3
    assert [r.getMessage() for r in records if r.levelno >= logging.WARNING] == []


def test_equal_scale(frames):
    _, _, ((x0, x1), (y0, y1), (w, h)) = frames
    # metres per pixel equal on both axes (the limits are widened to the box, not the box shrunk)
    assert (x1 - x0) / w == pytest.approx((y1 - y0) / h, rel=1e-6)


def test_wings_have_distinct_colours(frames):
    import matplotlib.colors as mc

    right, left = (np.array(mc.to_rgb(c)) for c in WING_COLOURS)
    assert np.abs(right - left).max() > 0.5
    img = frames[0][0].astype(int)
    r, b = img[..., 0], img[..., 2]
    orange = np.count_nonzero((r - b > 80) & (img[..., 1] > 60))
    blue = np.count_nonzero(b - r > 80)
    assert orange > 200 and blue > 200, (orange, blue)


@pytest.mark.parametrize("task, gait", [("monarch-hover", "monarch-hover"), ("hawkmoth-hover", "hawkmoth-hover"),
                                        ("bumblebee-hover", "bumblebee-hover"), ("fruitfly-hover", "fruitfly-hover")])
def test_render_fps_is_the_wingbeat_frequency(task, gait):
    assert render_fps(task) == round(load_gait(gait).f)
    assert {"monarch-hover": 12, "hawkmoth-hover": 30, "bumblebee-hover": 127, "fruitfly-hover": 285}[task] == render_fps(task)


def test_env_metadata_carries_the_insects_frame_rate():
    """One frame per wingbeat in real time: render_fps is the reference gait's f (rounded)."""
    import gymnasium as gym

    from flapgym.envs.render import render_fps
    from flapgym.model.gait import load_gait

    for env_id, gait in (("flapgym/MonarchHover-v0", "monarch-hover"), ("flapgym/FruitflyHover-v0", "fruitfly-hover")):
        f = round(load_gait(gait).f)
        env = gym.make(env_id)
        assert env.unwrapped.metadata["render_fps"] == f == render_fps(env.unwrapped.task)
        venv = gym.make_vec(env_id, num_envs=2)
        assert venv.unwrapped.metadata["render_fps"] == f
