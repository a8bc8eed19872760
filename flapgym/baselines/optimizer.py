"""Multistart optimiser for periodic gaits (the paper's MultiStart + fmincon, section 3).

Global phase: a scrambled Sobol design of ``n_design`` points in the normalised box is
screened (each point shot for its periodic velocity; ranked by the position residual per
wing length plus J over the design's median J); the best ``starts`` points become the
start points, in rank order (:mod:`flapgym.baselines.search`). Local phase: SLSQP from
every start (:mod:`flapgym.baselines.local`; by default on the full formulation with v0
as variables), in this process, worker processes or on Ray (:mod:`flapgym.baselines.backends`),
then a re-simulation at rel 1e-10 on the reference 1001-sample grid with the periodic
velocity re-shot there. Settings: :mod:`flapgym.baselines.settings`; the run's files
(``starts.jsonl``, ``best_gait.yaml``, ``result.json``): :mod:`flapgym.baselines.files`.
The best start is the feasible one (|dx|, |dv| <= 1e-5, all bounds and nonlinear
constraints) with the lowest verified J (ties: lowest start index).

Every start is independent of the others and of the worker it runs on, so the same
seed, design and ``starts`` give the same best gait for any worker count.
"""

from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from flapgym.baselines.backends import StartBars, run_starts
from flapgym.baselines.files import atomic_write, jsonable, prepare_out, read_starts, write_gait_yaml
from flapgym.baselines.search import design_starts, run_start
from flapgym.baselines.settings import (
    BACKENDS, FEAS_TOL, FORMULATIONS, OptimizerSettings, ProblemSpec, case_name, load_settings,
)
from flapgym.errors import FlapgymValueError
from flapgym.model.gait import Gait
from flapgym.model.insect import insect_names

__all__ = [
    "OptimizerSettings",
    "OptimizeResult",
    "optimize",
    "design_starts",
    "run_start",
    "case_name",
    "FEAS_TOL",
    "load_settings",
    "ProblemSpec",
    "BACKENDS",
    "FORMULATIONS",
]

_StartBars = StartBars  # the name the tests use


@dataclass(eq=False)
class OptimizeResult:
    """Outcome of :func:`optimize`, in the spirit of :class:`scipy.optimize.OptimizeResult`.

    ``status``: 0 all starts finished and a feasible gait was found; 1 the time budget
    ran out first (the best feasible gait so far is returned); 2 no start produced a
    feasible gait. ``message`` says which. ``gait`` is the best gait (v0 = its periodic
    velocity at rel 1e-10), ``J``, ``dx``, ``dv`` its verified objective and periodicity
    residuals (m, m/s), ``history`` one record per start (as in ``starts.jsonl``),
    including each start's SLSQP iterates.
    """

    status: int
    message: str
    gait: Gait | None
    J: float
    dx: list[float]
    dv: list[float]
    constraint_violation: float
    wall_s: float
    starts_done: int
    starts_failed: int
    n_evaluations: int
    best_start: int | None
    history: list[dict[str, Any]]
    settings: dict[str, Any]
    problem: dict[str, Any]
    #: the global phase: every design point with its J, position residual, merit (rank order)
    screening: list[dict[str, Any]] = field(default_factory=list)
    #: the free trim (body "free"): the start that came closest to a periodic orbit (its
    #: ``periodicity_residual``, dx, dR, dv, dW, ``turns``, ``active_bounds``, J); None otherwise
    closest: dict[str, Any] | None = None

    @property
    def success(self) -> bool:
        """A feasible gait was found (status 0, or 1 with the search cut short by the budget)."""
        return self.status in (0, 1) and self.gait is not None

    @property
    def x(self) -> np.ndarray | None:
        """The best gait's 18 parameters (as scipy's ``x``)."""
        return None if self.gait is None else self.gait.params()

    def to_dict(self, history: bool = False) -> dict[str, Any]:
        d = {
            "status": self.status, "message": self.message, "success": self.success,
            "J": self.J, "dx": self.dx, "dv": self.dv,
            "gait": None if self.gait is None else self.gait.to_dict(),
            "constraint_violation": self.constraint_violation, "wall_s": self.wall_s,
            "starts_done": self.starts_done, "starts_failed": self.starts_failed,
            "evaluations": self.n_evaluations, "best_start": self.best_start,
            "settings": self.settings, "problem": self.problem,
        }
        if self.closest is not None:
            d["closest"] = self.closest
        if history:
            d["history"] = self.history
        return d


