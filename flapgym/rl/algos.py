"""The algorithms agents/train.py offers, by name: SB3's PPO, SAC, TD3 and, when
sb3-contrib is installed, its TQC, CrossQ and ARS (augmented random search: a linear policy
is a gait plus linear feedback, docs/closed_loop.md)."""

from __future__ import annotations

import functools

__all__ = ["ALGOS", "WITHOUT_REPLAY_BUFFER", "SCHEDULED", "algo_class", "LinearToZero", "schedules", "population_rows"]

ALGOS = ("ppo", "sac", "td3", "tqc", "crossq", "ars")
#: the algorithms without a replay buffer (nothing of it to checkpoint)
WITHOUT_REPLAY_BUFFER = ("ppo", "ars")


def population_rows(n_delta: int = 8, n_eval_episodes: int = 1) -> int:
    """The number of envs with which flapgym's ARS flies its whole population at once, one
    row of the batched vector env per candidate episode: 2 n_delta n_eval_episodes (the
    defaults are sb3-contrib's). With any other number the candidates fly one after another."""
    return 2 * int(n_delta) * int(n_eval_episodes)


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

    - one batched step for the whole population: when the env has one row per candidate
      episode (``num_envs == 2 n_delta n_eval_episodes``, the batched vector env of
      :func:`flapgym.rl.make_sb3_vec_env`), all candidates fly at once, row
      ``i n_eval_episodes + j`` candidate i's episode j (seed: the iteration's seed + j), so
      each wingbeat of the population is one batched simulator call on all cores instead of
      2 n_delta single-row episodes one after another. With fewer rows the candidates fly
      one after another as in sb3-contrib (where, with more envs than episodes, the extra
      rows fly uncounted: with ``n_envs: 2, n_eval_episodes: 1`` half the wingbeats).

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
            return [*super()._excluded_save_params(), "wall_budget", "_population_policy"]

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
            seed = int(np.random.default_rng([int(self.seed or 0), self._n_updates]).integers(2**31))
            if (self.env.num_envs == population_rows(self.n_delta, self.n_eval_episodes)
                    and hasattr(self.env, "seed_rows")):
                return self._evaluate_population(candidate_weights, callback, seed)
            returns = th.zeros(self.pop_size, device=self.device)
            policy = copy.deepcopy(self.policy)
            self.ep_info_buffer = []
            callback.on_rollout_start()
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

        def _population_actor(self, candidate_weights):
            """The map from the rows' observations to their actions for one iteration: rows
            i k .. i k + k - 1 fly candidate i (k = n_eval_episodes). The linear policy is one
            batched product (float32, as ``predict``), its weights split and repeated per row
            once here; any other policy one ``predict`` per row."""
            k = self.n_eval_episodes
            low, high = self.action_space.low, self.action_space.high
            net = getattr(self.policy, "action_net", None)
            if isinstance(net, th.nn.Sequential) and len(net) == 1:
                net = net[0]  # LinearPolicy: one Linear layer, no squashing
            if (isinstance(net, th.nn.Linear) and not self.policy.squash_output
                    and sum(p.numel() for p in self.policy.parameters()) == candidate_weights.shape[1]):
                na, no = net.out_features, net.in_features
                w = candidate_weights[:, : na * no].reshape(-1, na, no).repeat_interleave(k, dim=0)
                b = candidate_weights[:, na * no :].repeat_interleave(k, dim=0) if net.bias is not None else None

                def act(obs):
                    o = th.as_tensor(obs.reshape(obs.shape[0], -1), dtype=th.float32, device=self.device)
                    a = th.bmm(w, o.unsqueeze(2)).squeeze(2)
                    if b is not None:
                        a = a + b
                    return np.clip(a.cpu().numpy(), low, high)
                return act
            if not hasattr(self, "_population_policy"):
                self._population_policy = copy.deepcopy(self.policy)
            policy = self._population_policy

            def act(obs):
                out = np.empty((obs.shape[0], *self.action_space.shape), dtype=np.float32)
                for r in range(obs.shape[0]):
                    policy.load_from_vector(candidate_weights[r // k].cpu())
                    out[r] = policy.predict(obs[r : r + 1], deterministic=True)[0][0]
                return out
            return act

        def _evaluate_population(self, candidate_weights, callback, seed):
            """All candidates' episodes at once, one row each (see the class docstring)."""
            k, n = self.n_eval_episodes, self.env.num_envs
            self.ep_info_buffer = []
            callback.on_rollout_start()
            if self.common_seed:
                self.env.seed_rows([seed + r % k for r in range(n)])
            obs = self.env.reset()
            rewards = np.zeros(n)
            lengths = np.zeros(n, dtype=np.int64)
            active = np.ones(n, dtype=bool)
            act = self._population_actor(candidate_weights)
            while active.any():
                obs, r, dones, _ = self.env.step(act(obs))
                rewards[active] += r[active]
                lengths[active] += 1
                active &= ~dones
                self._trigger_callback(None, None, callback, n)
            per = (rewards + self.alive_bonus_offset * lengths).reshape(self.pop_size, k).sum(1)
            self._mimic_monitor_wrapper(rewards, lengths)
            callback.on_rollout_end()
            return th.as_tensor(per, dtype=th.float32, device=self.device)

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
