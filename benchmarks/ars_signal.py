"""How much a random-search step can learn from where residual RL starts: the signal and the
noise of ARS's finite differences at the base controller.

    NUMBA_NUM_THREADS=1 taskset -c 0 python benchmarks/ars_signal.py --env flapgym/MonarchCruise-v0 \\
        [--residual scheduled-lqr] [--directions 8] [--delta-std 0.005] [--episodes 32] [--seed 21]

ARS (sb3-contrib, as configured in ``configs/agents/ars.yml``) perturbs the linear policy
a = W obs + b by +- sigma z (z standard normal over every entry of W and b), flies each
candidate on ``n_eval_episodes`` episodes and steps along sum_k (R+_k - R-_k) z_k. Starting from
``zero_policy`` on a residual env, the start is the base controller (a = 0). Here, for
``--directions`` draws of z, the candidates theta = +- sigma z fly the same ``--episodes``
resets (the robustness protocol's trial seeds of ``--seed``: 21 is neither a table seed nor a
validation seed), and so does the start, all as rows of one batched vector env. Per direction and
episode e:

- the difference d_e = R+_e - R-_e (twice sigma times the directional derivative, plus the
  episode's own share: what one candidate episode tells ARS about the direction);
- the curvature c_e = (R+_e + R-_e) / 2 - R0_e (what a step of sigma costs whatever its sign).

Reported per direction: the mean of d over the episodes and its spread between episodes, their
ratio (the signal-to-noise ratio of one episode's difference; with k episodes per candidate,
sqrt(k) times it), the number of episodes per candidate that a ratio of 1 would take, and the
mean curvature. The env keywords are the ``ars.yml`` entry's (the reward ARS trains on), sigma
its ``delta_std`` start unless given. Written to
``benchmarks/results/rl_signal/<env name>-sigma<sigma>.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parent / "results" / "rl_signal"


def fly(env_id: str, env_kwargs: dict, W: np.ndarray, b: np.ndarray, seeds: list[int]) -> np.ndarray:
    """Each row's return over its first episode, row r flying a = clip(W[r] obs + b[r], -1, 1)
    in float32 (as sb3-contrib's LinearPolicy)."""
    import gymnasium as gym

    import flapgym.envs  # noqa: F401
    from flapgym.evaluation.robustness import first_episode_returns

    venv = gym.make_vec(env_id, num_envs=len(seeds), **env_kwargs)
    W32, b32 = W.astype(np.float32), b.astype(np.float32)
    try:
        return first_episode_returns(
            venv, lambda obs, first: np.clip(np.einsum("rao,ro->ra", W32, obs.astype(np.float32)) + b32, -1.0, 1.0),
            seeds)
    finally:
        venv.close()


def measure(env_id: str, residual: str | None, directions: int, delta_std: float, episodes: int, seed: int,
            env_kwargs: dict | None = None) -> dict:
    import gymnasium as gym

    import flapgym.envs  # noqa: F401
    from flapgym.evaluation.robustness import trial_seeds

    kw = {**(env_kwargs or {}), **({"residual": residual} if residual else {})}
    probe = gym.make(env_id, **kw)
    na, no = probe.action_space.shape[0], probe.observation_space.shape[0]
    probe.close()
    rng = np.random.default_rng([seed, directions])
    z = rng.standard_normal((directions, na * no + na))  # ARS's deltas over W then b
    cands = np.concatenate([np.zeros((1, z.shape[1])), delta_std * z, -delta_std * z])  # start, plus, minus
    rows = np.repeat(cands, episodes, axis=0)
    W, b = rows[:, : na * no].reshape(-1, na, no), rows[:, na * no:]
    s = trial_seeds(seed, episodes)
    t0 = time.process_time()
    R = fly(env_id, kw, W, b, s * len(cands)).reshape(len(cands), episodes)
    cpu = time.process_time() - t0
    R0, Rp, Rm = R[0], R[1: 1 + directions], R[1 + directions:]
    d, c = Rp - Rm, (Rp + Rm) / 2 - R0
    mean, spread = d.mean(1), d.std(1, ddof=1)
    snr = np.abs(mean) / np.where(spread > 0, spread, np.nan)
    per_dir = [{"mean_difference": float(mean[i]), "difference_spread": float(spread[i]), "snr_one_episode": float(snr[i]),
                "episodes_for_snr_1": float(1 / snr[i] ** 2) if snr[i] > 0 else None,
                "curvature_mean": float(c[i].mean())} for i in range(directions)]
    return {"env": env_id, "residual": residual or None, "env_kwargs": kw, "policy": f"linear, {na} x {no} + {na} parameters",
            "delta_std": delta_std, "directions": directions, "episodes": episodes, "seed": seed,
            "start_return_mean": float(R0.mean()), "start_return_spread": float(R0.std(ddof=1)),
            "snr_one_episode_median": float(np.nanmedian(snr)),
            "episodes_for_snr_1_median": float(np.nanmedian(1 / snr ** 2)),
            "curvature_mean": float(c.mean()), "abs_mean_difference_median": float(np.median(np.abs(mean))),
            "per_direction": per_dir, "cpu_s": round(cpu, 1),
            "cpu": f"process CPU seconds; cores {sorted(os.sched_getaffinity(0))}",
            "command": "python benchmarks/ars_signal.py " + " ".join(
                [f"--env {env_id}", f"--residual {residual}" if residual else "", f"--directions {directions}",
                 f"--delta-std {delta_std:g}", f"--episodes {episodes}", f"--seed {seed}"]).replace("  ", " ")}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", required=True)
    p.add_argument("--residual", default=None, help="the env's residual base (default: the config's, if any)")
    p.add_argument("--directions", type=int, default=8)
    p.add_argument("--delta-std", type=float, default=None, help="sigma (default: the config's delta_std start)")
    p.add_argument("--episodes", type=int, default=32)
    p.add_argument("--seed", type=int, default=21)
    p.add_argument("--out", type=Path, default=OUT)
    a = p.parse_args(argv)
    import yaml

    conf = yaml.safe_load((Path(__file__).resolve().parents[1] / "configs" / "agents" / "ars.yml").read_text())
    hp = conf.get(a.env, conf["default"])  # as agents/train.py reads it
    env_kwargs = dict(hp.get("env_kwargs") or {})  # the reward ARS trains on
    residual = a.residual if a.residual is not None else env_kwargs.get("residual")
    sigma = a.delta_std
    if sigma is None:
        v = hp.get("delta_std", 0.05)
        sigma = float(v[4:]) if isinstance(v, str) else float(v)
    for k in ("directions", "episodes"):
        if getattr(a, k) < 2:
            p.error(f"--{k} must be >= 2, got {getattr(a, k)}")
    if not sigma > 0:
        p.error(f"--delta-std must be > 0, got {sigma}")
    env_kwargs.pop("residual", None)
    out = measure(a.env, residual, a.directions, sigma, a.episodes, a.seed, env_kwargs)
    a.out.mkdir(parents=True, exist_ok=True)
    path = a.out / f"{a.env.split('/')[-1]}-sigma{sigma:g}.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"{a.env} ({out['policy']}), sigma {sigma:g}, {a.episodes} episodes of seed {a.seed}: start return "
          f"{out['start_return_mean']:.4g} (spread {out['start_return_spread']:.3g}); per direction |mean R+ - R-| "
          f"median {out['abs_mean_difference_median']:.3g}, one-episode SNR median {out['snr_one_episode_median']:.3g} "
          f"(episodes per candidate for SNR 1: {out['episodes_for_snr_1_median']:.3g}), curvature "
          f"{out['curvature_mean']:.3g}; {out['cpu_s']} CPU s -> {path}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
