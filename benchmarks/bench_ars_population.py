"""ARS candidate evaluation: the population as rows of the batched env vs one after another.

    taskset -c 1 NUMBA_NUM_THREADS=1 python benchmarks/bench_ars_population.py [--rounds 3]

One ARS iteration (16 candidates, one 100-wingbeat episode each, the shipped flight config)
evaluated two ways in one process, alternately, CPU time (``time.process_time``, so pin it to
one core and one numba thread for a per-core figure):

- ``sequential``: the previous shipped config, two single envs (SB3's ``make_vec_env``) and
  sb3-contrib's episode split, which with one episode per candidate also flies an uncounted
  second env (half the wingbeats);
- ``population``: 16 rows of the batched vector env, all candidates at once (flapgym.rl.algos).

Prints CPU seconds per iteration and per wingbeat that enters a return (1,600 per
iteration), and the ratio. Needs flapgym[rl] and sb3-contrib.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import torch as th
from stable_baselines3.common.env_util import make_vec_env

import flapgym.envs  # noqa: F401  (registers the ids)
from flapgym.rl import make_sb3_vec_env
from flapgym.rl.algos import algo_class

ENV = "flapgym/MonarchHover-v0"


def _model(env):
    return algo_class("ars")("LinearPolicy", env, n_delta=8, n_top=4, delta_std=0.03, n_eval_episodes=1,
                             zero_policy=True, seed=0, policy_kwargs={"with_bias": True})


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args(argv)
    models = {"sequential": _model(make_vec_env(lambda: gym.make(ENV), n_envs=2, seed=0)),
              "population": _model(make_sb3_vec_env(ENV, num_envs=16, seed=0))}
    # the same 16 candidates for both: the optimizer's hover gait as the bias (no feedback),
    # slightly perturbed, so that the episodes fly their 100 wingbeats as a trained policy's do
    u = gym.make(ENV).unwrapped
    a_ref = th.as_tensor(u.gait_to_action(u.engine.ref_gait), dtype=th.float32)
    w0 = next(iter(models.values())).weights.clone()
    w0[-a_ref.shape[0]:] = a_ref  # LinearPolicy's vector: the weight matrix, then the bias
    g = th.Generator().manual_seed(0)
    cand = w0 + 1e-3 * th.randn((16, w0.shape[0]), generator=g) * (w0 != 0)
    times: dict[str, list[float]] = {k: [] for k in models}
    useful: dict[str, int] = {}
    for r in range(a.rounds + 1):
        for name in (list(models) if r % 2 == 0 else list(models)[::-1]):
            m = models[name]
            _, cb = m._setup_learn(10**9, None)
            t0 = time.process_time()
            m.evaluate_candidates(cand, cb, None)
            dt = time.process_time() - t0
            useful[name] = int(sum(e["l"] for e in m.ep_info_buffer))
            if r > 0:  # round 0 compiles and warms
                times[name].append(dt)
    for name, ts in times.items():
        t = statistics.median(ts)
        print(f"{name:11s} {t:7.2f} s CPU per iteration, {useful[name]} wingbeats in returns, "
              f"{1e3 * t / useful[name]:.3f} ms per wingbeat")
    s, p = (statistics.median(times[k]) / useful[k] for k in ("sequential", "population"))
    print(f"population / sequential: {s / p:.2f}x the wingbeats per CPU second")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
