"""Shared helpers for the environment tests."""

from __future__ import annotations

import gymnasium as gym
import pytest

import flapgym.envs  # noqa: F401  (registers the ids)
from flapgym.envs import ENV_IDS

FLIGHT_IDS = [i for i in ENV_IDS if not i.endswith("Gait-v0")]


@pytest.fixture(params=ENV_IDS)
def env_id(request):
    return request.param


def make(env_id: str, **kw):
    return gym.make(env_id, **kw)
