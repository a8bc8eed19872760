"""Soak test of the environments: many random actions across every registered id.

    python benchmarks/soak_envs.py                 # 100,000 actions (several minutes)
    python benchmarks/soak_envs.py --steps 20000 --vector 16

Drives random actions (uniform in the box, 10% at its corners, 5% beyond it, which the
env clips) through every id in turn, resetting when an episode ends, and reports: how
many steps ran, whether anything raised, how many simulations failed (a failed
simulation ends the episode; its observation is the last finite state, so the soak
counts failures separately rather than trusting finite observations), and whether
every observation and reward was finite and inside the observation space. With
``--vector N`` the actions go through ``gymnasium.make_vec(id, num_envs=N)`` instead.
Exit status 1 if anything raised, failed or was non-finite.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import traceback

import numpy as np


def _action(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    u = rng.random()
    if u < 0.10:
        a = rng.choice([-1.0, 1.0], shape)
    elif u < 0.15:
        a = rng.uniform(-3.0, 3.0, shape)
    else:
        a = rng.uniform(-1.0, 1.0, shape)
    return a.astype(np.float32)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=100_000, help="total env steps over all ids")
    p.add_argument("--vector", type=int, default=0, help="use make_vec with this many envs")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args()

    import gymnasium as gym
    from tqdm import tqdm

    from flapgym.envs import ENV_IDS

    rng = np.random.default_rng(args.seed)
    per_id = -(-args.steps // len(ENV_IDS))
    report: dict = {"steps": 0, "episodes": 0, "exceptions": [], "sim_failures": 0, "nonfinite_obs": 0,
                    "nonfinite_reward": 0, "obs_outside_space": 0, "actions_clipped": 0, "per_id": {}}
    t0 = time.perf_counter()
    bar = tqdm(total=per_id * len(ENV_IDS), disable=args.quiet, unit="step")
    for j, env_id in enumerate(ENV_IDS):
        r_id = {"steps": 0, "episodes": 0, "sim_failures": 0, "mean_episode_length": 0.0}
        try:
            if args.vector:
                env = gym.make_vec(env_id, num_envs=args.vector)
                space = env.single_observation_space
            else:
                env = gym.make(env_id)
                space = env.observation_space
            obs, _ = env.reset(seed=args.seed + 1000 * j)
            n = 0
            while n < per_id:
                a = _action(rng, env.action_space.shape)
                try:
                    obs, r, term, trunc, info = env.step(a)
                except Exception:  # noqa: BLE001 - the soak records everything that raises
                    report["exceptions"].append({"id": env_id, "action": a.tolist(), "traceback": traceback.format_exc()})
                    obs, _ = env.reset()
                    continue
                obs_b = np.atleast_2d(obs)
                r_b = np.atleast_1d(r)
                mask = np.atleast_1d(info.get("_J", False)) if args.vector else np.array([True])
                k = int(mask.sum())
                n += k
                r_id["steps"] += k
                fails = int(np.sum(np.atleast_1d(info["sim_failed"])[mask])) if k else 0
                r_id["sim_failures"] += fails
                report["actions_clipped"] += int(np.sum(np.atleast_1d(info["action_clipped"])[mask])) if k else 0
                report["nonfinite_obs"] += int(np.sum(~np.all(np.isfinite(obs_b), axis=1)))
                report["nonfinite_reward"] += int(np.sum(~np.isfinite(r_b)))
                report["obs_outside_space"] += int(sum(not space.contains(o) for o in obs_b))
                ends = np.atleast_1d(term) | np.atleast_1d(trunc)
                r_id["episodes"] += int(ends.sum())
                if not args.vector and ends[0]:
                    obs, _ = env.reset()
                bar.update(k)
            env.close()
        except Exception:  # noqa: BLE001
            report["exceptions"].append({"id": env_id, "traceback": traceback.format_exc()})
        r_id["mean_episode_length"] = r_id["steps"] / max(r_id["episodes"], 1)
        report["per_id"][env_id] = r_id
        report["steps"] += r_id["steps"]
        report["episodes"] += r_id["episodes"]
        report["sim_failures"] += r_id["sim_failures"]
    bar.close()
    report["seconds"] = round(time.perf_counter() - t0, 1)
    report["mode"] = f"make_vec(num_envs={args.vector})" if args.vector else "gymnasium.make"
    ok = not report["exceptions"] and report["sim_failures"] == 0 and report["nonfinite_obs"] == 0 \
        and report["nonfinite_reward"] == 0 and report["obs_outside_space"] == 0
    report["ok"] = ok
    shown = dict(report, exceptions=report["exceptions"][:5], n_exceptions=len(report["exceptions"]))
    print(json.dumps(shown, indent=2))
    print(("OK: " if ok else "PROBLEMS: ") + f"{report['steps']} steps over {len(ENV_IDS)} ids, "
          f"{len(report['exceptions'])} exceptions, {report['sim_failures']} failed simulations, "
          f"{report['nonfinite_obs']} non-finite observations, {report['nonfinite_reward']} non-finite rewards")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
