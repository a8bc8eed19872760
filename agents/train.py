"""Train a Stable-Baselines3 agent (ARS by default; SAC, PPO, TD3, TQC, CrossQ) on a flapgym environment.

    python agents/train.py --env flapgym/MonarchHover-v0 --seed 0 --budget-min 30 --out runs/ars-hover

Hyperparameters come from ``configs/agents/<algo>.yml`` (rl-zoo3 format, keyed by env
id, including its ``callback`` and ``env_kwargs`` keys); command-line flags override
(``--env-kwargs`` key by key over the config's ``env_kwargs``, where rl-zoo3 replaces them whole). The output folder
receives the resolved config (``config.yml``), checkpoints (``checkpoints/``, with the
replay buffer for off-policy algorithms), the best model (``best_model.zip``), the final
model (``final_model.zip``), the evaluation logs, SB3's log (``logs/progress.csv``) and a
``train_summary.json``. Nothing is written outside ``--out``.

Best model. Every ``--eval-freq`` steps and once at the end, the policy flies a
deterministic ``--steady-wingbeats`` rollout from the task's start (no reset noise) and its
steady state (the last 10 wingbeats) is logged to ``steady_evals.jsonl``.
``best_model.zip`` is the policy with the lowest steady J among the evaluations that are
periodic (|dv| <= ``--select-dv``, position drift per wingbeat <= ``--select-drift``, not
terminated) and hold the start (within ``--select-position``): the task's objective, where
the env reward is a proxy for it. If none qualifies (a short run), it is the final policy and
``train_summary.json`` says so (``best_model.criteria_met`` false); the final policy's figures
are reported beside the best one's (``final_model``). SB3's EvalCallback still runs (mean
episode reward over ``--eval-episodes`` episodes with reset noise, ``evaluations.npz``) and
keeps its best model in ``best_by_reward/best_model.zip``.

Validation (``--validation-episodes N``; by default 32 when the env keywords set
``residual``, as the gust, cruise and free-hover entries of ``ars.yml`` do, else 0). On a
disturbed or commanded task no evaluation is a periodic gait, and the EvalCallback's new
random episodes rank luck. With N > 0 the policy
flies the same N resets at training start, every ``--validation-freq`` steps and at the end
(flapgym.rl.ValidationCallback, ``validation.jsonl``), and
``best_by_validation/best_model.zip`` is the one with the highest mean return: for residual
ARS, which starts as its base controller, never below the base on those episodes.

Checkpoints every ``--checkpoint-freq`` steps, every ``--checkpoint-minutes`` of wall time
and at the end, written atomically (flapgym.rl.AtomicCheckpoint); ``--resume`` continues
from the newest readable one (a truncated one is skipped with a message).

Runs that cannot be lost: one run at a time holds ``--out`` (the lock of ``flapgym
optimize``, ``OUT/.flapgym.lock``; a second run is refused with the holder's pid); a folder
that holds a run is never started afresh or relabelled (without ``--resume`` it is refused;
``--resume`` refuses, naming the difference, an env, algorithm, seed, env keywords or
hyperparameters other than the run's ``config.yml``; only ``--timesteps`` may change); the
progress log (``logs/progress.csv``), ``evaluations.npz`` and ``steady_evals.jsonl`` are
appended to across resumes, never truncated (also after a ``kill -9``). Bad arguments exit
with status 2 and one line, before anything is written.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from flapgym.errors import FlapgymValueError

ROOT = Path(__file__).resolve().parent.parent
# flapgym.rl.algos.ALGOS, listed here so that --help and argument errors do not import torch
ALGOS = ("ppo", "sac", "td3", "tqc", "crossq", "ars")

# ARS: on the tuning seeds it came within 2-4 % of the optimizer's hover J in 30 minutes where
# SAC stayed at 10-14 % (docs/agents.md)
DEFAULT_ALGO = "ars"
# keys of the rl-zoo3 files that are not constructor arguments of the algorithm
_ZOO_ONLY = {"n_timesteps", "n_envs", "normalize", "noise_type", "noise_std", "env_wrapper", "frame_stack",
             "callback", "vec_env_wrapper", "normalize_kwargs", "env_kwargs"}


#: --seed range (numpy's and torch's seeds are 32-bit)
MAX_SEED = 2**32 - 1
#: --n-envs range
MAX_N_ENVS = 1024
#: --timesteps range
MAX_TIMESTEPS = 10**9
#: keys of config.yml that identify a run: a resume must match them all
RUN_IDENTITY = ("env_id", "algo", "seed", "n_envs", "vec_env", "env_kwargs", "hyperparams")


class TrainError(FlapgymValueError):
    """A bad argument or input: train.py prints ``train.py: error: <message>`` and exits 2."""


def config_dir() -> Path:
    """Where the shipped agent configs live (the source tree's configs/agents)."""
    return ROOT / "configs" / "agents"


def load_hyperparams(algo: str, env_id: str, conf: Path | None = None) -> dict[str, Any]:
    """The env id's entry of ``configs/agents/<algo>.yml`` (or ``conf``), YAML anchors resolved."""
    from flapgym._files import load_mapping_file

    path = conf or config_dir() / f"{algo}.yml"
    d = load_mapping_file(path, "hyperparameter", allow_aliases=True)  # rl-zoo3 files share settings by anchors
    if not isinstance(d, dict):
        raise TrainError(f"hyperparameter file {path} must be a mapping of env ids to settings")
    if env_id in d:
        return dict(d[env_id])
    if "default" in d:
        return dict(d["default"])
    raise TrainError(f"{path} has no entry for {env_id!r} (keys: {sorted(map(str, d))})")


def merged_env_kwargs(hp: dict[str, Any], cli: dict[str, Any]) -> dict[str, Any]:
    """The env keywords of a run: the config's ``env_kwargs`` (e.g. reward weights of an
    algorithm's shipped default), then ``--env-kwargs`` key by key over them."""
    conf = hp.get("env_kwargs") or {}
    if not isinstance(conf, dict):
        raise TrainError(f"env_kwargs in the hyperparameter file must be a mapping, got {conf!r}")
    return {**conf, **cli}


#: --validation-episodes when it is not given and the run trains residual actions
VALIDATION_EPISODES = 32


def default_validation_episodes(env_kwargs: dict[str, Any]) -> int:
    """--validation-episodes when it is not given: :data:`VALIDATION_EPISODES` for residual
    actions (``residual=`` in the env keywords: the kept policy is then never below the base
    controller on the validation episodes), 0 (off) otherwise. A default of train.py, not a
    config key, because rl-zoo3 hands every key it does not know to the algorithm."""
    return VALIDATION_EPISODES if env_kwargs.get("residual") else 0


def population_rows(algo: str, hp: dict[str, Any]) -> int | None:
    """For ARS, the number of envs with which its candidates fly at once as rows of the
    batched vector env (flapgym.rl.algos.population_rows); None for the other algorithms."""
    if algo != "ars":
        return None
    from flapgym.rl.algos import population_rows as rows

    return rows(**{k: hp[k] for k in ("n_delta", "n_eval_episodes") if k in hp})


def make_vec_env(env_id: str, n_envs: int, seed: int, env_kwargs: dict[str, Any] | None = None,
                 batched: bool = False):
    """SB3's ``make_vec_env`` (n_envs single envs stepped in turn) or, with ``batched``,
    flapgym's batched vector env (all rows in one simulator call, on all cores)."""
    if batched:
        from stable_baselines3.common.vec_env import VecMonitor

        from flapgym.rl import make_sb3_vec_env

        # VecMonitor: episode statistics, as the Monitor SB3's make_vec_env wraps each env in
        return VecMonitor(make_sb3_vec_env(env_id, num_envs=n_envs, seed=seed, **(env_kwargs or {})))
    import gymnasium as gym
    from stable_baselines3.common.env_util import make_vec_env as sb3_make_vec_env

    import flapgym.envs  # noqa: F401  (registers the ids)

    return sb3_make_vec_env(lambda **kw: gym.make(env_id, **(env_kwargs or {})), n_envs=n_envs, seed=seed)


def algo_class(algo: str):
    from flapgym.rl.algos import algo_class as cls

    try:
        return cls(algo)
    except ImportError as e:
        raise TrainError(f"--algo {algo}: {e}") from None


def build_model(algo: str, env, hp: dict[str, Any], seed: int, tensorboard: str | None, device: str = "cpu"):
    from stable_baselines3.common.noise import NormalActionNoise

    kw = {k: v for k, v in hp.items() if k not in _ZOO_ONLY}
    policy = kw.pop("policy", "MlpPolicy")
    if algo == "td3" and hp.get("noise_type", "normal") == "normal":
        dim = env.action_space.shape[0]
        kw["action_noise"] = NormalActionNoise(np.zeros(dim), float(hp.get("noise_std", 0.1)) * np.ones(dim))
    if isinstance(kw.get("policy_kwargs"), str):
        raise TrainError("policy_kwargs must be a YAML mapping (flapgym never evaluates strings)")
    from flapgym.rl.algos import schedules

    try:
        kw = schedules(kw)
        return algo_class(algo)(policy, env, seed=seed, tensorboard_log=tensorboard, device=device, verbose=0, **kw)
    except (TypeError, ValueError) as e:
        raise TrainError(f"hyperparameters for {algo}: {e}") from None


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
            raise TrainError(f"callback entries are 'module.Class' or {{'module.Class': {{kwargs}}}}, got {item!r}")
        mod, _, cls = name.rpartition(".")
        try:
            klass = getattr(importlib.import_module(mod), cls)
        except (ImportError, AttributeError) as e:
            raise TrainError(f"callback {name!r} cannot be imported ({e})") from None
        try:
            out.append(klass(**(kwargs or {})))
        except (TypeError, ValueError) as e:
            raise TrainError(f"callback {name}: {e}") from None
    return out


def parse_args(argv=None) -> argparse.Namespace:
    from flapgym.cli import script_parser

    p = script_parser("train.py", __doc__.split("\n\n")[0])
    p.add_argument("--env", default="flapgym/MonarchHover-v0", help="environment id")
    p.add_argument("--algo", choices=ALGOS, default=DEFAULT_ALGO, help=f"algorithm (default {DEFAULT_ALGO})")
    p.add_argument("--timesteps", type=int, default=None,
                   help=f"training wingbeats, 1 to {MAX_TIMESTEPS} (default: the config's n_timesteps)")
    p.add_argument("--seed", type=int, default=0, help=f"seed, 0 to {MAX_SEED} (default 0)")
    p.add_argument("--n-envs", type=int, default=None,
                   help=f"parallel envs, 1 to {MAX_N_ENVS} (default: the config's n_envs or 1)")
    p.add_argument("--out", type=Path, required=True, help="output folder (everything is written inside it)")
    p.add_argument("--conf", type=Path, default=None, help="hyperparameter file (rl-zoo3 format)")
    p.add_argument("--env-kwargs", type=str, default="{}", help="JSON dict passed to gymnasium.make")
    p.add_argument("--eval-freq", type=int, default=5000, help="evaluate every N steps (per env)")
    p.add_argument("--eval-episodes", type=int, default=3)
    p.add_argument("--validation-episodes", type=int, default=None,
                   help="keep the policy with the best mean return on this many fixed validation episodes in "
                        f"OUT/best_by_validation (0: off; default {VALIDATION_EPISODES} with residual=, else 0)")
    p.add_argument("--validation-freq", type=int, default=50000,
                   help="validate every N steps (all envs; default 50000)")
    p.add_argument("--steady-wingbeats", type=int, default=60,
                   help="wingbeats of the deterministic rollout that selects the best model")
    p.add_argument("--select-dv", type=float, default=1e-3,
                   help="periodic if the steady |dv| is at most this (m/s)")
    p.add_argument("--select-drift", type=float, default=1e-4,
                   help="periodic if the steady position drift per wingbeat is at most this (m)")
    p.add_argument("--select-position", type=float, default=0.02,
                   help="holds the start if the steady position error is at most this (m)")
    p.add_argument("--checkpoint-freq", type=int, default=10000, help="checkpoint every N steps (per env)")
    p.add_argument("--checkpoint-minutes", type=float, default=5.0, help="and every this many minutes of wall time")
    p.add_argument("--budget-min", type=float, default=None, help="stop after this many minutes of training (wall)")
    p.add_argument("--tensorboard", action="store_true", help="log to OUT/tb")
    p.add_argument("--resume", action="store_true", help="continue from the newest checkpoint in OUT")
    p.add_argument("--threads", type=int, default=1, help="torch threads (1: reproducible on one core)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p.parse_args(argv)


def check_args(args: argparse.Namespace) -> dict[str, Any]:
    """Validate the arguments before any work (nothing is written); returns the env kwargs."""
    from flapgym.cli._checks import check_int, check_out_dir

    if args.timesteps is not None and args.timesteps <= 0:
        raise TrainError(f"--timesteps must be > 0, got {args.timesteps}")
    check_int("--timesteps", args.timesteps, 1, MAX_TIMESTEPS)
    check_int("--seed", args.seed, 0, MAX_SEED)
    check_int("--n-envs", args.n_envs, 1, MAX_N_ENVS)
    if args.steady_wingbeats < 11:
        raise TrainError(f"--steady-wingbeats must be >= 11 (10 steady ones after a transient), "
                         f"got {args.steady_wingbeats}")
    for k in ("select_dv", "select_drift", "select_position", "checkpoint_minutes"):
        if not getattr(args, k) > 0:
            raise TrainError(f"--{k.replace('_', '-')} must be > 0, got {getattr(args, k)}")
    check_int("--validation-episodes", args.validation_episodes, 0, MAX_N_ENVS)
    for k in ("eval_freq", "eval_episodes", "checkpoint_freq", "threads", "validation_freq"):
        if getattr(args, k) < 1:
            raise TrainError(f"--{k.replace('_', '-')} must be >= 1, got {getattr(args, k)}")
    if args.budget_min is not None and not args.budget_min > 0:
        raise TrainError(f"--budget-min must be > 0, got {args.budget_min}")
    try:
        env_kwargs = json.loads(args.env_kwargs)
    except json.JSONDecodeError:
        env_kwargs = None
    if not isinstance(env_kwargs, dict):
        raise TrainError(f"--env-kwargs must be a JSON object, got {args.env_kwargs!r}")
    import gymnasium as gym

    import flapgym.envs  # noqa: F401  (registers the ids)

    # the ids without their common prefix and version, so that the one-line error holds them all
    names = sorted(k.split("/", 1)[1] for k in gym.registry if k.startswith("flapgym/"))
    common = "-v0" if all(n.endswith("-v0") for n in names) else ""
    ids = "flapgym/{" + ", ".join(n[:len(n) - len(common)] for n in names) + "}" + common
    try:
        gym.spec(args.env)
    except gym.error.Error as e:
        raise TrainError(f"--env {args.env!r}: {e} (flapgym ids: {ids})") from None
    if not args.env.startswith("flapgym/"):
        raise TrainError(f"--env {args.env!r} is not a flapgym environment: {ids}")
    check_out_dir("--out", args.out)
    return env_kwargs


def check_env_kwargs(env_id: str, env_kwargs: dict[str, Any]) -> None:
    """Build the env once with the run's keywords: a bad keyword or value is an argument error
    (the message names the keyword), before anything is written."""
    import gymnasium as gym

    try:
        gym.make(env_id, **env_kwargs).close()
    except (FlapgymValueError, TypeError) as e:
        raise TrainError(f"--env-kwargs (over the config's env_kwargs): {e}") from None


def check_run_folder(out: Path, resolved: dict[str, Any], resume: bool) -> None:
    """A folder that holds a run (``config.yml``) is continued only by ``--resume`` of the same
    run: refuse a fresh run there, a resume of another run (naming the first difference) and a
    resume of a folder that holds none. Reads only; raises TrainError."""
    from flapgym._files import load_mapping_file
    from flapgym.cli._checks import FolderLock

    FolderLock(out, "--out", "agents/train.py").check_free()  # a run going on: say that first
    cfg = out / "config.yml"
    if not cfg.exists():
        if resume:
            raise TrainError(f"--resume: --out {str(out)!r} holds no training run (no config.yml); "
                             f"leave out --resume to start one")
        if (out / "checkpoints").exists() or (out / "final_model.zip").exists():
            raise TrainError(f"--out {str(out)!r} holds checkpoints or models but no config.yml; choose another --out")
        return
    old = load_mapping_file(cfg, "training run config", allow_aliases=True)  # safe_dump may share by anchors
    if not isinstance(old, dict):
        raise TrainError(f"{cfg}: not a training run config (a mapping with env_id, algo, ...)")
    label = f"{old.get('env_id')}, {old.get('algo')}, seed {old.get('seed')}"
    if not resume:
        raise TrainError(f"--out {str(out)!r} already holds a training run ({label}): --resume continues it, "
                         f"or choose another --out")
    ov, nv = ((c.get("validation") or {}).get("episodes", 0) for c in (old, resolved))
    if ov != nv:  # the best so far was chosen on the run's validation episodes
        raise TrainError(f"--resume: the run validates on {ov} episodes, {nv} now; pass --validation-episodes {ov}")
    for k in RUN_IDENTITY:
        a, b = old.get(k), resolved[k]
        if k == "hyperparams" and isinstance(a, dict):  # --timesteps may change on resume
            a, b = ({x: y for x, y in d.items() if x != "n_timesteps"} for d in (a, b))
        if a != b:
            if isinstance(a, dict) and isinstance(b, dict):
                diff = next(x for x in sorted(set(a) | set(b), key=str) if a.get(x) != b.get(x))
                what = f"{k}.{diff} is {a.get(diff)!r} in the run, {b.get(diff)!r} now"
            else:
                what = f"{k} is {a!r} in the run, {b!r} now"
            raise TrainError(f"--resume: {str(out)!r} is another run ({label}): {what}; "
                             f"a resume continues the same run (choose another --out for this one)")


def keep_temp_files_inside(out: Path) -> None:
    """Point the caches torch opens in the temp dir (inductor, triton) inside ``out``; SB3's
    logger is given ``out/logs`` in train() (by default it makes ``SB3-<time>`` in the temp dir)."""
    cache = out / ".cache"
    os.environ.setdefault("TORCHINDUCTOR_CACHE_DIR", str(cache / "torchinductor"))
    os.environ.setdefault("TRITON_CACHE_DIR", str(cache / "triton"))


def train(args: argparse.Namespace) -> dict[str, Any]:
    """Check everything (nothing written), then train holding the lock on ``--out``."""
    env_kwargs = check_args(args)
    out: Path = args.out
    keep_temp_files_inside(out)  # environment variables only: nothing is written yet
    import torch

    torch.set_num_threads(max(1, args.threads))
    hp = load_hyperparams(args.algo, args.env, args.conf)
    env_kwargs = merged_env_kwargs(hp, env_kwargs)
    n_envs = args.n_envs or int(hp.get("n_envs", 1))
    total = int(args.timesteps or hp.get("n_timesteps", 100000))
    batched = n_envs == population_rows(args.algo, hp)  # ARS: a row per candidate episode
    n_val = default_validation_episodes(env_kwargs) if args.validation_episodes is None else args.validation_episodes
    validation = {"episodes": n_val, "every_steps": args.validation_freq} if n_val else None
    resolved = {"env_id": args.env, "algo": args.algo, "seed": args.seed, "n_envs": n_envs,
                "vec_env": "batched" if batched else "sequential", "n_timesteps": total,
                "env_kwargs": env_kwargs, "hyperparams": hp, "torch_threads": args.threads,
                "torch_version": str(torch.__version__), "validation": validation}
    callbacks = config_callbacks(hp)  # before any output: a bad entry is an argument error
    check_env_kwargs(args.env, env_kwargs)
    check_run_folder(out, resolved, args.resume)
    from flapgym.cli._checks import FolderLock

    with FolderLock(out, "--out", "agents/train.py"):  # a second run on the same --out is refused
        return _train(args, out, hp, resolved, env_kwargs, n_envs, total, batched, callbacks)


def _train(args, out: Path, hp, resolved, env_kwargs, n_envs: int, total: int, batched: bool, callbacks):
    from stable_baselines3.common.callbacks import CallbackList, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    from flapgym.rl import (AtomicCheckpoint, LearningStartsNotice, SteadyEvalCallback, ValidationCallback,
                            WallClockBudget)
    from flapgym.rl.algos import WITHOUT_REPLAY_BUFFER
    from flapgym.rl.callbacks import appending_logger, load_latest_checkpoint, restore_eval_log

    (out / "config.yml").write_text(yaml.safe_dump(resolved, sort_keys=False))

    env = make_vec_env(args.env, n_envs, args.seed, env_kwargs, batched=batched)
    eval_env = make_vec_env(args.env, 1, args.seed + 10_000, env_kwargs, batched=batched)
    norm = hp.get("normalize", False)
    nk = norm if isinstance(norm, dict) else {}
    if norm:
        eval_env = VecNormalize(eval_env, training=False, norm_reward=False,
                                **{k: v for k, v in nk.items() if k != "norm_reward"})

    model, done_steps, ckpt = (None, 0, None)
    if args.resume:
        model, done_steps, ckpt = load_latest_checkpoint(out / "checkpoints", algo_class(args.algo), device="cpu",
                                                         log=lambda m: print(m, flush=True))
    if model is not None:
        vn = ckpt.with_name(f"model_vecnormalize_{done_steps}_steps.pkl")
        env = VecNormalize.load(str(vn), env) if norm and vn.exists() else (VecNormalize(env, **nk) if norm else env)
        model.set_env(env)
        print(f"resuming from {ckpt.name} ({done_steps} steps done)", flush=True)
    else:
        if args.resume:
            print("no checkpoint found: starting afresh", flush=True)
        env = VecNormalize(env, **nk) if norm else env
        model = build_model(args.algo, env, hp, args.seed, str(out / "tb") if args.tensorboard else None)
    model.set_logger(appending_logger(out / "logs", tensorboard=args.tensorboard))  # appends across resumes

    budget = WallClockBudget(None if args.budget_min is None else 60.0 * args.budget_min)
    steady = SteadyEvalCallback(args.env, env_kwargs, out, max(1, args.eval_freq // n_envs), args.steady_wingbeats,
                                args.select_dv, args.select_drift, args.select_position)
    checkpoint = AtomicCheckpoint(out / "checkpoints", every_steps=max(1, args.checkpoint_freq // n_envs),
                                  every_seconds=60.0 * args.checkpoint_minutes, replay_buffer=args.algo not in WITHOUT_REPLAY_BUFFER,
                                  vecnormalize=bool(norm))
    by_reward = EvalCallback(eval_env, best_model_save_path=str(out / "best_by_reward"), log_path=str(out),
                             eval_freq=max(1, args.eval_freq // n_envs), n_eval_episodes=args.eval_episodes,
                             deterministic=True, verbose=0)
    restore_eval_log(by_reward, out / "evaluations.npz", log=lambda m: print(m, flush=True))  # kept on resume
    val = resolved["validation"]  # None: off
    validation = (ValidationCallback(args.env, env_kwargs, out, max(1, val["every_steps"] // n_envs), val["episodes"])
                  if val else None)
    callbacks = CallbackList(callbacks + [
        LearningStartsNotice(),
        budget,
        by_reward,
        *([validation] if validation else []),
        steady,      # evaluates the final policy at the end of training
        checkpoint,  # and the final checkpoint
    ])
    remaining = max(0, total - done_steps)
    t0 = time.time()
    try:
        model.learn(total_timesteps=remaining, callback=callbacks, progress_bar=not args.quiet,
                    reset_num_timesteps=ckpt is None, tb_log_name=f"{args.algo}")
    finally:
        model.logger.close()  # progress.csv is flushed and closed also when training raises
    wall = time.time() - t0
    model.save(out / "final_model.zip")
    if norm:
        env.save(str(out / "vecnormalize.pkl"))
    keys = ("timesteps", "J_mean", "dv_max", "position_drift_per_wingbeat_max", "position_error_max",
            "criteria_met")
    summary = {"env_id": args.env, "algo": args.algo, "seed": args.seed, "timesteps": int(model.num_timesteps),
               "budget_min": args.budget_min, "budget_spent": budget.spent,
               "wall_s": wall, "steps_per_s": (model.num_timesteps - done_steps) / wall if wall > 0 else None,
               "resumed_from": ckpt.name if ckpt else None, "machine_cpus": os.cpu_count(),
               "selection": {"dv_max": args.select_dv, "drift_max": args.select_drift,
                             "position_error_max": args.select_position},
               "best_model": {k: steady.best_record.get(k) for k in keys},
               "final_model": {k: steady.final_record.get(k) for k in keys},
               "checkpoints": [f"model_{s}_steps.zip" for s in checkpoint.saved]}
    if validation is not None:
        recs, best = validation.records, validation.best_record
        summary["validation"] = {"episodes": validation.episodes, "seed": validation.seed, "evaluations": len(recs),
                                 "best_timesteps": best["timesteps"], "best_mean_return": best["mean_return"],
                                 "start_mean_return": recs[0]["mean_return"],
                                 "final_mean_return": recs[-1]["mean_return"],
                                 "model": "best_by_validation/best_model.zip"}
    from flapgym.rl.evaluation import optimizer_reference

    ref = optimizer_reference(args.env, env_kwargs)  # the yardstick of the summary's last line
    summary["optimizer"] = None if ref is None else {"gait": ref[0], "J": ref[1]}
    ev = out / "evaluations.npz"
    if ev.exists():
        z = np.load(ev)
        summary["eval_timesteps"] = z["timesteps"].tolist()
        summary["eval_mean_reward"] = z["results"].mean(1).tolist()
    (out / "train_summary.json").write_text(json.dumps(summary, indent=2))
    eval_env.close()
    env.close()
    return summary


def describe(summary: dict[str, Any]) -> str:
    """The end of a run in three lines; the last states the learned gait's J against the
    optimizer's gait of the same problem (``summary["optimizer"]``, shipped with flapgym)."""
    b, f, v = summary["best_model"], summary["final_model"], summary.get("validation")
    why = ("the lowest steady J among evaluations that are periodic and hold the start" if b["criteria_met"] else
           "no evaluation was periodic and within reach of the start: this is the final policy")
    lines = [] if v is None else [
        f"{v['model']}: step {v['best_timesteps']}, mean return {v['best_mean_return']:.5g} on {v['episodes']} fixed "
        f"validation episodes (start {v['start_mean_return']:.5g}, final {v['final_mean_return']:.5g})"]
    return "\n".join(lines + [
        f"best_model.zip: step {b['timesteps']}, steady J {b['J_mean']:.5g} ({why})",
        f"final_model.zip: step {f['timesteps']}, steady J {f['J_mean']:.5g}, max |dv| {f['dv_max']:.2g} m/s, "
        f"drift {f['position_drift_per_wingbeat_max']:.2g} m/wingbeat, {f['position_error_max']:.3g} m from the start",
        against_optimizer(summary),
    ])


def against_optimizer(summary: dict[str, Any]) -> str:
    """``best model: J 0.0294 = 1.030x the optimizer's 0.02865, periodic, 4 mm from the start``:
    the best model's steady J (the env's 101 samples per wingbeat, within 0.1 % of the
    1001-sample J) over the optimizer gait's, whether it flies periodically (the selection's
    --select-dv and --select-drift) and how far from the start it holds."""
    b, ref, sel = summary["best_model"], summary.get("optimizer"), summary["selection"]
    periodic = b["dv_max"] <= sel["dv_max"] and b["position_drift_per_wingbeat_max"] <= sel["drift_max"]
    state = "periodic" if periodic else (f"not periodic (max |dv| {b['dv_max']:.2g} m/s, "
                                         f"drift {b['position_drift_per_wingbeat_max']:.2g} m/wingbeat)")
    where = f"{1000 * b['position_error_max']:.0f} mm from the start"
    if b["position_error_max"] > sel["position_error_max"]:
        where += f" (more than the {1000 * sel['position_error_max']:.0f} mm the best model must hold: train longer)"
    if ref is None:
        return f"best model: J {b['J_mean']:.4g}, {state}, {where} (flapgym ships no optimizer gait for this task)"
    return (f"best model: J {b['J_mean']:.4g} = {b['J_mean'] / ref['J']:.3f}x the optimizer's {ref['J']:.4g}, "
            f"{state}, {where}")


def main(argv=None) -> int:
    from flapgym.cli import run_guarded

    args = parse_args(argv)
    return run_guarded("train.py", _main, args)


def _main(args: argparse.Namespace) -> int:
    summary = train(args)
    print(json.dumps({k: v for k, v in summary.items() if not k.startswith("eval_")}, indent=2))
    print(describe(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
