"""Multistart optimiser for periodic gaits (the paper's MultiStart + fmincon, section 3).

Global phase: a scrambled Sobol design of ``n_design`` points in the normalised box is
screened (each point shot for its periodic velocity; ranked by the position residual per
wing length plus J over the design's median J); the best ``starts`` points become the
start points, in rank order. Local phase: SLSQP on the reduced problem from every start
(:mod:`flapgym.baselines.local`), in worker processes or on Ray, then a re-simulation at
rel 1e-10 on the reference 1001-sample grid with the periodic velocity re-shot there.
The best start is the feasible one (|dx|, |dv| <= 1e-5, all bounds and nonlinear
constraints) with the lowest verified J (ties: lowest start index).

Every start is independent of the others and of the worker it runs on, so the same
seed, design and ``starts`` give the same best gait for any worker count.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np

from flapgym.baselines._threads import single_thread_blas
from flapgym._files import short
from flapgym.errors import FlapgymValueError, SimulationError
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
]

#: periodicity tolerance of a feasible gait at rel 1e-10 (m and m/s)
FEAS_TOL = 1e-5
BACKENDS = ("process", "ray")
FORMULATIONS = ("full", "reduced")


@dataclass(frozen=True)
class OptimizerSettings:
    """Settings of a multistart run. The defaults are the ones the docs' table uses.

    - ``starts``: local solves (from the best-ranked design points).
    - ``n_design``: Sobol design points screened for the starts (a power of 2 is best).
    - ``n_samples``: objective samples per wingbeat while optimising (the final J is
      always re-evaluated on the reference 1001 samples at rel 1e-10).
    - ``maxiter``: SLSQP iterations per start.
    - ``workers``: parallel local solves (default: the cores this process may run on,
      ``len(os.sched_getaffinity(0))``, not the machine's count).
    - ``budget_s``: wall-clock budget in seconds for the whole run (None: no budget;
      starts not begun when it runs out are skipped, running ones stop at their best
      feasible iterate).
    - ``backend``: ``"process"`` (worker processes) or ``"ray"`` (Ray tasks; optional extra).
    """

    starts: int = 6
    n_design: int = 64
    n_samples: int = 201
    maxiter: int = 200
    workers: int | None = None
    budget_s: float | None = None
    seed: int = 0
    backend: str = "process"
    formulation: str = "full"

    def __post_init__(self) -> None:
        for k in ("starts", "n_design", "n_samples", "maxiter"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise FlapgymValueError(f"{k} must be a positive integer, got {short(v)}")
        if self.n_samples < 3:
            raise FlapgymValueError(f"n_samples must be >= 3, got {self.n_samples}")
        if self.n_design < self.starts:
            object.__setattr__(self, "n_design", int(2 ** math.ceil(math.log2(self.starts))))
        if self.workers is not None and (not isinstance(self.workers, (int, np.integer)) or self.workers < 1):
            raise FlapgymValueError(f"workers must be a positive integer, got {short(self.workers)}")
        if self.budget_s is not None:
            b = self.budget_s
            if isinstance(b, bool) or not isinstance(b, (int, float)) or not math.isfinite(b) or b <= 0:
                raise FlapgymValueError(f"budget_s must be a positive number of seconds, got {short(b)}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise FlapgymValueError(f"seed must be a non-negative integer, got {short(self.seed)}")
        if self.formulation not in FORMULATIONS:
            raise FlapgymValueError(f"formulation must be one of {list(FORMULATIONS)}, got {short(self.formulation)}")
        if self.backend not in BACKENDS:
            raise FlapgymValueError(f"backend must be one of {list(BACKENDS)}, got {short(self.backend)}")

    def resolved_workers(self) -> int:
        return int(self.workers or available_cores())

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    # settings that change which starts are run and what they find (checked on resume)
    def identity(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in ("n_design", "n_samples", "maxiter", "seed", "formulation")}


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity; ``os.cpu_count()`` where that is unknown)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def load_settings(path: str | Path, **overrides: Any) -> OptimizerSettings:
    """Settings from a YAML file (``configs/optimizer/*.yaml``); None overrides are ignored."""
    from flapgym._files import load_mapping_file

    p = Path(path)
    d = load_mapping_file(p, "optimizer config") or {}
    if not isinstance(d, dict):
        raise FlapgymValueError(f"{p}: an optimizer config must be a mapping")
    d = d.get("settings", d)
    if not isinstance(d, dict):
        raise FlapgymValueError(f"{p}: settings must be a mapping")
    d = dict(d)
    known = {f.name for f in dataclasses.fields(OptimizerSettings)}
    unknown = sorted(set(map(str, d)) - known)
    if unknown:
        more = f" and {len(unknown) - 3} more" if len(unknown) > 3 else ""
        raise FlapgymValueError(f"{p}: unknown key(s) {', '.join(short(k) for k in unknown[:3])}{more}; "
                                f"allowed: {', '.join(sorted(known))}")
    from_file = set(d)
    d.update({k: v for k, v in overrides.items() if v is not None})
    try:
        return OptimizerSettings(**d)
    except FlapgymValueError as e:
        key = str(e).split(" ", 1)[0]
        raise FlapgymValueError(f"{p}: {e}" if key in from_file else str(e)) from None


def case_name(insect: str, task: str, abdomen: bool) -> str:
    return f"{insect}-{task}" + ("" if abdomen else "-fixed-abdomen")


@dataclass(frozen=True)
class ProblemSpec:
    """What a worker needs to rebuild the problem (picklable)."""

    insect: str
    task: str
    abdomen: bool
    n_samples: int
    options: Any = None  # flapgym.sim.simulate.ModelOptions (None: the paper's model)

    def build(self):
        from flapgym.baselines.problem import Problem

        return Problem(self.insect, self.task, self.abdomen, n_samples=self.n_samples, options=self.options)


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
        if history:
            d["history"] = self.history
        return d


# -- global phase ---------------------------------------------------------------------
def design_starts(prob, settings: OptimizerSettings) -> tuple[np.ndarray, list[dict[str, Any]], int]:
    """Screen a scrambled Sobol design; return the start points in rank order,
    the screening records and the number of wingbeat simulations spent."""
    from scipy.stats import qmc

    pts = qmc.Sobol(prob.n, scramble=True, seed=settings.seed).random(settings.n_design)
    recs: list[dict[str, Any]] = []
    with single_thread_blas():
        n0 = _screen(prob, pts, recs)
    ok = [r for r in recs if r["ok"] and math.isfinite(r["J"])]
    Jmed = float(np.median([r["J"] for r in ok])) if ok else 1.0
    for r in ok:
        r["merit"] = r["X"] / prob.length_scale + r["J"] / Jmed
    ranked = sorted(ok, key=lambda r: (r["merit"], r["i"])) + [r for r in recs if r not in ok]
    order = [r["i"] for r in ranked]
    prob.reset()
    return pts[order], ranked, n0


def _screen(prob, pts: np.ndarray, recs: list[dict[str, Any]]) -> int:
    from flapgym.baselines.problem import ShootingError

    n_sim = 0
    for i, u in enumerate(pts):
        prob.reset()
        try:
            ev = prob.evaluate(u)
            recs.append({"i": i, "J": ev.J, "X": float(np.linalg.norm(ev.X)), "ok": True})
        except ShootingError as e:
            recs.append({"i": i, "ok": False, "reason": str(e)})
        n_sim += prob.n_sim
    return n_sim


# -- local phase (runs in a worker) -------------------------------------------------------
def run_start(spec: ProblemSpec, k: int, u0: Iterable[float], maxiter: int,
              deadline: float | None = None, formulation: str = "full",
              progress: Any = None) -> dict[str, Any]:
    """One start: SLSQP from u0, tight re-simulation. Never raises: a failure is a record.

    ``progress``: None, or something with ``put((k, iteration, J))`` (a queue, or the
    parent's bars when run in-process) told about every SLSQP iterate."""
    from flapgym.baselines.local import local_solve, local_solve_full, polish
    from flapgym.baselines.problem import ShootingError

    t0 = time.time()
    u0 = np.asarray(list(u0), dtype=float)
    rec: dict[str, Any] = {"start": int(k), "u0": u0.tolist()}
    prob = None
    if deadline is not None and time.time() > deadline:
        rec.update(status="skipped", reason="time budget exhausted before the start began", feasible=False, J=None,
                   n_sim=0, wall_s=0.0)
        return rec
    try:
        blas = single_thread_blas()
        blas.__enter__()
        prob = spec.build()
        mono_deadline = None if deadline is None else time.monotonic() + (deadline - time.time())
        solve = local_solve_full if formulation == "full" else local_solve
        cb = None
        if progress is not None:
            def cb(h, _k=int(k)):
                try:
                    progress.put((_k, int(h["it"]), float(h["J"])))
                except Exception:  # noqa: BLE001 - progress is cosmetic
                    pass
        r = solve(prob, u0, maxiter=maxiter, deadline=mono_deadline, callback=cb)
        u, ver = polish(prob, r["u"], r["v0"])
        dx = [float(a) for a in ver["dx"]]
        dv = [float(a) for a in ver["dv"]]
        feasible = (max(map(abs, dx)) <= FEAS_TOL and max(map(abs, dv)) <= FEAS_TOL and not ver["violations"])
        rec.update(
            status="ok" if r["status"] != -2 else "timeout",
            reason=r["message"], feasible=bool(feasible), J=float(ver["J"]), J_work=float(r["J"]),
            dx=dx, dv=dv, constraint_violation=float(ver["constraint_violation"]),
            violations=ver["violations"], gait=ver["gait"].to_dict(), u=np.asarray(u).tolist(),
            nit=int(r["nit"]), history=r["history"],
        )
    except (ShootingError, SimulationError, FloatingPointError, np.linalg.LinAlgError, ValueError) as e:
        rec.update(status="failed", reason=f"{type(e).__name__}: {e}", feasible=False, J=None)
    except Exception as e:  # noqa: BLE001 - a start must never stop the run
        rec.update(status="failed", reason=f"{type(e).__name__}: {e}", feasible=False, J=None,
                   traceback=traceback.format_exc(limit=5))
    finally:
        blas.__exit__(None, None, None)
    rec["n_sim"] = int(prob.n_sim) if prob is not None else 0
    rec["wall_s"] = time.time() - t0
    return rec


def _watch_parent(parent: int | None) -> None:
    """Exit as soon as the process that started this one is gone.

    A worker (or the progress-bar manager) of a ``flapgym optimize`` killed by ``kill -9``
    would otherwise keep solving for nobody; a daemon thread polls the parent pid once a
    second (an orphan is re-parented, so its parent pid changes).
    """
    import threading

    if parent is None:
        return
    if os.getppid() != parent:
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(1.0)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, name="flapgym-watch-parent", daemon=True).start()


def _init_worker(threads: int, parent: int | None = None) -> None:
    _watch_parent(parent)
    try:
        import numba

        numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    except Exception:  # noqa: BLE001
        pass


# -- files ----------------------------------------------------------------------------
def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def prepare_out(out: str | Path) -> Path:
    """Create ``out`` and check it is writable; raise FlapgymValueError otherwise."""
    p = Path(out)
    try:
        p.mkdir(parents=True, exist_ok=True)
        probe = p / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as e:
        raise FlapgymValueError(f"--out {str(p)!r} is not a writable directory: {e.strerror or e}") from None
    return p


def read_starts(path: Path) -> dict[int, dict[str, Any]]:
    """Finished starts of ``starts.jsonl`` (a half-written last line is ignored)."""
    done: dict[int, dict[str, Any]] = {}
    if not path.exists():
        return done
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line:
            continue
        try:
            r = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(r, dict) and isinstance(r.get("start"), int):
            done[r["start"]] = r
    return done


def write_gait_yaml(path: Path, gait: Gait, insect: str = "monarch") -> None:
    import yaml

    d = gait.to_dict()
    head = (f"# {insect} gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.\n"
            f"# Fly it with `flapgym simulate --insect {insect} --gait {path.name}`.\n")
    _atomic_write(path, head + yaml.safe_dump(d, sort_keys=False, default_flow_style=None))


# -- driver ---------------------------------------------------------------------------
def optimize(insect: str = "monarch", task: str = "hover", abdomen: bool = True,
             settings: OptimizerSettings | None = None, *, out: str | Path | None = None,
             resume: bool = False, progress: bool = False, options: Any = None,
             on_start: Callable[[dict[str, Any]], None] | None = None) -> OptimizeResult:
    """Multistart search for the periodic gait of least J (paper section 3).

    ``out``: directory for ``config.json``, ``starts.jsonl`` (one line per finished start,
    appended as it finishes), ``best_gait.yaml`` and ``result.json``. ``resume``: skip
    the starts already in ``out/starts.jsonl`` (the settings that decide the starts
    must match). ``progress``: a tqdm bar over the starts. ``options``: model options
    (:class:`flapgym.sim.simulate.ModelOptions`; default the paper's model).
    ``on_start``: called in this process with each finished start's record.
    """
    from flapgym.baselines.problem import TASKS

    t_start = time.time()
    settings = settings or OptimizerSettings()
    if not isinstance(insect, str) or insect not in insect_names():
        raise FlapgymValueError(f"unknown insect {insect!r}: valid insects are {insect_names()}")
    if task not in TASKS:
        raise FlapgymValueError(f"unknown task {task!r}: valid tasks are {sorted(TASKS)}")
    if resume and out is None:
        raise FlapgymValueError("--resume needs --out DIR (the directory of the run to resume)")
    spec = ProblemSpec(insect, task, bool(abdomen), settings.n_samples, options)
    prob = spec.build()
    case = case_name(insect, task, abdomen)
    problem_info = prob.describe()
    problem_info["case"] = case
    outdir = prepare_out(out) if out is not None else None
    config = {"problem": problem_info, "settings": settings.to_dict()}
    done: dict[int, dict[str, Any]] = {}
    if outdir is not None:
        cfg_path = outdir / "config.json"
        sp = outdir / "starts.jsonl"
        if resume and cfg_path.exists():
            old = json.loads(cfg_path.read_text())
            same_case = old.get("problem", {}).get("case") == case
            same_set = all(old.get("settings", {}).get(k) == v for k, v in settings.identity().items())
            same_case = same_case and old.get("problem", {}).get("options") == problem_info["options"]
            if not (same_case and same_set):
                raise FlapgymValueError(
                    f"--resume: {cfg_path} is a different run ({old.get('problem', {}).get('case')}, "
                    f"{ {k: old.get('settings', {}).get(k) for k in settings.identity()} }); "
                    f"this one is {case}, {settings.identity()}"
                )
            # a start the budget cut short is redone (its new line supersedes the old one)
            done = {k: r for k, r in read_starts(sp).items() if r.get("status") != "timeout"}
        elif not resume and sp.exists() and sp.stat().st_size > 0:
            raise FlapgymValueError(f"{sp} already holds finished starts: pass --resume to continue that run, or choose another --out")
        _atomic_write(cfg_path, json.dumps(config, indent=2))

    deadline = None if settings.budget_s is None else t_start + float(settings.budget_s)
    # global phase
    starts_u, screening, n_screen = design_starts(prob, settings)
    starts_u = starts_u[: settings.starts]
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
            start_bars = _StartBars(settings.maxiter)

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
                fh.write(json.dumps(_jsonable(rec)) + "\n")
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
            timed_out = _run_starts(spec, [(k, starts_u[k]) for k in todo], settings, deadline, finished,
                                    start_bars)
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
    if best is None:
        status, msg = 2, (f"no feasible gait in {len(hist)} finished start(s) ({n_fail} failed)"
                          + ("; the time budget ran out" if timed_out else ""))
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
    if outdir is not None:
        _atomic_write(outdir / "result.json", json.dumps(_jsonable(res.to_dict()), indent=2))
    return res


def _gait_from_record(rec: dict[str, Any], case: str, settings: OptimizerSettings) -> Gait:
    d = dict(rec["gait"])
    d["name"] = f"{case}-optimized"
    d["notes"] = (f"flapgym optimize: {case}, seed {settings.seed}, start {rec['start']}; "
                  f"J = {rec['J']:.6g} re-simulated at rel 1e-10 on 1001 samples")
    return Gait.from_dict(d, source="optimizer result")


def _jsonable(o: Any) -> Any:
    from flapgym._json import jsonable

    return jsonable(o)


class _StartBars:
    """One tqdm bar per running start (SLSQP iterations, current J), below the run's bar."""

    def __init__(self, maxiter: int):
        from tqdm.auto import tqdm

        self._tqdm = tqdm
        self.maxiter = maxiter
        self.bars: dict[int, Any] = {}
        self.slots: dict[int, int] = {}
        self.queue: Any = None

    def put(self, msg: tuple[int, int, float]) -> None:
        k, it, J = msg
        bar = self.bars.get(k)
        if bar is None:
            used = set(self.slots.values())
            slot = next(i for i in range(1, len(used) + 2) if i not in used)
            self.slots[k] = slot
            bar = self.bars[k] = self._tqdm(
                total=self.maxiter, desc=f"start {k}", position=slot, leave=False, file=sys.stderr,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n_fmt}/{total_fmt} SLSQP iterations{postfix}")
        bar.n = min(it, self.maxiter)
        bar.set_postfix_str(f"J={J:.6g}", refresh=False)
        bar.refresh()

    def poll(self) -> None:
        if self.queue is None:
            return
        import queue as _queue

        while True:
            try:
                self.put(self.queue.get_nowait())
            except (_queue.Empty, EOFError, OSError):
                return

    def done(self, k: int) -> None:
        self.poll()
        bar = self.bars.pop(k, None)
        self.slots.pop(k, None)
        if bar is not None:
            bar.close()

    def close(self) -> None:
        for k in list(self.bars):
            self.done(k)


def _run_starts(spec: ProblemSpec, jobs: list[tuple[int, np.ndarray]], settings: OptimizerSettings,
                deadline: float | None, finished: Callable[[dict[str, Any]], None],
                bars: _StartBars | None = None) -> bool:
    """Run the jobs; call ``finished`` in the parent as each completes. Returns True if the
    budget stopped the run before every job had begun."""
    workers = min(settings.resolved_workers(), len(jobs))
    if settings.backend == "ray":
        return _run_ray(spec, jobs, settings, deadline, finished)
    if workers <= 1:
        for k, u in jobs:
            if deadline is not None and time.time() > deadline:
                return True
            finished(run_start(spec, k, u.tolist(), settings.maxiter, deadline, settings.formulation, bars))
        return False
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    threads = max(1, available_cores() // workers)
    ctx = mp.get_context("spawn")
    pending_jobs = list(jobs)
    timed_out = False
    manager = None
    if bars is not None:
        from multiprocessing.managers import SyncManager

        manager = SyncManager(ctx=ctx)
        manager.start(_watch_parent, (os.getpid(),))
        bars.queue = manager.Queue()
    ex = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                             initargs=(threads, os.getpid()))
    try:
        running = set()
        while pending_jobs or running:
            while pending_jobs and len(running) < workers:
                if deadline is not None and time.time() > deadline:
                    timed_out = True
                    pending_jobs.clear()
                    break
                k, u = pending_jobs.pop(0)
                running.add(ex.submit(run_start, spec, k, u.tolist(), settings.maxiter, deadline,
                                      settings.formulation, None if bars is None else bars.queue))
            if not running:
                break
            fin, running = wait(running, timeout=None if bars is None else 0.25, return_when=FIRST_COMPLETED)
            if bars is not None:
                bars.poll()
            for f in sorted(fin, key=lambda f: f.result()["start"]):
                finished(f.result())
    except BaseException:
        # interrupted: do not wait for the running starts (a resumed run redoes them)
        for p in list(getattr(ex, "_processes", {}).values()):
            p.terminate()
        ex.shutdown(wait=False, cancel_futures=True)
        if manager is not None:
            manager.shutdown()
        raise
    ex.shutdown(wait=True)
    if manager is not None:
        bars.poll()
        bars.queue = None
        manager.shutdown()
    return timed_out


def _run_ray(spec: ProblemSpec, jobs: list[tuple[int, np.ndarray]], settings: OptimizerSettings,
             deadline: float | None, finished: Callable[[dict[str, Any]], None]) -> bool:
    try:
        import ray
    except ImportError:
        raise FlapgymValueError(
            "--backend ray needs Ray: install the optional extra with `pip install 'flapgym[distributed]'`"
        ) from None
    started_here = False
    if not ray.is_initialized():
        address = os.environ.get("RAY_ADDRESS")
        kw: dict[str, Any] = {"address": address} if address else {"num_cpus": settings.resolved_workers()}
        ray.init(include_dashboard=False, log_to_driver=False, ignore_reinit_error=True, **kw)
        started_here = True
    try:
        remote = ray.remote(num_cpus=1)(run_start)
        refs = {}
        timed_out = False
        for k, u in jobs:
            refs[remote.remote(spec, k, u.tolist(), settings.maxiter, deadline, settings.formulation)] = k
        left = list(refs)
        while left:
            ready, left = ray.wait(left, num_returns=1)
            for r in ready:
                rec = ray.get(r)
                timed_out = timed_out or rec.get("status") == "skipped"
                finished(rec)
        return timed_out
    finally:
        if started_here:
            ray.shutdown()
