"""flapgym's ARS (flapgym.rl.algos): sb3-contrib's augmented random search with common random
numbers across an iteration's candidates and a learn loop that stops when a callback says so."""

import numpy as np
import pytest

pytest.importorskip("sb3_contrib")

import gymnasium as gym  # noqa: E402
from stable_baselines3.common.callbacks import BaseCallback  # noqa: E402
from stable_baselines3.common.env_util import make_vec_env  # noqa: E402

from flapgym.rl.algos import algo_class  # noqa: E402

ENV = "flapgym/MonarchHoverGust-v0"


def _model(common_seed: bool, n_delta: int = 2):
    import flapgym.envs  # noqa: F401  (registers the ids)

    # 8-wingbeat episodes; kicks at wingbeats 1-6 so that every episode is disturbed
    venv = make_vec_env(lambda: gym.make(ENV, max_episode_steps=8, kick_window=(1, 6)), n_envs=1, seed=0)
    return algo_class("ars")("LinearPolicy", venv, n_delta=n_delta, n_top=n_delta, delta_std=0.0,
                             n_eval_episodes=1, zero_policy=True, seed=3, common_seed=common_seed,
                             policy_kwargs={"with_bias": True})


def _returns(model):
    _, cb = model._setup_learn(10, None)
    w = model.weights.unsqueeze(0).repeat(model.pop_size, 1)
    return model.evaluate_candidates(w, cb, None).numpy()


def test_common_random_numbers_give_identical_policies_identical_returns():
    # delta_std 0: every candidate is the same policy, so with one disturbance draw per
    # iteration their returns are equal to the last bit, and without it they are not
    same = _returns(_model(True))
    assert np.all(same == same[0]), same
    apart = _returns(_model(False))
    assert np.ptp(apart) > 0, apart


class _StopAfter(BaseCallback):
    def __init__(self, n):
        super().__init__()
        self.n = n

    def _on_step(self) -> bool:
        return self.num_timesteps < self.n


def test_learn_stops_within_one_iteration_when_a_callback_returns_false():
    model = _model(True)
    per_iteration = model.pop_size * 8  # candidates x wingbeats per episode
    model.learn(total_timesteps=100 * per_iteration, callback=_StopAfter(per_iteration + 1))
    assert model._n_updates == 2  # the iteration in which the callback said stop is finished
    assert model.num_timesteps == 2 * per_iteration
