"""Where the starts run: in this process, in a pool of worker processes, or on Ray; and
the per-start progress bars."""

from __future__ import annotations

import os
import sys
import time
from typing import Any, Callable

import numpy as np

from flapgym.baselines.search import init_worker, run_start, watch_parent
from flapgym.baselines.settings import OptimizerSettings, ProblemSpec, available_cores
from flapgym.errors import FlapgymValueError

__all__ = ["StartBars", "run_starts"]


class StartBars:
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


def run_starts(spec: ProblemSpec, jobs: list[tuple[int, np.ndarray]], settings: OptimizerSettings,
                deadline: float | None, finished: Callable[[dict[str, Any]], None],
                bars: StartBars | None = None, work: Callable[..., dict[str, Any]] = run_start) -> bool:
    """Run the jobs (``work`` per start, :func:`~flapgym.baselines.search.run_start`); call
    ``finished`` in the parent as each completes. Returns True if the budget stopped the
    run before every job had begun."""
    workers = min(settings.resolved_workers(), len(jobs))
    if settings.backend == "ray":
        return _run_ray(spec, jobs, settings, deadline, finished, work)
    if workers <= 1:
        for k, u in jobs:
            if deadline is not None and time.time() > deadline:
                return True
            finished(work(spec, k, u.tolist(), settings.maxiter, deadline, settings.formulation, bars))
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
        manager.start(watch_parent, (os.getpid(),))  # dies with this process, like the workers
        bars.queue = manager.Queue()
    ex = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=init_worker,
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
                running.add(ex.submit(work, spec, k, u.tolist(), settings.maxiter, deadline,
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
             deadline: float | None, finished: Callable[[dict[str, Any]], None],
             work: Callable[..., dict[str, Any]] = run_start) -> bool:
    try:
        import ray
    except ImportError:
        raise FlapgymValueError(
            "backend='ray' needs Ray: install the optional extra with `pip install 'flapgym[distributed]'`"
        ) from None
    started_here = False
    if not ray.is_initialized():
        address = os.environ.get("RAY_ADDRESS")
        kw: dict[str, Any] = {"address": address} if address else {"num_cpus": settings.resolved_workers()}
        ray.init(include_dashboard=False, log_to_driver=False, ignore_reinit_error=True, **kw)
        started_here = True
    try:
        remote = ray.remote(num_cpus=1)(work)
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
