"""Shared helpers for the environment tests."""

from __future__ import annotations

import pytest

import flapgym.envs  # noqa: F401  (registers the ids)
from flapgym.envs import ENV_IDS


@pytest.fixture(params=ENV_IDS)
def env_id(request):
    return request.param