def optimize(insect: str = "monarch", task: str = "hover", abdomen: bool = True,
             settings: OptimizerSettings | None = None, *, out: str | Path | None = None,
             resume: bool = False, progress: bool = False, options: Any = None,
             on_start: Callable[[dict[str, Any]], None] | None = None,
             speed: float | None = None, climb_angle: float = 0.0,
             extra_starts: Any = None, body: str | None = None) -> OptimizeResult:
    """Multistart search for the periodic gait of least J (paper section 3).

    ``out``: directory for ``config.json``, ``starts.jsonl`` (one line per finished start,
    appended as it finishes), ``best_gait.yaml`` and ``result.json``. ``resume``: skip
    the starts already in ``out/starts.jsonl`` (the settings that decide the starts
    must match). ``progress``: a tqdm bar over the starts. ``options``: model options
    (:class:`flapgym.sim.simulate.ModelOptions`; default the paper's model).
    ``on_start``: called in this process with each finished start's record.
    ``task="cruise"`` with ``speed`` (m/s) and ``climb_angle`` (degrees): the speed task,
    x(T) - x(0) = U_vec T (:mod:`flapgym.baselines.problem`). ``extra_starts``: gaits
    (or their normalised points u) solved first, before the design's starts, as starts
    ``0 .. len - 1`` (a sweep's warm start from a neighbouring optimum); they are part of
    the run's identity on resume. ``body="free"`` (or ``options.body``): the free-thorax trim
    (:mod:`flapgym.baselines.free_problem`; tasks hover and climb, formulation ``full``): the
    result's gait carries its orbit, and when no start reaches a periodic orbit the message and
    ``closest`` give the smallest periodicity residual reached and the bounds active there.
    """
    from flapgym.baselines.problem import SPEED_TASK, TASKS

    t_start = time.time()
    settings = settings or OptimizerSettings()
    if not isinstance(insect, str) or insect not in insect_names():
        raise FlapgymValueError(f"unknown insect {insect!r}: valid insects are {insect_names()}")
    if task not in TASKS and task != SPEED_TASK:
        raise FlapgymValueError(f"unknown task {task!r}: valid tasks are {sorted(TASKS) + [SPEED_TASK]}")
    if resume and out is None:
        raise FlapgymValueError("resume=True needs out (the directory of the run to resume)")
    if body is not None:
        import dataclasses

        from flapgym.sim.simulate import ModelOptions

        options = dataclasses.replace(options or ModelOptions(), body=body)  # checked by ModelOptions
    free = getattr(options, "body", "prescribed") == "free"
    if free and task not in TASKS:
        raise FlapgymValueError(f"body 'free' optimises the tasks {sorted(TASKS)} (a fixed displacement per "
                                f"wingbeat), not {task!r}")
    if free and settings.formulation != "full":
        raise FlapgymValueError("body 'free' uses the full formulation (v0 and the thorax state as variables), "
                                f"not formulation {settings.formulation!r}")
    if task == SPEED_TASK:
        spec = ProblemSpec(insect, task, bool(abdomen), settings.n_samples, options, float(speed) if speed is not None
                           else None, float(climb_angle))
    else:
        spec = ProblemSpec(insect, task, bool(abdomen), settings.n_samples, options)
    prob = spec.build()
    case = case_name(insect, task, abdomen, spec.speed, spec.climb_angle, spec.body)
    problem_info = prob.describe()
    problem_info["case"] = case
    extra_u = _extra_points(prob, extra_starts)
    outdir = prepare_out(out) if out is not None else None
    config = {"problem": problem_info, "settings": settings.to_dict()}
    if extra_u:
        config["extra_starts"] = [u.tolist() for u in extra_u]
    done: dict[int, dict[str, Any]] = {}
    if outdir is not None:
        cfg_path = outdir / "config.json"
        sp = outdir / "starts.jsonl"
        if resume and cfg_path.exists():
            from flapgym._files import load_mapping_file

            old = load_mapping_file(cfg_path, "optimize run config")
            if not isinstance(old, dict):
                raise FlapgymValueError(f"resume: {cfg_path} is not an optimize run config (a JSON object)")
            same_case = old.get("problem", {}).get("case") == case
            same_set = all(old.get("settings", {}).get(k) == v for k, v in settings.identity().items())
            same_case = same_case and old.get("problem", {}).get("options") == problem_info["options"]
            same_case = same_case and old.get("extra_starts") == config.get("extra_starts")
            if not (same_case and same_set):
                raise FlapgymValueError(
                    f"resume: {cfg_path} is a different run ({old.get('problem', {}).get('case')}, "
                    f"{ {k: old.get('settings', {}).get(k) for k in settings.identity()} }); "
                    f"this one is {case}, {settings.identity()}"
                )
            # a start the budget cut short is redone (its new line supersedes the old one)
            done = {k: r for k, r in read_starts(sp).items() if r.get("status") != "timeout"}
        elif resume and any(p.name != ".flapgym.lock" for p in outdir.iterdir()):
            raise FlapgymValueError(f"resume: {str(outdir)!r} is not an optimize run (no config.json) and is not "
                                    f"empty; give the --out of the run to resume, or leave out --resume")
        elif not resume and sp.exists() and sp.stat().st_size > 0:
            raise FlapgymValueError(f"{sp} already holds finished starts: resume=True continues that run, or choose another out directory")
        atomic_write(cfg_path, json.dumps(config, indent=2))

    deadline = None if settings.budget_s is None else t_start + float(settings.budget_s)
    # global phase
    starts_u, screening, n_screen = design_starts(prob, settings)
    starts_u = starts_u[: settings.starts]
    if extra_u:
        starts_u = np.vstack([np.array(extra_u), starts_u])
    todo = [k for k in range(len(starts_u)) if k not in done]
    records: dict[int, dict[str, Any]] = {k: v for k, v in done.items() if k < len(starts_u)}

    bar = None
    start_bars = None
    if progress:
        from tqdm.auto import tqdm

        tty = sys.stderr.isatty()
        bar = tqdm(total=len(starts_u), initial=len(records), desc=case, unit="start",
                   disable=not tty, file=sys.stderr, position=0)
        if tty and settings.backend != "ray":
            start_bars = StartBars(settings.maxiter)

    best_holder: dict[str, Any] = {}

    def best_of(recs: dict[int, dict[str, Any]]) -> dict[str, Any] | None:
        feas = [r for r in recs.values() if r.get("feasible")]
        return min(feas, key=lambda r: (r["J"], r["start"])) if feas else None

    def finished(rec: dict[str, Any]) -> None:
        if start_bars is not None:
            start_bars.done(rec["start"])
        if rec.get("status") == "skipped":  # not begun: a resumed run will do it
            return
        records[rec["start"]] = rec
        if outdir is not None:
            with open(outdir / "starts.jsonl", "a") as fh:
                fh.write(json.dumps(jsonable(rec)) + "\n")
                fh.flush()
                os.fsync(fh.fileno())
            b = best_of(records)
            if b is not None and best_holder.get("start") != b["start"]:
                best_holder["start"] = b["start"]
                write_gait_yaml(outdir / "best_gait.yaml", _gait_from_record(b, case, settings), insect)
        if bar is not None:
            b = best_of(records)
            bar.set_postfix_str(f"best J={b['J']:.6g}" if b else "no feasible gait yet")
            bar.update(1)
        if on_start is not None:
            on_start(rec)

    timed_out = False
    try:
        if todo:
            timed_out = run_starts(spec, [(k, starts_u[k]) for k in todo], settings, deadline, finished,
                                   start_bars, run_start)
    finally:
        if start_bars is not None:
            start_bars.close()
        if bar is not None:
            bar.close()

    wall = time.time() - t_start
    best = best_of(records)
    hist = [records[k] for k in sorted(records)]
    n_eval = n_screen + sum(int(r.get("n_sim", 0)) for r in hist)
    n_fail = sum(1 for r in hist if r.get("status") == "failed")
    timed_out = timed_out or any(r.get("status") == "timeout" for r in hist)
    closest = _closest(hist) if free else None
    if best is None:
        status, msg = 2, (f"no feasible gait in {len(hist)} finished start(s) ({n_fail} failed)"
                          + ("; the time budget ran out" if timed_out else ""))
        if closest is not None:
            msg += (f"; no periodic free orbit found inside the paper's bounds: the smallest periodicity residual "
                    f"reached is {closest['periodicity_residual']:.3g} (start {closest['start']}, "
                    + ("no bound active" if not closest["active_bounds"] else
                       "active: " + ", ".join(closest["active_bounds"])) + ")")
    elif timed_out or len(hist) < len(starts_u):
        n_cut = sum(1 for r in hist if r.get("status") == "timeout")
        if len(hist) < len(starts_u):
            what = f"{len(hist)} of {len(starts_u)} starts finished, {len(starts_u) - len(hist)} not begun"
        else:
            what = f"all {len(hist)} starts ran, {n_cut} of them stopped early at their best feasible iterate"
        status, msg = 1, (f"time budget exhausted ({what}); the search is incomplete, its best feasible "
                          f"J = {best['J']:.6g} (start {best['start']})")
    else:
        status, msg = 0, f"{len(hist)} starts finished; best feasible J = {best['J']:.6g} (start {best['start']})"
    gait = _gait_from_record(best, case, settings) if best else None
    res = OptimizeResult(
        status=status, message=msg, gait=gait,
        J=float(best["J"]) if best else float("nan"),
        dx=best["dx"] if best else [], dv=best["dv"] if best else [],
        constraint_violation=float(best["constraint_violation"]) if best else float("nan"),
        wall_s=wall, starts_done=len(hist), starts_failed=n_fail, n_evaluations=int(n_eval),
        best_start=best["start"] if best else None, history=hist,
        settings=settings.to_dict() | {"workers": settings.resolved_workers()}, problem=problem_info,
    )
    res.screening = screening
    res.closest = closest
    if outdir is not None:
        atomic_write(outdir / "result.json", json.dumps(jsonable(res.to_dict()), indent=2))
    return res


