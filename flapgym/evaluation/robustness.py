"""The robustness protocol: N disturbed episodes of a controller on the batched vector env.

A controller is anything with Stable-Baselines3's ``predict(obs, state, episode_start,
deterministic) -> (action, state)``: a loaded SB3 model, :class:`OpenLoopController`
(the nominal gait every wingbeat), or the LQR (:mod:`flapgym.baselines.lqr`).
:func:`evaluate` flies ``trials`` episodes of a disturbed env (the gust task by
default, ``flapgym/MonarchHoverGust-v0``), ``num_envs`` at a time; trial i is reset with
its own seed drawn from ``SeedSequence([seed, i])``, so trials do not overlap between
seeds and do not depend on the batch size.

Per trial, at every wingbeat boundary k: the position error e_k (m, distance to the
target path) and |dv_k| = |xdot(T) - xdot(0)| of wingbeat k (m/s). With L the boundary of
the last kick, the trial **settles** at the first boundary k > L from which
|e_j| <= ``position_tol`` (1 cm) and |dv_j| <= ``dv_tol`` (1e-3 m/s) hold for every
j >= k to the end of the episode, and **succeeds** when it stays in the flight envelope
(no termination) and settles within ``settle_within`` (30) wingbeats of L.

Reported (:class:`RobustnessResult`, JSON keys): ``trials``, ``success_rate``,
``success_ci`` (95 % Wilson interval), ``settle_wingbeats_median`` and ``settle_s_median``
(over the successful trials; seconds are the flown wingbeat periods summed),
``position_error_rms`` and ``position_error_mean`` (m, over every wingbeat of every
trial, up to termination), ``J_ratio`` (mean J per wingbeat over the trials / the
nominal gait's J, undisturbed), ``kick_magnitudes`` (m/s, the kicks of each trial), and
95 % bootstrap intervals (``*_ci``, 2000 resamples of the trials) for the RMS, the mean,
the settle medians and J_ratio.

On a free-thorax env (``flapgym/MonarchFreeHover-v0``, ``flapgym/MonarchFreeHoverGust-v0``,
``flapgym/MonarchFreeHoverHard-v0``) the record adds, at every boundary, the attitude error (rad,
the rotation angle of R0^T R from the trim's attitude R0) and the angular-velocity error
|W - omega0| (rad/s, thorax frame, against the trim's omega0 at the boundary), and:

- **success** also asks the attitude error to stay within ``attitude_tol_deg`` (5 deg) at every
  boundary from the settle boundary on (before it, during the recovery, it may be larger);
- the **angular-velocity settle** ``rate_settle_wingbeats``: the wingbeats after the last kick
  until |W - omega0| stays at or below ``rate_tol`` (0.1 rad/s, 1.4 % of the trim's 7 rad/s pitch
  rate at the boundary, a tenth of the default angular kicks' largest) to the end of the episode,
  the rule of the position settle on the rate alone;
- summary keys ``attitude_error_rms_deg`` (over every recorded boundary), ``rate_settle_wingbeats_median``
  (over the successful trials whose rate settles) and ``rate_settled`` (trials whose rate settles),
  with 95 % bootstrap intervals; ``J_ratio`` is over the trim's J flown from its orbit, and
  ``"lqr"`` is the free-thorax LQR (:data:`flapgym.baselines.lqr.FREE_ENV_INPUTS`) and ``"mpc"``
  the two-wingbeat MPC expert (:mod:`flapgym.baselines.mpc`, free hover envs only).

The criterion's own numbers are under ``criterion`` (``attitude_tol_deg`` and
``rate_tol_rad_per_s`` apply on free-thorax envs only).
"""

from __future__ import annotations

import json
import math
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError

__all__ = ["OpenLoopController", "SuccessCriterion", "RobustnessResult", "evaluate", "load_controller",
           "wilson_interval", "plot_results", "DEFAULT_ENV", "trial_seeds", "first_episode_returns"]

