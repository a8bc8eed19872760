"""The two phases of a start: the global Sobol screening that picks the start points, and
one local solve (:func:`run_start`, the unit of work of a worker process or Ray task)."""

from __future__ import annotations

import math
import time
import traceback
from typing import Any, Iterable

import numpy as np

from flapgym.baselines._threads import single_thread_blas
from flapgym.baselines.settings import FEAS_TOL, OptimizerSettings, ProblemSpec
from flapgym.errors import SimulationError

__all__ = ["design_starts", "run_start", "init_worker", "watch_parent"]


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
        u, ver = polish(prob, r["u"], r["v0"], w=r.get("w"))
        dx = [float(a) for a in ver["dx"]]
        dv = [float(a) for a in ver["dv"]]
        feasible = (max(map(abs, dx)) <= FEAS_TOL and max(map(abs, dv)) <= FEAS_TOL and not ver["violations"])
        if prob.body == "free":  # the orbit: attitude and rate periodic too, and no whole turns of pitch
            from flapgym.baselines.free_problem import periodicity_residual

            feasible = feasible and max(map(abs, ver["dR"])) <= FEAS_TOL and max(map(abs, ver["dW"])) <= FEAS_TOL \
                and ver["turns"] == 0
            rec.update({k: (np.asarray(ver[k]).tolist() if k in ("dR", "dW", "w") else ver[k])
                        for k in ("dR", "dW", "w", "turns", "pitch_mean", "pitch_amplitude", "active_bounds", "state")})
            rec["periodicity_residual"] = periodicity_residual(ver)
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


def watch_parent(parent: int | None) -> None:
    """Exit as soon as the process that started this one is gone.

    A worker (or the progress-bar manager) of a ``flapgym optimize`` killed by ``kill -9``
    would otherwise keep solving for nobody; a daemon thread polls the parent pid once a
    second (an orphan is re-parented, so its parent pid changes).
    """
    import os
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


def init_worker(threads: int, parent: int | None = None) -> None:
    watch_parent(parent)
    try:
        import numba

        numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    except Exception:  # noqa: BLE001
        pass


