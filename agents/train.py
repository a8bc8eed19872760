"""Train a Stable-Baselines3 agent (PPO, SAC, TD3) on a flapgym environment.

    python agents/train.py --env flapgym/MonarchHover-v0 --algo sac --timesteps 50000 --seed 0 --out runs/sac-hover

Hyperparameters come from ``configs/agents/<algo>.yml`` (rl-zoo3 format, keyed by env
id); command-line flags override. The output folder receives the resolved config
(``config.yml``), periodic checkpoints (``checkpoints/``, with the replay buffer for
off-policy algorithms), the best model (``best_model.zip``), the final model
(``final_model.zip``), the evaluation logs and a ``train_summary.json``.

Best model. Every ``--eval-freq`` steps the policy flies a deterministic
``--steady-wingbeats`` rollout from the task's start (no reset noise) and its steady
state (the last 10 wingbeats, as in ``agents/evaluate.py``) is logged to
``steady_evals.jsonl``. ``best_model.zip`` is the policy with the lowest steady J among
those whose steady state is periodic (|dv| <= ``--select-dv``, position drift per wingbeat
<= ``--select-drift``, not terminated): the task's objective, where the env reward is a
proxy for it. SB3's EvalCallback still runs (mean episode reward over
``--eval-episodes`` episodes with reset noise, ``evaluations.npz``) and keeps its best
model in ``best_by_reward/best_model.zip``. ``--resume`` continues from the
newest checkpoint. Nothing is written outside ``--out``.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
ALGOS = ("ppo", "sac", "td3")
# keys of the rl-zoo3 files that are not constructor arguments of the algorithm
_ZOO_ONLY = {"n_timesteps", "n_envs", "normalize", "noise_type", "noise_std", "env_wrapper", "frame_stack",
             "callback", "vec_env_wrapper", "normalize_kwargs"}


def load_hyperparams(algo: str, env_id: str, conf: Path | None = None) -> dict[str, Any]:
    """The env id's entry of ``configs/agents/<algo>.yml`` (or ``conf``), YAML anchors resolved."""
    path = conf or ROOT / "configs" / "agents" / f"{algo}.yml"
    if not path.exists():
        raise SystemExit(f"train.py: error: hyperparameter file {path} not found")
    with open(path) as fh:
        d = yaml.safe_load(fh)
    if env_id in d:
        return dict(d[env_id])
    if "default" in d:
        return dict(d["default"])
    raise SystemExit(f"train.py: error: {path} has no entry for {env_id!r} (keys: {sorted(d)})")


def make_vec_env(env_id: str, n_envs: int, seed: int, env_kwargs: dict[str, Any] | None = None):
    import gymnasium as gym
    from stable_baselines3.common.env_util import make_vec_env as sb3_make_vec_env

    import flapgym.envs  # noqa: F401  (registers the ids)

    return sb3_make_vec_env(lambda **kw: gym.make(env_id, **(env_kwargs or {})), n_envs=n_envs, seed=seed)


def build_model(algo: str, env, hp: dict[str, Any], seed: int, tensorboard: str | None, device: str = "cpu"):
    import stable_baselines3 as sb3
    from stable_baselines3.common.noise import NormalActionNoise

    cls = {"ppo": sb3.PPO, "sac": sb3.SAC, "td3": sb3.TD3}[algo]
    kw = {k: v for k, v in hp.items() if k not in _ZOO_ONLY}
    policy = kw.pop("policy", "MlpPolicy")
    if algo == "td3" and hp.get("noise_type", "normal") == "normal":
        dim = env.action_space.shape[0]
        kw["action_noise"] = NormalActionNoise(np.zeros(dim), float(hp.get("noise_std", 0.1)) * np.ones(dim))
    if isinstance(kw.get("policy_kwargs"), str):
        raise SystemExit("train.py: error: policy_kwargs must be a YAML mapping (flapgym never evaluates strings)")
    return cls(policy, env, seed=seed, tensorboard_log=tensorboard, device=device, verbose=0, **kw)


def config_callbacks(hp: dict[str, Any]) -> list:
    """The callbacks of the config's ``callback`` key, read as rl-zoo3 reads it: a dotted
    class name, a ``{name: kwargs}`` mapping, or a list of them."""
    import importlib

    spec = hp.get("callback")
    if spec is None:
        return []
    out = []
    for item in spec if isinstance(spec, list) else [spec]:
        name, kwargs = (next(iter(item.items())) if isinstance(item, dict) and len(item) == 1 else (item, {}))
        if not isinstance(name, str) or "." not in name or not isinstance(kwargs, dict):
            raise SystemExit(f"train.py: error: callback entries are 'module.Class' or {{'module.Class': {{kwargs}}}}, "
                             f"got {item!r}")
        mod, _, cls = name.rpartition(".")
        try:
            klass = getattr(importlib.import_module(mod), cls)
        except (ImportError, AttributeError) as e:
            raise SystemExit(f"train.py: error: callback {name!r} cannot be imported ({e})") from None
        try:
            out.append(klass(**kwargs))
        except (TypeError, ValueError) as e:
            raise SystemExit(f"train.py: error: callback {name}: {e}") from None
    return out


