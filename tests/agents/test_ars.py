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


def test_lin_schedule_strings_become_linear_schedules_and_bad_ones_name_the_key():
    from flapgym.rl.algos import LinearToZero, schedules

    hp = schedules({"learning_rate": "lin_0.02", "delta_std": 0.03, "n_delta": 8})
    assert isinstance(hp["learning_rate"], LinearToZero)
    assert hp["learning_rate"](1.0) == 0.02 and hp["learning_rate"](0.25) == 0.005
    assert hp["delta_std"] == 0.03 and hp["n_delta"] == 8
    for bad in ("lin_x", "lin_-1", "exp_0.1"):
        with pytest.raises(ValueError, match="learning_rate"):
            schedules({"learning_rate": bad})


class _FakeClock:
    """A WallClockBudget whose clock says 3/4 of the budget has passed."""

    def __init__(self):
        from flapgym.rl.callbacks import WallClockBudget

        self.budget = WallClockBudget(100.0)
        self.budget.t0 -= 75.0


def test_under_a_wall_clock_budget_the_schedules_follow_the_clock():
    # n_timesteps is far away (progress by steps ~1), the budget is 3/4 spent: the learning
    # rate and delta_std schedules must see progress_remaining 0.25 (the clock), so that
    # lin_X decays to 0 when the budget ends
    from flapgym.rl.algos import schedules

    import flapgym.envs  # noqa: F401

    venv = make_vec_env(lambda: gym.make(ENV, max_episode_steps=4), n_envs=1, seed=0)
    model = algo_class("ars")("LinearPolicy", venv, n_delta=2, n_top=2, n_eval_episodes=1, zero_policy=True,
                              seed=3, **schedules({"learning_rate": "lin_0.02", "delta_std": "lin_0.04"}))
    clock = _FakeClock()
    model.wall_budget = clock.budget
    model._update_current_progress_remaining(10, 10**9)
    assert model._current_progress_remaining == pytest.approx(0.25, abs=1e-3)
    assert model.lr_schedule(model._current_progress_remaining) == pytest.approx(0.005, rel=1e-2)
    # the callback attaches itself at training start, and a saved model does not carry it
    assert "wall_budget" in model._excluded_save_params()


def _hover_pair(n_delta=2, episodes=1, steps=6, policy="LinearPolicy"):
    """The same ARS twice: one single env (candidates one after another), one batched env
    with a row per candidate episode (the population path)."""
    import torch as th

    import flapgym.envs  # noqa: F401
    from flapgym.rl import make_sb3_vec_env

    kw = dict(n_delta=n_delta, n_top=n_delta, delta_std=0.05, n_eval_episodes=episodes, seed=5,
              policy_kwargs={"with_bias": True} if policy == "LinearPolicy" else {"net_arch": [8]})
    seq = algo_class("ars")(policy, make_vec_env(
        lambda: gym.make("flapgym/MonarchHover-v0", max_episode_steps=steps), n_envs=1, seed=0), **kw)
    pop = algo_class("ars")(policy, make_sb3_vec_env(
        "flapgym/MonarchHover-v0", num_envs=2 * n_delta * episodes, seed=0, max_episode_steps=steps), **kw)
    g = th.Generator().manual_seed(1)
    w = seq.weights + 0.05 * th.randn((2 * n_delta, seq.n_params), generator=g)
    return seq, pop, w


def _eval(model, w):
    _, cb = model._setup_learn(10, None)
    return model.evaluate_candidates(w, cb, None).numpy()


@pytest.mark.parametrize("policy", ["LinearPolicy", "MlpPolicy"])  # one batched product; predict per row
def test_population_rows_give_the_sequential_returns(policy, episodes=1):
    # the batched path flies each candidate's episodes from the same seeds as the one-by-one
    # path: the returns agree to float32 rounding of the actions (a batched product vs
    # nn.Linear); the episode lengths (some candidates fall before the time limit) are the
    # same, and the wingbeat count is every row's until the last episode ends
    seq, pop, w = _hover_pair(episodes=episodes, policy=policy)
    r_seq, r_pop = _eval(seq, w), _eval(pop, w)
    assert np.ptp(r_seq) > 1e-3  # the candidates differ
    np.testing.assert_allclose(r_pop, r_seq, rtol=1e-5)
    l_seq = sorted(e["l"] for e in seq.ep_info_buffer)
    l_pop = sorted(int(e["l"]) for e in pop.ep_info_buffer)
    assert l_pop == l_seq and sum(l_seq) == seq.num_timesteps
    assert pop.num_timesteps == 4 * episodes * max(l_pop)


def test_population_rows_share_their_episode_seeds_across_candidates():
    # two episodes per candidate: row i k + j flies candidate i from the iteration's seed + j,
    # so identical candidates return identical sums, and the two episodes of one differ
    _, pop, w = _hover_pair(episodes=2)
    w[:] = w[0]
    r = _eval(pop, w)
    assert np.all(r == r[0]), r
    ep = [float(e["r"]) for e in pop.ep_info_buffer]
    assert ep[0::2] == [ep[0]] * 4 and ep[1::2] == [ep[1]] * 4 and ep[0] != ep[1]


def test_population_actions_match_predict_row_by_row():
    seq, pop, w = _hover_pair()
    obs = pop.env.reset()
    a = pop._population_actor(w)(obs)
    for r in range(obs.shape[0]):
        seq.policy.load_from_vector(w[r].cpu())
        np.testing.assert_allclose(a[r], seq.policy.predict(obs[r : r + 1], deterministic=True)[0][0],
                                   rtol=1e-6, atol=1e-7)


def test_seed_rows_checks_its_length():
    from flapgym.rl import make_sb3_vec_env

    venv = make_sb3_vec_env("flapgym/MonarchHover-v0", num_envs=2, seed=0)
    with pytest.raises(ValueError, match="one entry per row"):
        venv.seed_rows([1, 2, 3])
