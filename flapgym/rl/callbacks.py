"""SB3 training callbacks for flapgym: SAC annealing, best model by the task's objective,
best model on fixed validation episodes, atomic wall-time checkpoints, a wall-time budget
and a notice when learning starts."""

from __future__ import annotations

import json
import os
import re
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import CSVOutputFormat
from stable_baselines3.common.utils import LinearSchedule

__all__ = ["SACAnneal", "SteadyEvalCallback", "ValidationCallback", "read_log", "AtomicCheckpoint", "load_latest_checkpoint", "WallClockBudget",
           "LearningStartsNotice", "appending_logger", "AppendingCSVOutputFormat", "restore_eval_log"]


class SACAnneal(BaseCallback):
    """Anneal SAC's target entropy and learning rate linearly with the step count.

    From ``target_entropy_start`` / ``learning_rate_start`` at step 0 to
    ``target_entropy_end`` / ``learning_rate_end`` at step ``steps``, constant after.
    The values are a function of ``model.num_timesteps`` only, so a resumed run
    continues the same schedule and a fixed seed gives the same run. The learning rate
    is SB3's own :class:`~stable_baselines3.common.utils.LinearSchedule` installed as
    SAC's ``lr_schedule`` (it applies to the actor, critic and entropy-coefficient
    optimizers); SB3 has no schedule for the target entropy, which this callback sets
    every step. In an rl-zoo3 hyperparameter file::

        callback:
          - flapgym.rl.SACAnneal:
              target_entropy_start: -36.0
              target_entropy_end: -90.0
              learning_rate_start: 0.0005
              learning_rate_end: 0.0001
              steps: 60000

    Why: a SAC policy's mean settles where the entropy-smoothed Q is best; with the
    exploration noise of early training that is not the energy optimum, and lowering
    the noise late in training moves the deterministic gait closer to it (docs/agents.md).
    """

    def __init__(self, target_entropy_start: float, target_entropy_end: float, learning_rate_start: float,
                 learning_rate_end: float, steps: int, verbose: int = 0):
        super().__init__(verbose)
        vals = dict(target_entropy_start=target_entropy_start, target_entropy_end=target_entropy_end,
                    learning_rate_start=learning_rate_start, learning_rate_end=learning_rate_end)
        for k, v in vals.items():
            if not (isinstance(v, (int, float)) and np.isfinite(v)):
                raise ValueError(f"SACAnneal: {k} must be a finite number, got {v!r}")
        for k in ("learning_rate_start", "learning_rate_end"):
            if vals[k] <= 0:
                raise ValueError(f"SACAnneal: {k} must be > 0, got {vals[k]!r}")
        if not (isinstance(steps, int) and steps >= 1):
            raise ValueError(f"SACAnneal: steps must be an integer >= 1, got {steps!r}")
        self.te0, self.te1 = float(target_entropy_start), float(target_entropy_end)
        self.lr0, self.lr1 = float(learning_rate_start), float(learning_rate_end)
        self.steps = steps

    def values(self, num_timesteps: int) -> tuple[float, float]:
        """(target entropy, learning rate) at ``num_timesteps``."""
        frac = min(1.0, max(0.0, num_timesteps / self.steps))
        return self.te0 + frac * (self.te1 - self.te0), self.lr0 + frac * (self.lr1 - self.lr0)

    def _on_training_start(self) -> None:
        if not hasattr(self.model, "target_entropy"):
            raise TypeError(f"SACAnneal works with SAC, not {type(self.model).__name__}")
        # SB3 evaluates lr_schedule at progress_remaining = 1 - num_timesteps / _total_timesteps,
        # so reaching the end value at `steps` is an end fraction of steps / _total_timesteps
        self.model.lr_schedule = LinearSchedule(self.lr0, self.lr1, self.steps / max(1, self.model._total_timesteps))
        self.model.target_entropy = self.values(self.model.num_timesteps)[0]

    def _on_step(self) -> bool:
        self.model.target_entropy = self.values(self.model.num_timesteps)[0]
        return True