def steady_eval_callback(env_id: str, env_kwargs: dict[str, Any], out: Path, freq: int, wingbeats: int,
                         dv_tol: float, drift_tol: float):
    """The best-model callback described in the module docstring."""
    from stable_baselines3.common.callbacks import BaseCallback

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from evaluate import make_env, rollout, steady_figures

    class SteadyEval(BaseCallback):
        def __init__(self):
            super().__init__()
            self.log = out / "steady_evals.jsonl"
            self.best = float("inf")
            self.best_record: dict[str, Any] | None = None  # the evaluation best_model.zip is

        def _init_callback(self) -> None:
            self.env = make_env({"env_id": env_id, "env_kwargs": env_kwargs}, wingbeats)
            if self.log.exists():  # a resumed run keeps the best found before
                for line in self.log.read_text().splitlines():
                    rec = json.loads(line)
                    if rec["best"]:
                        self.best, self.best_record = rec["J_mean"], rec

        def _on_step(self) -> bool:
            if self.n_calls % freq:
                return True
            s = steady_figures(rollout(self.model, self.env, seed=0))
            periodic = bool(not s["terminated"] and s["dv_max"] <= dv_tol
                            and s["position_drift_per_wingbeat_max"] <= drift_tol)
            rec = {"timesteps": int(self.num_timesteps), "periodic": periodic, **s}
            rec["best"] = periodic and s["J_mean"] < self.best
            if rec["best"]:
                self.best, self.best_record = s["J_mean"], rec
                self.model.save(out / "best_model.zip")
            with open(self.log, "a") as fh:
                fh.write(json.dumps(rec) + "\n")
            return True

    return SteadyEval()


def latest_checkpoint(out: Path) -> tuple[Path | None, int]:
    ck = out / "checkpoints"
    best, steps = None, -1
    for p in ck.glob("model_*_steps.zip"):
        m = re.match(r"model_(\d+)_steps\.zip", p.name)
        if m and int(m.group(1)) > steps:
            best, steps = p, int(m.group(1))
    return best, max(steps, 0)