def _closest(hist: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The free trim's start with the smallest verified periodicity residual (None if none was verified)."""
    recs = [r for r in hist if r.get("periodicity_residual") is not None]
    if not recs:
        return None
    r = min(recs, key=lambda r: (r["periodicity_residual"], r["start"]))
    return {k: r.get(k) for k in ("start", "periodicity_residual", "dx", "dR", "dv", "dW", "turns", "J",
                                  "active_bounds", "state", "violations", "feasible")}


def _extra_points(prob, extra: Any) -> list[np.ndarray]:
    """Normalised points u of ``extra_starts`` (gaits, mappings or u vectors), clipped to the box."""
    if extra is None:
        return []
    pts = []
    for e in extra:
        if isinstance(e, Gait):
            u = prob.u_of(e)
        elif isinstance(e, dict):
            u = prob.u_of(Gait.from_dict(e, source="extra start"))
        else:
            u = np.asarray(e, dtype=float)
        if u.shape != (prob.n,) or not np.all(np.isfinite(u)):
            raise FlapgymValueError(f"extra_starts: each start must be a gait or {prob.n} finite numbers in [0, 1]")
        pts.append(np.clip(u, 0.0, 1.0))
    return pts


def _gait_from_record(rec: dict[str, Any], case: str, settings: OptimizerSettings) -> Gait:
    d = dict(rec["gait"])
    d["name"] = f"{case}-optimized"
    d["notes"] = (f"flapgym optimize: {case}, seed {settings.seed}, start {rec['start']}; "
                  f"J = {rec['J']:.6g} re-simulated at rel 1e-10 on 1001 samples")
    if d.get("orbit") is not None:
        d["notes"] += ("; free thorax: the thorax law (theta_B*) is unused, the wingbeat starts on the orbit "
                       "(R0, omega0, v0) and returns to it")
    return Gait.from_dict(d, source="optimizer result")