class WallClockBudget(BaseCallback):
    """Stop training when ``seconds`` of wall time have passed since training started
    (None: never)."""

    def __init__(self, seconds: float | None):
        super().__init__()
        self.seconds = seconds
        self.t0 = time.time()
        self.spent = False

    def _on_training_start(self) -> None:
        self.t0 = time.time()
        # an algorithm that reads it (flapgym's ARS, which has the attribute) runs its
        # schedules on the budget's clock
        if hasattr(self.model, "wall_budget"):
            self.model.wall_budget = self

    def progress_remaining(self) -> float:
        """1 at the start of training, 0 when the budget is spent (1 without a budget)."""
        if self.seconds is None:
            return 1.0
        return min(1.0, max(0.0, 1.0 - (time.time() - self.t0) / self.seconds))

    def _on_step(self) -> bool:
        if self.seconds is not None and time.time() - self.t0 >= self.seconds:
            self.spent = True
            return False
        return True


class LearningStartsNotice(BaseCallback):
    """Say when an off-policy algorithm's learning starts: before ``learning_starts`` the
    steps are random actions and cheap, after it every step also trains the networks
    (``gradient_steps`` updates), so the progress bar slows down by an order of magnitude."""

    def __init__(self, stream=None):
        super().__init__()
        self.stream = stream
        self.said = False

    def _say(self, text: str) -> None:
        print(text, file=self.stream or sys.stdout, flush=True)

    def _on_training_start(self) -> None:
        ls = getattr(self.model, "learning_starts", None)
        if ls is None or self.model.num_timesteps >= ls:
            self.said = True
            return
        self._say(f"steps 1-{ls}: random actions to fill the replay buffer (learning_starts {ls}); after them every "
                  f"step also makes {self.model.gradient_steps} gradient update(s), so steps/s drops")

    def _on_step(self) -> bool:
        if not self.said and self.model.num_timesteps >= self.model.learning_starts:
            self.said = True
            self._say(f"step {self.model.num_timesteps}: learning starts (the networks train from now on)")
        return True