DEFAULT_ENV = "flapgym/MonarchHoverGust-v0"
_BOOT = 2000


@dataclass(frozen=True)
class SuccessCriterion:
    """Settling band and deadline: ``position_tol`` (m), ``dv_tol`` (m/s per wingbeat),
    ``settle_within`` (wingbeats after the last kick); on free-thorax envs also
    ``attitude_tol_deg`` (deg, the attitude error's band from the settle boundary on) and
    ``rate_tol`` (rad/s, the band of |W - omega0| the angular-velocity settle is measured in)."""

    position_tol: float = 0.01
    dv_tol: float = 1e-3
    settle_within: int = 30
    attitude_tol_deg: float = 5.0
    rate_tol: float = 0.1

    def __post_init__(self) -> None:
        for k, hi, unit in (("position_tol", None, "m"), ("dv_tol", None, "m/s"), ("attitude_tol_deg", 180.0, "deg"),
                            ("rate_tol", None, "rad/s")):
            v = getattr(self, k)
            ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool) and math.isfinite(v)
            if not ok or v <= 0 or (hi is not None and v > hi):
                rng = f"in (0, {hi:g}]" if hi is not None else "> 0"
                raise FlapgymValueError(f"{k} must be a finite number {rng} ({unit}), got {v!r}")
        w = self.settle_within
        if isinstance(w, bool) or not isinstance(w, (int, np.integer)) or w < 1:
            raise FlapgymValueError(f"settle_within must be an integer >= 1 (wingbeats), got {w!r}")


