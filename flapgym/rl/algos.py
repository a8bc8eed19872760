"""The algorithms agents/train.py offers, by name: SB3's PPO, SAC, TD3 and, when
sb3-contrib is installed, its TQC, CrossQ and ARS (augmented random search: a linear policy
is a gait plus linear feedback, docs/closed_loop.md)."""

from __future__ import annotations

import functools

__all__ = ["ALGOS", "WITHOUT_REPLAY_BUFFER", "SCHEDULED", "algo_class", "LinearToZero", "schedules"]

ALGOS = ("ppo", "sac", "td3", "tqc", "crossq", "ars")
#: the algorithms without a replay buffer (nothing of it to checkpoint)
WITHOUT_REPLAY_BUFFER = ("ppo", "ars")


#: the hyperparameters a ``lin_X`` string makes a schedule of (as rl-zoo3 reads them)
SCHEDULED = ("learning_rate", "clip_range", "clip_range_vf", "delta_std")


class LinearToZero:
    """rl-zoo3's ``lin_X`` schedule: X at the start of training, 0 at its end (SB3 calls it
    with the progress remaining, 1 -> 0)."""

    def __init__(self, start: float):
        self.start = float(start)

    def __call__(self, progress_remaining: float) -> float:
        return progress_remaining * self.start

    def __repr__(self) -> str:
        return f"lin_{self.start:g}"


def schedules(hp: dict) -> dict:
    """``hp`` with every ``lin_X`` string of :data:`SCHEDULED` made a :class:`LinearToZero`;
    a malformed one raises ValueError naming the key."""
    out = dict(hp)
    for key in SCHEDULED:
        v = out.get(key)
        if isinstance(v, str):
            try:
                if not v.startswith("lin_"):
                    raise ValueError
                start = float(v[4:])
                if not start > 0:
                    raise ValueError
            except ValueError:
                raise ValueError(f"{key} must be a number or 'lin_X' with X > 0 (linear to 0), got {v!r}") from None
            out[key] = LinearToZero(start)
    return out


def algo_class(name: str):
    """The algorithm class called ``name`` (one of :data:`ALGOS`)."""
    if name in ("ppo", "sac", "td3"):
        import stable_baselines3 as sb3

        return {"ppo": sb3.PPO, "sac": sb3.SAC, "td3": sb3.TD3}[name]
    if name in ("tqc", "crossq", "ars"):
        try:
            import sb3_contrib
        except ImportError:
            raise ImportError(f"algorithm {name!r} needs sb3-contrib (pip install sb3-contrib)") from None
        if name == "ars":
            return _stoppable_ars()
        return {"tqc": sb3_contrib.TQC, "crossq": sb3_contrib.CrossQ}[name]
    raise ValueError(f"algorithm must be one of {', '.join(ALGOS)}, got {name!r}")


@functools.lru_cache(maxsize=None)
def _stoppable_ars():
    """sb3-contrib's ARS with three changes, all small and flapgym's own:

    - it stops when a callback's ``on_step`` returns False (sb3-contrib's ``learn`` ignores
      that value, so a wall-clock budget could not end a run);
    - schedules on the wall clock: under a wall-clock budget
      (:class:`flapgym.rl.callbacks.WallClockBudget`) the learning rate and ``delta_std``
      schedules see the budget's progress (or the step count's, whichever is further), so
      ``lin_0.02`` decays to 0 when the budget ends rather than at ``n_timesteps``, which a
      timed run never reaches;
    - common random numbers (``common_seed``, default on): every candidate of one iteration
      flies its episodes from the same reset seed, so on a disturbed task the 2 n_delta
      candidates meet the same kicks and gusts and the return differences that make the
      update measure the policy perturbations, not the luck of the draw (iterations draw
      new seeds). sb3-contrib's version reseeds nothing, and on the gust task the spread
      of returns between draws of the disturbances exceeds what a small change of the
      feedback gains is worth (docs/closed_loop.md, "RL on the gust task").

    The saved zip is an ordinary ARS model (``sb3_contrib.ARS.load`` reads it). Candidates
    run in this process (no ``async_eval``)."""
    import copy

    import numpy as np
    import sb3_contrib
    import torch as th
    from stable_baselines3.common.evaluation import evaluate_policy

    class ARS(sb3_contrib.ARS):
        _stop_requested = False
        wall_budget = None  # set by WallClockBudget at training start

        def _excluded_save_params(self):
            return [*super()._excluded_save_params(), "wall_budget"]

        def __init__(self, *args, common_seed: bool = True, **kwargs):
            self.common_seed = common_seed
            super().__init__(*args, **kwargs)

        def _update_current_progress_remaining(self, num_timesteps, total_timesteps):
            super()._update_current_progress_remaining(num_timesteps, total_timesteps)
            if self.wall_budget is not None:
                self._current_progress_remaining = min(self._current_progress_remaining,
                                                       self.wall_budget.progress_remaining())

        def _trigger_callback(self, _locals, _globals, callback, n_envs):
            self.num_timesteps += n_envs
            if callback.on_step() is False:
                self._stop_requested = True

        def evaluate_candidates(self, candidate_weights, callback, async_eval):
            if async_eval is not None:
                raise ValueError("flapgym's ARS runs its candidates in this process (async_eval=None)")
            returns = th.zeros(self.pop_size, device=self.device)
            policy = copy.deepcopy(self.policy)
            self.ep_info_buffer = []
            callback.on_rollout_start()
            seed = int(np.random.default_rng([int(self.seed or 0), self._n_updates]).integers(2**31))
            for i in range(self.pop_size):
                policy.load_from_vector(candidate_weights[i].cpu())
                if self.common_seed:
                    self.env.seed(seed)
                rewards, lengths = evaluate_policy(
                    policy, self.env, n_eval_episodes=self.n_eval_episodes, return_episode_rewards=True,
                    callback=lambda lo, gl: self._trigger_callback(lo, gl, callback, self.env.num_envs), warn=False)
                returns[i] = sum(rewards) + self.alive_bonus_offset * sum(lengths)
                self._mimic_monitor_wrapper(rewards, lengths)
            callback.on_rollout_end()
            return returns

        def learn(self, total_timesteps, callback=None, log_interval=1, tb_log_name="ARS",
                  reset_num_timesteps=True, async_eval=None, progress_bar=False):
            total, callback = self._setup_learn(total_timesteps, callback, reset_num_timesteps, tb_log_name,
                                                progress_bar)
            callback.on_training_start(locals(), globals())
            self._stop_requested = False
            while self.num_timesteps < total and not self._stop_requested:
                self._update_current_progress_remaining(self.num_timesteps, total_timesteps)
                self._do_one_update(callback, async_eval)
                if log_interval is not None and self._n_updates % log_interval == 0:
                    self.dump_logs()
            callback.on_training_end()
            return self

    return ARS