def _atomic_write(path: Path, write) -> None:
    """``write(file_object)`` into a temporary file beside ``path``, then rename it onto ``path``."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


_CKPT = re.compile(r"model_(\d+)_steps\.zip")


def checkpoint_paths(folder: Path, steps: int) -> dict[str, Path]:
    """The files of the checkpoint at ``steps`` (SB3's CheckpointCallback names)."""
    return {"model": folder / f"model_{steps}_steps.zip",
            "replay_buffer": folder / f"model_replay_buffer_{steps}_steps.pkl",
            "vecnormalize": folder / f"model_vecnormalize_{steps}_steps.pkl"}


def list_checkpoints(folder: Path) -> list[int]:
    """Step counts of the checkpoints in ``folder``, newest first."""
    if not folder.is_dir():
        return []
    return sorted((int(m.group(1)) for p in folder.iterdir() if (m := _CKPT.fullmatch(p.name))), reverse=True)


class AtomicCheckpoint(BaseCallback):
    """Checkpoint every ``every_steps`` calls, every ``every_seconds`` of wall time and at
    the end of training, each file written to a temporary name and renamed into place (a
    kill mid-save leaves the previous checkpoint intact). The replay buffer (off-policy
    algorithms) and the VecNormalize statistics are written before the model, so a model
    file marks a complete checkpoint; only the ``keep`` newest checkpoints are kept (replay
    buffers are large)."""

    def __init__(self, folder: Path, every_steps: int | None = None, every_seconds: float | None = 300.0,
                 replay_buffer: bool = True, vecnormalize: bool = False, keep: int = 2, verbose: int = 0):
        super().__init__(verbose)
        self.folder = Path(folder)
        self.every_steps, self.every_seconds = every_steps, every_seconds
        self.replay_buffer, self.vecnormalize, self.keep = replay_buffer, vecnormalize, max(1, keep)
        self.last_t = time.time()
        self.last_steps = -1
        self.saved: list[int] = []

    def _on_training_start(self) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        self.last_t = time.time()

    def _on_step(self) -> bool:
        due_steps = self.every_steps is not None and self.n_calls % self.every_steps == 0
        due_time = self.every_seconds is not None and time.time() - self.last_t >= self.every_seconds
        if due_steps or due_time:
            self.save()
        return True

    def _on_training_end(self) -> None:
        self.save()

    def save(self) -> Path:
        steps = int(self.model.num_timesteps)
        paths = checkpoint_paths(self.folder, steps)
        if steps != self.last_steps:
            if self.replay_buffer and hasattr(self.model, "save_replay_buffer"):
                _atomic_write(paths["replay_buffer"], self.model.save_replay_buffer)
            venv = self.model.get_vec_normalize_env()
            if self.vecnormalize and venv is not None:
                import pickle

                _atomic_write(paths["vecnormalize"], lambda fh: pickle.dump(venv, fh))
            _atomic_write(paths["model"], self.model.save)
            self.last_steps = steps
            self.saved.append(steps)
            if self.verbose:
                print(f"checkpoint {paths['model'].name}", flush=True)
            for old in list_checkpoints(self.folder)[self.keep:]:
                for p in checkpoint_paths(self.folder, old).values():
                    p.unlink(missing_ok=True)
        self.last_t = time.time()
        return paths["model"]


def load_latest_checkpoint(folder: Path, algo_cls, env=None, device: str = "cpu", log=print):
    """``(model, steps, path)`` of the newest readable checkpoint in ``folder`` (its replay
    buffer loaded too), falling back past unreadable ones (a truncated file) with a message
    through ``log``; ``(None, 0, None)`` if there is none."""
    for steps in list_checkpoints(Path(folder)):
        paths = checkpoint_paths(Path(folder), steps)
        try:
            model = algo_cls.load(paths["model"], env=env, device=device)
            if paths["replay_buffer"].exists() and hasattr(model, "load_replay_buffer"):
                model.load_replay_buffer(paths["replay_buffer"])
        except Exception as e:  # noqa: BLE001  (a truncated zip or pickle raises many kinds)
            log(f"checkpoint {paths['model'].name} is unreadable ({type(e).__name__}: {str(e)[:120]}): "
                f"trying the previous one")
            continue
        return model, steps, paths["model"]
    return None, 0, None


def read_log(path: Path, log=print) -> list[dict[str, Any]]:
    """The records of a JSON-lines log written by the evaluation callbacks; a line that does
    not parse (a kill mid-append) is skipped with a message and the file is made to end in a
    newline, so the next append starts a line of its own."""
    path = Path(path)
    if not path.exists():
        return []
    text = path.read_text()
    out = []
    for i, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError:
            log(f"{path.name}: line {i} is cut short or unreadable; skipped")
    if text and not text.endswith("\n"):
        with open(path, "a") as fh:
            fh.write("\n")
    return out


class SteadyEvalCallback(BaseCallback):
    """Keep the policy with the lowest steady J among periodic evaluations that hold the start.

    Every ``eval_freq`` calls, and once at the end of training, the policy flies a
    deterministic ``wingbeats``-wingbeat rollout from the task's start (no reset noise;
    :func:`flapgym.rl.rollout`); its steady figures (:func:`flapgym.rl.steady_figures`) are
    appended to ``out/steady_evals.jsonl``. An evaluation qualifies when it did not
    terminate, is periodic (steady |dv| <= ``dv_tol`` m/s, position drift per wingbeat <=
    ``drift_tol`` m) and holds the start (steady position error <= ``position_tol`` m);
    ``out/best_model.zip`` is the qualifying one with the lowest steady J, the task's
    objective (the env reward is a proxy for it). If none qualified by the end of training,
    ``best_model.zip`` is the final policy and ``best_record["criteria_met"]`` is False, so a
    short run still has a best model and says what it is. A resumed run restores the best
    record from the log.
    """

    def __init__(self, env_id: str, env_kwargs: dict[str, Any] | None, out: Path, eval_freq: int, wingbeats: int,
                 dv_tol: float = 1e-3, drift_tol: float = 1e-4, position_tol: float = 0.02, seed: int = 0):
        super().__init__()
        self.env_id, self.env_kwargs = env_id, dict(env_kwargs or {})
        self.out, self.eval_freq, self.wingbeats, self.seed = Path(out), eval_freq, wingbeats, seed
        self.dv_tol, self.drift_tol, self.position_tol = dv_tol, drift_tol, position_tol
        self.log = self.out / "steady_evals.jsonl"
        self.best = float("inf")
        self.best_record: dict[str, Any] | None = None
        self.final_record: dict[str, Any] | None = None
        self.last_eval_steps = -1

    def _init_callback(self) -> None:
        from flapgym.rl.evaluation import make_eval_env

        self.env = make_eval_env(self.env_id, self.env_kwargs, self.wingbeats)
        for rec in read_log(self.log):  # a resumed run keeps the best found before
            if rec.get("best"):
                self.best_record = rec
                self.best = rec["J_mean"] if rec.get("criteria_met", True) else float("inf")

    def evaluate(self, final: bool = False) -> dict[str, Any]:
        """Evaluate the current policy now, log it and keep it if it is the best."""
        from flapgym.rl.evaluation import rollout, steady_figures

        s = steady_figures(rollout(self.model, self.env, seed=self.seed))
        periodic = bool(not s["terminated"] and s["dv_max"] <= self.dv_tol
                        and s["position_drift_per_wingbeat_max"] <= self.drift_tol)
        holds = bool(s["position_error_max"] <= self.position_tol)
        rec = {"timesteps": int(self.num_timesteps), "final": final, "periodic": periodic, "holds_start": holds,
               **s}
        rec["best"] = periodic and holds and s["J_mean"] < self.best
        rec["criteria_met"] = periodic and holds
        if rec["best"]:
            self.best = s["J_mean"]
        elif final and (self.best_record is None or not self.best_record.get("criteria_met", True)):
            rec["best"] = True  # nothing qualified: the final policy stands in, marked as such
        if rec["best"]:
            self.best_record = rec
            self.model.save(self.out / "best_model.zip")
        with open(self.log, "a") as fh:
            fh.write(json.dumps(rec) + "\n")
        self.last_eval_steps = int(self.num_timesteps)
        return rec

    def _on_step(self) -> bool:
        if self.n_calls % self.eval_freq == 0:
            self.evaluate()
        return True

    def _on_training_end(self) -> None:
        self.final_record = self.evaluate(final=True)


class ValidationCallback(BaseCallback):
    """Keep the policy with the highest mean return on a fixed set of validation episodes.

    SB3's ``EvalCallback`` flies new random episodes at every evaluation, so on a disturbed
    or commanded task its best model is the one that met the kindest gusts or commands:
    the spread of returns between draws exceeds what a small change of the policy is
    worth. Here every evaluation flies the same ``episodes`` resets (reset seeds
    :func:`flapgym.evaluation.robustness.trial_seeds` of ``seed``; the robustness
    protocol's seeds give other resets), one row each of the batched vector env, with the
    deterministic policy, so two evaluations differ only by the policy (common random
    numbers). The first evaluation is the policy training starts from (for residual
    actions with ARS's ``zero_policy``, the base controller itself), so the kept policy
    never scores below it on these episodes.

    Evaluations run at training start, every ``eval_freq`` calls and at training end. Each
    appends ``{"timesteps", "final", "seed", "mean_return", "returns", "lengths", "best"}`` to
    ``out/validation.jsonl`` (the per-episode returns let two evaluations be paired), and
    the best so far is ``out/best_by_validation/best_model.zip``, written atomically. A
    resumed run restores the best record from the log and skips the start evaluation; a log
    of other validation episodes (their number or seed) is refused.
    """

    def __init__(self, env_id: str, env_kwargs: dict[str, Any] | None, out: Path, eval_freq: int,
                 episodes: int = 32, seed: int = 7000):
        super().__init__()
        if int(episodes) < 1:
            raise ValueError(f"validation episodes must be >= 1, got {episodes}")
        self.env_id, self.env_kwargs = env_id, dict(env_kwargs or {})
        self.out, self.eval_freq, self.episodes, self.seed = Path(out), int(eval_freq), int(episodes), int(seed)
        self.log = self.out / "validation.jsonl"
        self.path = self.out / "best_by_validation" / "best_model.zip"
        self.best_record: dict[str, Any] | None = None
        self.records: list[dict[str, Any]] = []

    @property
    def best(self) -> float:
        """The best mean return so far (-inf before the first evaluation)."""
        return -float("inf") if self.best_record is None else self.best_record["mean_return"]

    def _init_callback(self) -> None:
        from flapgym.evaluation.robustness import trial_seeds
        from flapgym.rl.vec_env import make_sb3_vec_env

        self.rows = self.venv = make_sb3_vec_env(self.env_id, num_envs=self.episodes, seed=self.seed,
                                                 **self.env_kwargs)
        self.reset_seeds = trial_seeds(self.seed, self.episodes)
        for rec in read_log(self.log):  # a resumed run: the best of the same episodes found before
            if len(rec.get("returns", ())) != self.episodes or rec.get("seed", self.seed) != self.seed:
                raise ValueError(f"{self.log}: its evaluations flew other validation episodes "
                                 f"({len(rec.get('returns', ()))} of seed {rec.get('seed')}) than this run's "
                                 f"{self.episodes} of seed {self.seed}")
            self.records.append(rec)
            if rec["mean_return"] > self.best:
                self.best_record = rec

    def returns(self) -> tuple[np.ndarray, np.ndarray]:
        """The current policy's return and length on each validation episode."""
        import copy

        from stable_baselines3.common.vec_env import VecNormalize

        venv = self.venv
        vn = self.model.get_vec_normalize_env()
        if vn is not None:  # the policy sees observations normalised as in training
            if not isinstance(venv, VecNormalize):
                self.venv = venv = VecNormalize(self.rows, training=False, norm_obs=vn.norm_obs, norm_reward=False,
                                                clip_obs=vn.clip_obs, epsilon=vn.epsilon)
            venv.obs_rms = copy.deepcopy(vn.obs_rms)
        self.rows.seed_rows(self.reset_seeds)
        obs = venv.reset()
        n = self.episodes
        ret, length, active = np.zeros(n), np.zeros(n, dtype=np.int64), np.ones(n, dtype=bool)
        while active.any():
            action, _ = self.model.predict(obs, deterministic=True)
            obs, r, dones, _ = venv.step(action)
            ret[active] += r[active]
            length[active] += 1
            active &= ~dones
        return ret, length

    def evaluate(self, final: bool = False) -> dict[str, Any]:
        """Evaluate the current policy now, log it and keep it if it is the best."""
        ret, length = self.returns()
        rec = {"timesteps": int(self.num_timesteps), "final": final, "seed": self.seed,
               "mean_return": float(ret.mean()), "returns": ret.tolist(), "lengths": length.tolist()}
        rec["best"] = self.best_record is None or rec["mean_return"] > self.best  # the first always stands
        if rec["best"]:
            self.best_record = rec
            self.path.parent.mkdir(parents=True, exist_ok=True)
            _atomic_write(self.path, self.model.save)
        with open(self.log, "a") as fh:
            fh.write(json.dumps(rec) + "\n")
        self.records.append(rec)
        return rec

    def _on_training_start(self) -> None:
        if not self.records:
            self.evaluate()

    def _on_step(self) -> bool:
        if self.n_calls % self.eval_freq == 0:
            self.evaluate()
        return True

    def _on_training_end(self) -> None:
        self.evaluate(final=True)


def appending_logger(folder: Path, tensorboard: bool = False):
    """SB3's logger writing ``folder/progress.csv`` (and TensorBoard files with ``tensorboard``),
    appending to the file a previous run of the same folder left: a resumed run keeps every
    row logged before it, also after a ``kill -9`` (SB3's own CSV output truncates the file)."""
    from stable_baselines3.common.logger import Logger, make_output_format

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    formats = [AppendingCSVOutputFormat(str(folder / "progress.csv"))]
    if tensorboard:
        formats.append(make_output_format("tensorboard", str(folder)))
    return Logger(str(folder), formats)


class AppendingCSVOutputFormat(CSVOutputFormat):
    """SB3's CSV output opened on an existing file: its header's columns are kept and rows are
    added at the end (a half-written last row, left by a kill, is ended first); SB3's own
    truncates the file. New columns widen the header and the earlier rows, as SB3's do."""

    def __init__(self, filename: str):  # noqa: D107  (not the truncating base __init__)
        p = Path(filename)
        old = p.read_text() if p.exists() else ""
        self.file = open(p, "r+" if p.exists() else "w+")
        self.keys = [k for k in old.split("\n", 1)[0].split(",") if k] if old else []
        self.file.seek(0, os.SEEK_END)
        if old and not old.endswith("\n"):
            self.file.write("\n")
        self.separator = ","
        self.quotechar = '"'


def restore_eval_log(callback, path: Path, log=print) -> int:
    """Give SB3's ``EvalCallback`` the evaluations a previous run saved in ``path``
    (``evaluations.npz``), so that the file it rewrites at every evaluation keeps them and
    its best mean reward carries over. Returns the number of evaluations restored; an
    unreadable file is kept aside as ``evaluations.unreadable.npz`` (never overwritten)."""
    path = Path(path)
    if not path.exists():
        return 0
    try:
        with np.load(path) as z:
            ts, res, lens = z["timesteps"].tolist(), z["results"].tolist(), z["ep_lengths"].tolist()
            succ = z["successes"].tolist() if "successes" in z.files else []
    except Exception as e:  # noqa: BLE001  (a truncated npz raises several kinds)
        aside = path.with_name("evaluations.unreadable.npz")
        os.replace(path, aside)
        log(f"{path.name} is unreadable ({type(e).__name__}); kept as {aside.name}")
        return 0
    callback.evaluations_timesteps, callback.evaluations_results = ts, res
    callback.evaluations_length, callback.evaluations_successes = lens, succ
    if res:
        callback.best_mean_reward = float(max(np.mean(r) for r in res))
    return len(ts)