def wilson_interval(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate k / n."""
    if n <= 0:
        return (float("nan"), float("nan"))
    p = k / n
    den = 1.0 + z * z / n
    c = (p + z * z / (2 * n)) / den
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, c - h), min(1.0, c + h))


def _engine(env: Any) -> Any:
    eng = getattr(env, "engine", None) or getattr(getattr(env, "unwrapped", None), "engine", None)
    if eng is None:
        raise FlapgymValueError("the robustness protocol needs a flapgym flight env")
    return eng


class OpenLoopController:
    """The nominal gait flown every wingbeat (action 0 on the gust task; the reference gait's
    action on the plain flight envs)."""

    def __init__(self, env: Any):
        eng = _engine(env)
        self.action = np.asarray(eng.map.to_action(eng.ref_gait), dtype=np.float32)

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        o = np.asarray(obs)
        if o.ndim == 1:
            return self.action.copy(), state
        return np.tile(self.action, (o.shape[0], 1)), state


def _sb3_class(path: Path):
    """The SB3 algorithm class a saved model zip was made with (from its ``data`` entry)."""
    import stable_baselines3 as sb3

    try:
        with zipfile.ZipFile(path) as z:
            data = json.loads(z.read("data"))
    except (OSError, KeyError, zipfile.BadZipFile, json.JSONDecodeError) as e:
        raise FlapgymValueError(f"controller {path}: not a Stable-Baselines3 model zip ({e})") from None
    text = json.dumps(data.get("policy_class", ""))
    for name in ("TQC", "CrossQ", "ARS"):  # sb3-contrib's (checked first: their policies' module names)
        if f"sb3_contrib.{name.lower()}" in text:
            import sb3_contrib

            return getattr(sb3_contrib, name)
    for name in ("SAC", "TD3", "DDPG", "PPO", "A2C"):
        if f"stable_baselines3.{name.lower()}" in text or f"{name.lower()}.policies" in text:
            return getattr(sb3, name)
    raise FlapgymValueError(f"controller {path}: cannot tell the SB3 algorithm from the zip "
                            "(SAC, TD3, DDPG, PPO, A2C; TQC, CrossQ, ARS of sb3-contrib)")


def load_controller(spec: Any, env: Any) -> tuple[str, Any]:
    """(name, controller) for ``"open-loop"``, ``"lqr"``, ``"mpc"`` (the free hover envs only:
    :class:`flapgym.baselines.mpc.MPCController` on the free-thorax LQR), a path to an SB3 model
    zip, or an object with ``predict``."""
    if hasattr(spec, "predict"):
        return type(spec).__name__, spec
    s = str(spec)
    if s == "open-loop":
        return s, OpenLoopController(env)
    if s == "lqr":
        from flapgym.envs.residual import lqr_controller

        return s, lqr_controller(_engine(env))
    if s == "mpc":
        from flapgym.baselines.mpc import MPCController

        return s, MPCController(env)
    p = Path(s)
    if p.suffix == ".zip" and p.is_file():
        cls = _sb3_class(p)
        model = cls.load(str(p), device="cpu")
        eng = _engine(env)
        want = (eng.obs_dim,)
        if tuple(model.observation_space.shape) != want or tuple(model.action_space.shape) != (eng.action_dim,):
            raise FlapgymValueError(
                f"controller {p}: the model's spaces (obs {tuple(model.observation_space.shape)}, action "
                f"{tuple(model.action_space.shape)}) do not match the env's (obs {want}, action ({eng.action_dim},))")
        name = f"{p.parent.name}/{p.name}"  # the run folder names it: best_model.zip of which run
        from flapgym.envs.residual import ResidualPolicy, residual_base, run_residual

        trained, flown = run_residual(p), eng.task.options.residual
        if trained is not None and flown is None:  # trained as a correction: fly base + it
            return name, ResidualPolicy(model, residual_base(eng, trained), trained)
        if flown is not None and trained != flown:
            raise FlapgymValueError(f"controller {p}: trained with residual={trained!r} (its run's config.yml), "
                                    f"flown on an env with residual={flown!r}; fly it on the plain env")
        return name, model
    raise FlapgymValueError(f"controller must be 'open-loop', 'lqr', 'mpc' or a path to an SB3 model .zip, got {s!r}")


@dataclass(frozen=True, eq=False)
class RobustnessResult:
    """Per-trial records and the protocol's summary (:meth:`summary`)."""

    env_id: str
    controller: str
    seed: int
    criterion: SuccessCriterion
    success: np.ndarray          # (N,) bool
    terminated: np.ndarray       # (N,) bool
    settle_wingbeats: np.ndarray  # (N,) float, NaN if never settled
    settle_s: np.ndarray         # (N,) float
    position_error: np.ndarray   # (N, K) m, NaN after termination
    dv: np.ndarray               # (N, K) m/s
    J: np.ndarray                # (N, K)
    last_kick: np.ndarray        # (N,) int
    kicks: list                  # per trial: kick speeds (m/s)
    J_nominal: float
    env_kwargs: dict = field(default_factory=dict)
    seeds: list = field(default_factory=list)  # the protocol seeds pooled here
    attitude_error: np.ndarray | None = None  # (N, K) rad, free-thorax envs only
    rate_error: np.ndarray | None = None  # (N, K) rad/s, |W - omega0|, free-thorax envs only
    rate_settle_wingbeats: np.ndarray | None = None  # (N,) float, NaN if never settled; free-thorax envs only

    @property
    def trials(self) -> int:
        return int(self.success.size)

    @classmethod
    def concat(cls, parts: Sequence["RobustnessResult"]) -> "RobustnessResult":
        """Pool results of one controller over several seeds (``seed`` becomes the first)."""
        p0 = parts[0]
        if any(p.controller != p0.controller or p.env_id != p0.env_id for p in parts):
            raise FlapgymValueError("only results of one controller on one env can be pooled")
        keys = ("success", "terminated", "settle_wingbeats", "settle_s", "position_error", "dv", "J", "last_kick")
        for k in _FREE_KEYS:
            if all(getattr(p, k) is not None for p in parts):
                keys += (k,)
        cat = {k: np.concatenate([getattr(p, k) for p in parts]) for k in keys}
        return cls(env_id=p0.env_id, controller=p0.controller, seed=p0.seed, criterion=p0.criterion,
                   kicks=[k for p in parts for k in p.kicks], J_nominal=p0.J_nominal, env_kwargs=p0.env_kwargs,
                   seeds=[s for p in parts for s in p.seeds], **cat)

    def _stats(self, idx: np.ndarray) -> dict[str, float]:
        e = self.position_error[idx]
        ok = np.isfinite(e)
        s = self.success[idx]
        sw = self.settle_wingbeats[idx][s]
        ss = self.settle_s[idx][s]
        return {
            "success_rate": float(s.mean()) if s.size else float("nan"),
            "position_error_rms": float(np.sqrt(np.mean(e[ok] ** 2))) if ok.any() else float("nan"),
            "position_error_mean": float(np.mean(e[ok])) if ok.any() else float("nan"),
            "settle_wingbeats_median": float(np.median(sw)) if sw.size else float("nan"),
            "settle_s_median": float(np.median(ss)) if ss.size else float("nan"),
            "J_ratio": float(np.nanmean(self.J[idx]) / self.J_nominal),
            **({} if self.attitude_error is None else {"attitude_error_rms_deg": _rms_deg(self.attitude_error[idx])}),
            **({} if self.rate_settle_wingbeats is None else
               {"rate_settle_wingbeats_median": _median_finite(self.rate_settle_wingbeats[idx][s])}),
        }

    def summary(self, bootstrap: int = _BOOT) -> dict[str, Any]:
        n = self.trials
        all_idx = np.arange(n)
        out: dict[str, Any] = {"env": self.env_id, "controller": self.controller, "seed": self.seed,
                               "seeds": list(self.seeds), "trials": n}
        st = self._stats(all_idx)
        k = int(self.success.sum())
        out["success_rate"] = st["success_rate"]
        out["success_ci"] = list(wilson_interval(k, n))
        keys = ("settle_wingbeats_median", "settle_s_median", "position_error_rms", "position_error_mean", "J_ratio")
        if self.attitude_error is not None:
            keys += ("attitude_error_rms_deg",)
        if self.rate_settle_wingbeats is not None:
            keys += ("rate_settle_wingbeats_median",)
            out["rate_settled"] = int(np.isfinite(self.rate_settle_wingbeats).sum())
        for key in keys:
            out[key] = st[key]
        rng = np.random.default_rng(self.seed)
        boots = [self._stats(rng.integers(0, n, n)) for _ in range(bootstrap)] if n > 1 and bootstrap else []
        for key in ("position_error_rms", "position_error_mean", "settle_wingbeats_median", "settle_s_median",
                    "J_ratio") + keys[5:]:
            vals = np.array([b[key] for b in boots])
            vals = vals[np.isfinite(vals)]
            out[key + "_ci"] = [float(np.percentile(vals, 2.5)), float(np.percentile(vals, 97.5))] if vals.size else [float("nan")] * 2
        out["terminated"] = int(self.terminated.sum())
        out["kick_magnitudes"] = [list(map(float, k)) for k in self.kicks]
        c = self.criterion
        out["criterion"] = {"position_tol_m": c.position_tol, "dv_tol_m_per_s": c.dv_tol,
                            "settle_within_wingbeats": c.settle_within, "attitude_tol_deg": c.attitude_tol_deg,
                            "rate_tol_rad_per_s": c.rate_tol}
        out["J_nominal"] = self.J_nominal
        out["env_kwargs"] = self.env_kwargs
        return out


#: the free-thorax records :meth:`RobustnessResult.concat` pools when every part has them
_FREE_KEYS = ("attitude_error", "rate_error", "rate_settle_wingbeats")


def _median_finite(a: np.ndarray) -> float:
    a = a[np.isfinite(a)]
    return float(np.median(a)) if a.size else float("nan")


def _rms_deg(a: np.ndarray) -> float:
    ok = np.isfinite(a)
    return float(np.degrees(np.sqrt(np.mean(a[ok] ** 2)))) if ok.any() else float("nan")


def _trial_seeds(seed: int, n: int) -> list[int]:
    return [int(np.random.SeedSequence([int(seed), i]).generate_state(1)[0]) for i in range(n)]


#: the reset seeds of a protocol seed's ``n`` trials: trial i gets ``SeedSequence([seed, i])``'s first word
trial_seeds = _trial_seeds


def first_episode_returns(venv: Any, act: Any, seeds: list[int]) -> np.ndarray:
    """Each row's summed reward over its first episode: the rows of the Gymnasium vector env
    ``venv`` reset with ``seeds`` (one each), then every wingbeat flies ``act(obs, first)``
    (``first``: whether this is the episode's first action) until every row has ended once; a
    row that ends keeps stepping (autoreset), uncounted."""
    obs, _ = venv.reset(seed=list(seeds))
    n = len(seeds)
    ret, alive, first = np.zeros(n), np.ones(n, bool), True
    while alive.any():
        obs, r, te, tr, _ = venv.step(act(obs, first))
        first = False
        ret[alive] += r[alive]
        alive &= ~(te | tr)
    return ret


def _settle_boundary(good: np.ndarray, last: int) -> int | None:
    """The first boundary k > ``last`` from which ``good`` (boundaries 1..K) holds to the end, or None."""
    # bad boundaries after the kick: the settle boundary is one past the last of them
    bad = np.flatnonzero(~good[last:])  # index j <-> boundary last + 1 + j
    k = last + 1 if bad.size == 0 else last + 2 + int(bad[-1])
    return None if k > good.size else k


def _settle(e: np.ndarray, dv: np.ndarray, T: np.ndarray, last: int, crit: SuccessCriterion):
    """(settle wingbeats after the last kick or NaN, seconds) for one trial's boundaries 1..K."""
    k = _settle_boundary((e <= crit.position_tol) & (dv <= crit.dv_tol), last)
    if k is None:
        return float("nan"), float("nan")
    return float(k - last), float(np.sum(T[last:k]))


def _trial(e: np.ndarray, dv: np.ndarray, T: np.ndarray, last: int, crit: SuccessCriterion,
           attitude: np.ndarray | None = None, rate: np.ndarray | None = None) -> tuple[float, float, bool, float]:
    """One trial that stayed in the envelope, boundaries 1..K: (settle wingbeats or NaN, settle
    seconds, success, angular-velocity settle wingbeats or NaN). ``attitude`` (rad) and ``rate``
    (|W - omega0|, rad/s): a free-thorax trial's (the module docstring's rules)."""
    sw, ss = _settle(e, dv, T, last, crit)
    ok = math.isfinite(sw) and sw <= crit.settle_within
    if ok and attitude is not None:  # from the settle boundary last + sw (index last + sw - 1) on
        ok = bool(np.all(attitude[last + int(sw) - 1:] <= math.radians(crit.attitude_tol_deg)))
    rs = float("nan")
    if rate is not None:
        k = _settle_boundary(rate <= crit.rate_tol, last)
        rs = float("nan") if k is None else float(k - last)
    return sw, ss, ok, rs


def evaluate(controller: Any = "open-loop", env_id: str = DEFAULT_ENV, trials: int = 64, seed: int = 0, *,
             num_envs: int = 64, steps: int | None = None, criterion: SuccessCriterion = SuccessCriterion(),
             env_kwargs: dict[str, Any] | None = None) -> RobustnessResult:
    """Fly ``trials`` disturbed episodes of ``controller`` on ``env_id`` (see the module docstring)."""
    import gymnasium as gym

    import flapgym.envs  # noqa: F401  (registers the ids)

    if isinstance(trials, bool) or not isinstance(trials, (int, np.integer)) or trials < 1:
        raise FlapgymValueError(f"trials must be an integer >= 1, got {trials!r}")
    if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
        raise FlapgymValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
    if env_id not in gym.registry:
        raise FlapgymValueError(f"unknown env id {env_id!r}; flapgym ids: "
                                f"{sorted(i for i in gym.registry if i.startswith('flapgym/'))}")
    kw = dict(env_kwargs or {})
    spec = gym.registry[env_id]
    K = int(steps or spec.max_episode_steps or 100)
    seeds = _trial_seeds(seed, trials)
    b = min(int(num_envs), trials)
    venv = gym.make_vec(env_id, num_envs=b, **kw)
    try:
        eng = _engine(venv)
        from flapgym.envs.task import FlightTask

        if not isinstance(eng.task, FlightTask):
            raise FlapgymValueError(f"{env_id} is not a flight env (the protocol flies episodes of many wingbeats)")
        name, ctrl = load_controller(controller, venv)
        from flapgym.sim import Simulator

        g = eng.ref_gait
        free = eng.options.body == "free"
        if free:  # the trim's J from its orbit (the free hover's energy unit)
            J_nom = eng.task.J_trim(eng)
        else:
            J_nom = float(Simulator(eng.insect, eng.options, n_samples=eng.n_samples).run(g.kin(), [0, 0, 0, *g.v0]).J[0])
        E = np.full((trials, K), np.nan)
        DV = np.full((trials, K), np.nan)
        JJ = np.full((trials, K), np.nan)
        TT = np.full((trials, K), np.nan)
        AA = np.full((trials, K), np.nan) if free else None
        WW = np.full((trials, K), np.nan) if free else None
        W0 = np.asarray(eng.task.W0, dtype=float) if free else None
        term = np.zeros(trials, bool)
        last = np.zeros(trials, dtype=np.int64)
        kicks: list[list[float]] = [[] for _ in range(trials)]
        for start in range(0, trials, b):
            rows = np.arange(start, min(start + b, trials))
            m = rows.size
            s = seeds[start:start + m] + [seeds[start]] * (b - m)  # pad a last partial batch
            obs, _ = venv.reset(seed=s)
            alive = np.ones(b, bool)
            state = None
            starts = np.ones(b, bool)
            for k in range(K):
                a, state = ctrl.predict(obs, state=state, episode_start=starts, deterministic=True)
                starts = np.zeros(b, bool)
                obs, _, te, tr, info = venv.step(a)
                live = alive[:m]
                r = rows[live]
                E[r, k] = np.linalg.norm(info["position_error"][:m][live], axis=1)
                DV[r, k] = np.linalg.norm(info["dv"][:m][live], axis=1)
                JJ[r, k] = info["J"][:m][live]
                TT[r, k] = 1.0 / info["gait_params"][:m][live, 0]
                if free:
                    AA[r, k] = info["attitude_error"][:m][live]
                    WW[r, k] = np.linalg.norm(info["omega"][:m][live] - W0, axis=1)
                if "kick" in info:  # the gust task; other flight envs have no kicks (last kick: the start)
                    kick = np.linalg.norm(info["kick"][:m], axis=1)
                    for j in np.flatnonzero(live & (kick > 0)):
                        kicks[rows[j]].append(float(kick[j]))
                    last[rows] = np.where(live, info["last_kick_wingbeat"][:m], last[rows])
                newly = alive & (te | tr)
                term[rows] |= (te[:m] & alive[:m])
                alive &= ~newly
                if not alive[:m].any():
                    break
    finally:
        venv.close()
    sw = np.full(trials, np.nan)
    ss = np.full(trials, np.nan)
    rs = np.full(trials, np.nan) if free else None
    success = np.zeros(trials, bool)
    for i in range(trials):
        if not term[i]:
            sw[i], ss[i], success[i], r_i = _trial(E[i], DV[i], TT[i], int(last[i]), criterion,
                                                   AA[i] if free else None, WW[i] if free else None)
            if free:
                rs[i] = r_i
    return RobustnessResult(env_id=env_id, controller=name, seed=int(seed), criterion=criterion, success=success,
                            terminated=term, settle_wingbeats=sw, settle_s=ss, position_error=E, dv=DV, J=JJ,
                            last_kick=last, kicks=kicks, J_nominal=J_nom, env_kwargs=kw, seeds=[int(seed)],
                            attitude_error=AA, rate_error=WW, rate_settle_wingbeats=rs)


def plot_results(results: Sequence[RobustnessResult], out_dir: str | Path, n_bins: int = 6) -> Path:
    """Success rate against the trial's largest kick, and recovery after the last kick
    (median |e| and |dv| with 10-90 % bands), one line per controller. Returns the path."""
    from flapgym.plotting import require_matplotlib, save_figure

    plt = require_matplotlib()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    allk = np.concatenate([[max(k) if k else 0.0 for k in r.kicks] for r in results])
    edges = np.linspace(allk.min(), allk.max() + 1e-12, n_bins + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    for r in results:
        kmax = np.array([max(k) if k else 0.0 for k in r.kicks])
        rate, lo, hi = [], [], []
        for a, b in zip(edges[:-1], edges[1:]):
            sel = (kmax >= a) & (kmax < b)
            n, k = int(sel.sum()), int(r.success[sel].sum())
            ci = wilson_interval(k, n)
            rate.append(k / n if n else np.nan)
            lo.append(ci[0])
            hi.append(ci[1])
        line, = ax[0].plot(mid, rate, "o-", label=f"{r.controller} ({r.success.mean():.0%})")
        ax[0].fill_between(mid, lo, hi, color=line.get_color(), alpha=0.15)
        H = 45
        e = np.full((r.trials, H), np.nan)
        dv = np.full((r.trials, H), np.nan)
        for i in range(r.trials):
            L = int(r.last_kick[i])
            seg_e, seg_v = r.position_error[i, L:L + H], r.dv[i, L:L + H]
            e[i, :seg_e.size], dv[i, :seg_v.size] = seg_e, seg_v
        x = np.arange(1, H + 1)
        for a_, data, scale in ((ax[1], e, 100.0), (ax[2], dv, 1.0)):
            with np.errstate(all="ignore"):
                med = np.nanmedian(data, axis=0) * scale
                p10, p90 = np.nanpercentile(data, 10, axis=0) * scale, np.nanpercentile(data, 90, axis=0) * scale
            a_.plot(x, med, color=line.get_color(), label=r.controller)
            a_.fill_between(x, p10, p90, color=line.get_color(), alpha=0.15)
    c = results[0].criterion
    ax[0].set_xlabel("largest kick of the trial (m/s)")
    ax[0].set_ylabel("success rate (95% Wilson band)")
    ax[0].set_ylim(-0.03, 1.03)
    ax[0].legend(fontsize=8)
    ax[1].axhline(c.position_tol * 100, color="k", lw=0.7, ls="--")
    ax[1].set_xlabel("wingbeats after the last kick")
    ax[1].set_ylabel("position error |e| (cm), median, 10-90%")
    ax[1].set_yscale("log")
    ax[2].axhline(c.dv_tol, color="k", lw=0.7, ls="--")
    ax[2].axvline(c.settle_within, color="k", lw=0.7, ls=":")
    ax[1].axvline(c.settle_within, color="k", lw=0.7, ls=":")
    ax[2].set_xlabel("wingbeats after the last kick")
    ax[2].set_ylabel("|dv| per wingbeat (m/s), median, 10-90%")
    ax[2].set_yscale("log")
    ax[2].legend(fontsize=8)
    fig.suptitle(f"{results[0].env_id}: {results[0].trials} disturbed trials per controller")
    return save_figure(fig, out / "robustness.png")