def parse_args(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="flapgym/MonarchHover-v0", help="environment id")
    p.add_argument("--algo", choices=ALGOS, default="sac")
    p.add_argument("--timesteps", type=int, default=None, help="training wingbeats (default: the config's n_timesteps)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--n-envs", type=int, default=None, help="parallel envs (default: the config's n_envs or 1)")
    p.add_argument("--out", type=Path, required=True, help="output folder (everything is written inside it)")
    p.add_argument("--conf", type=Path, default=None, help="hyperparameter file (rl-zoo3 format)")
    p.add_argument("--env-kwargs", type=str, default="{}", help="JSON dict passed to gymnasium.make")
    p.add_argument("--eval-freq", type=int, default=5000, help="evaluate every N steps (per env)")
    p.add_argument("--eval-episodes", type=int, default=3)
    p.add_argument("--steady-wingbeats", type=int, default=60,
                   help="wingbeats of the deterministic rollout that selects the best model")
    p.add_argument("--select-dv", type=float, default=1e-3,
                   help="periodic if the steady |dv| is at most this (m/s)")
    p.add_argument("--select-drift", type=float, default=1e-4,
                   help="periodic if the steady position drift per wingbeat is at most this (m)")
    p.add_argument("--checkpoint-freq", type=int, default=10000, help="checkpoint every N steps (per env)")
    p.add_argument("--budget-min", type=float, default=None, help="stop after this many minutes of training (wall)")
    p.add_argument("--tensorboard", action="store_true", help="log to OUT/tb")
    p.add_argument("--resume", action="store_true", help="continue from the newest checkpoint in OUT")
    p.add_argument("--threads", type=int, default=1, help="torch threads (1: reproducible on one core)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    if args.timesteps is not None and args.timesteps <= 0:
        raise SystemExit("train.py: error: --timesteps must be > 0")
    if args.steady_wingbeats < 11:
        raise SystemExit(f"train.py: error: --steady-wingbeats must be >= 11 (10 steady ones after a transient), "
                         f"got {args.steady_wingbeats}")
    for k in ("select_dv", "select_drift"):
        if not getattr(args, k) > 0:
            raise SystemExit(f"train.py: error: --{k.replace('_', '-')} must be > 0, got {getattr(args, k)}")
    try:
        env_kwargs = json.loads(args.env_kwargs)
        assert isinstance(env_kwargs, dict)
    except (json.JSONDecodeError, AssertionError):
        raise SystemExit(f"train.py: error: --env-kwargs must be a JSON object, got {args.env_kwargs!r}") from None

    import torch
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    torch.set_num_threads(max(1, args.threads))
    hp = load_hyperparams(args.algo, args.env, args.conf)
    n_envs = args.n_envs or int(hp.get("n_envs", 1))
    total = int(args.timesteps or hp.get("n_timesteps", 100000))
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    resolved = {"env_id": args.env, "algo": args.algo, "seed": args.seed, "n_envs": n_envs, "n_timesteps": total,
                "env_kwargs": env_kwargs, "hyperparams": hp, "torch_threads": args.threads,
                "torch_version": str(torch.__version__)}
    (out / "config.yml").write_text(yaml.safe_dump(resolved, sort_keys=False))

    env = make_vec_env(args.env, n_envs, args.seed, env_kwargs)
    eval_env = make_vec_env(args.env, 1, args.seed + 10_000, env_kwargs)
    norm = hp.get("normalize", False)
    if norm:
        nk = norm if isinstance(norm, dict) else {}
        env = VecNormalize(env, **nk)
        eval_env = VecNormalize(eval_env, training=False, norm_reward=False, **{k: v for k, v in nk.items() if k != "norm_reward"})

    ckpt, done_steps = latest_checkpoint(out) if args.resume else (None, 0)
    if ckpt is not None:
        import stable_baselines3 as sb3

        cls = {"ppo": sb3.PPO, "sac": sb3.SAC, "td3": sb3.TD3}[args.algo]
        model = cls.load(ckpt, env=env, device="cpu")
        rb = ckpt.with_name(ckpt.name.replace("model_", "model_replay_buffer_").replace(".zip", ".pkl"))
        if rb.exists() and hasattr(model, "load_replay_buffer"):
            model.load_replay_buffer(rb)
        print(f"resuming from {ckpt.name} ({done_steps} steps done)")
    else:
        if args.resume:
            print("no checkpoint found: starting afresh")
        model = build_model(args.algo, env, hp, args.seed, str(out / "tb") if args.tensorboard else None)

    from stable_baselines3.common.callbacks import BaseCallback

    class WallBudget(BaseCallback):
        """Stop training when the wall-clock budget is spent (checked every step)."""

        def __init__(self, seconds: float | None):
            super().__init__()
            self.seconds, self.t0 = seconds, time.time()

        def _on_step(self) -> bool:
            return self.seconds is None or time.time() - self.t0 < self.seconds

    steady_eval = steady_eval_callback(args.env, env_kwargs, out, max(1, args.eval_freq // n_envs),
                                       args.steady_wingbeats, args.select_dv, args.select_drift)
    callbacks = CallbackList(config_callbacks(hp) + [
        WallBudget(None if args.budget_min is None else 60.0 * args.budget_min),
        CheckpointCallback(save_freq=max(1, args.checkpoint_freq // n_envs), save_path=str(out / "checkpoints"),
                           name_prefix="model", save_replay_buffer=args.algo != "ppo",
                           save_vecnormalize=bool(norm)),
        EvalCallback(eval_env, best_model_save_path=str(out / "best_by_reward"), log_path=str(out),
                     eval_freq=max(1, args.eval_freq // n_envs), n_eval_episodes=args.eval_episodes,
                     deterministic=True, verbose=0),
        steady_eval,
    ])
    remaining = max(0, total - done_steps)
    t0 = time.time()
    model.learn(total_timesteps=remaining, callback=callbacks, progress_bar=not args.quiet,
                reset_num_timesteps=ckpt is None, tb_log_name=f"{args.algo}")
    wall = time.time() - t0
    model.save(out / "final_model")
    if norm:
        env.save(str(out / "vecnormalize.pkl"))
    summary = {"env_id": args.env, "algo": args.algo, "seed": args.seed, "timesteps": int(model.num_timesteps),
               "budget_min": args.budget_min,
               "wall_s": wall, "steps_per_s": (model.num_timesteps - done_steps) / wall if wall > 0 else None,
               "resumed_from": ckpt.name if ckpt else None, "machine_cpus": os.cpu_count()}
    best = steady_eval.best_record  # None before the first periodic evaluation
    summary["best_model"] = (None if best is None else
                             {k: best[k] for k in ("timesteps", "J_mean", "dv_max", "position_drift_per_wingbeat_max")})
    ev = out / "evaluations.npz"
    if ev.exists():
        z = np.load(ev)
        summary["eval_timesteps"] = z["timesteps"].tolist()
        summary["eval_mean_reward"] = z["results"].mean(1).tolist()
    (out / "train_summary.json").write_text(json.dumps(summary, indent=2))
    print(json.dumps({k: v for k, v in summary.items() if not k.startswith("eval_")}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
