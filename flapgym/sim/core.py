"""Compiled wingbeat driver: integrate, sample, and reduce to the objective.

:func:`run_wingbeats` is the single compiled path behind every simulation: it calls
the integrator (:func:`flapgym.sim.integrate.dp5`) over ``periods`` wingbeats with
the dense output on the sample grid, evaluates the sampled outputs (torques, energy,
powers, forces) and reduces them to the scalars of the objective (paper eq 19):
``J = w1 |int E dt| + w2 |int ||tau|| dt|`` over the first wingbeat with the
trapezoid rule. :func:`run_rows` runs N independent gaits in parallel threads
through the same function (optionally keeping every row's sample grid).

Both entries are normally the ahead-of-time compiled ones that the install built from this
source for the models its table lists (:mod:`flapgym.sim._aot`; the N-gait one serial, its
rows spread over threads by :func:`_threaded_rows`); other models, and every model when that
module is missing or stale, are compiled just in time.

Everything here is private to :mod:`flapgym.sim`; the public entry is
:meth:`flapgym.sim.simulate.Simulator.run`.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numba import get_num_threads, literally, njit, prange

from flapgym.physics.dynamics import live_aux
from flapgym.physics.layout import (
    O_E, O_LEN, O_PA, O_PL, O_PR, O_TAUA, O_TAUL, O_TAUR,
)
from flapgym.sim import _aot
from flapgym.sim._compile import _compile_notice, kernel_input as _inp, read_only
from flapgym.sim.integrate import dp5_kernel
from flapgym.sim.models import MODEL_STATE_SIZE, sample_outputs_at

__all__ = ["run_wingbeats", "run_rows", "objective", "S_LEN", "W1", "W2"]

#: weights of the objective's energy and torque integrals (paper eq 19)
W1, W2 = 1e4, 1e3
# scalar outputs of run_wingbeats
S_STATUS, S_NFEV, S_NACC, S_NREJ = 0, 1, 2, 3
S_EINT, S_TINT, S_J = 4, 5, 6
S_MEANP, S_MEANE = 7, 8
S_OK = 9  # 1.0 when status is 0 and the end state (and, with outputs, both integrals) are finite
S_LEN = 10


@njit(cache=True, nogil=True, error_model="numpy")
def objective(eint, tint, w1=W1, w2=W2):
    """J of eq 19 from its two integrals: ``w1 |int E dt| + w2 |int ||tau|| dt|``.

    The one definition of J: the compiled driver calls it per row, the Python side
    (wind's frame change, the optimizer) with scalars or arrays.
    """
    return w1 * np.abs(eint) + w2 * np.abs(tint)


@njit(cache=True, nogil=True, error_model="numpy")
def _run_wingbeats(model, kin, ins, y0, T, periods, n_samples, rtol, atol, h0, max_steps,
                  w1, w2, want_outputs, t_grid, y_grid, outs, y_end, scal):
    """Simulate ``periods`` wingbeats of period T from y0 (x0 is taken as the origin for E).

    ``n_samples`` points per wingbeat (1001 reference), so the grid has
    ``periods (n_samples - 1) + 1`` points: ``t_grid`` (m,), ``y_grid`` (m, n) and
    ``outs`` (m, O_LEN) (only filled when ``want_outputs``; the objective scalars need
    them). Returns nothing; ``scal`` receives the scalars (``S_*``).
    """
    literally(model)  # one compiled version per model (its hooks chosen at compile time)
    m = periods * (n_samples - 1) + 1
    dt = T / (n_samples - 1)
    for k in range(m):
        t_grid[k] = k * dt
    t_grid[m - 1] = periods * T
    status, nfev, nacc, nrej = dp5_kernel(model, kin, ins, 0.0, periods * T, y0, rtol, atol, h0,
                                   max_steps, t_grid, y_grid, y_end)
    scal[S_STATUS] = status
    scal[S_NFEV] = nfev
    scal[S_NACC] = nacc
    scal[S_NREJ] = nrej
    for k in range(S_EINT, S_LEN):
        scal[k] = np.nan
    ok = status == 0
    for q in range(y_end.shape[0]):
        ok = ok and np.isfinite(y_end[q])
    scal[S_OK] = 1.0 if ok else 0.0
    if not want_outputs or status != 0:
        return
    x0 = (y0[0], y0[1], y0[2])
    aux = live_aux(ins)  # one for all grid points (true signs)
    for k in range(m):
        x = (y_grid[k, 0] - x0[0], y_grid[k, 1] - x0[1], y_grid[k, 2] - x0[2])
        v = (y_grid[k, 3], y_grid[k, 4], y_grid[k, 5])
        sample_outputs_at(model, t_grid[k], x, v, y_grid[k], kin, ins, aux, outs[k])
    # first-wingbeat integrals (trapezoid) and means over all wingbeats
    eint = 0.0
    tint = 0.0
    for k in range(n_samples):
        wgt = dt if 0 < k < n_samples - 1 else 0.5 * dt
        tn = 0.0
        for q in range(3):
            tn += outs[k, O_TAUR + q] ** 2 + outs[k, O_TAUL + q] ** 2 + outs[k, O_TAUA + q] ** 2
        eint += wgt * outs[k, O_E]
        tint += wgt * np.sqrt(tn)
    pm = 0.0
    em = 0.0
    for k in range(m):
        wgt = dt if 0 < k < m - 1 else 0.5 * dt
        pm += wgt * (abs(outs[k, O_PR]) + abs(outs[k, O_PL]) + abs(outs[k, O_PA]))
        em += wgt * outs[k, O_E]
    scal[S_EINT] = eint
    scal[S_TINT] = tint
    scal[S_J] = objective(eint, tint, w1, w2)
    scal[S_MEANP] = pm / (periods * T)
    scal[S_MEANE] = em / (periods * T)
    if not (np.isfinite(eint) and np.isfinite(tint)):
        scal[S_OK] = 0.0


@njit(cache=True, parallel=True, error_model="numpy")
def _run_rows(model, kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
             w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals):
    """N gaits at once, in parallel threads, each row through :func:`_run_wingbeats` unchanged
    (so a row equals the single path's bit for bit); also ``y_firsts`` (N, n), the state at the
    end of the first wingbeat, and with ``keep`` every row's grid in ``t_grids`` (N, m),
    ``y_grids`` (N, m, n) and ``outss`` (N, m or 1, O_LEN) (unused when not ``keep``)."""
    literally(model)
    N = kins.shape[0]
    n = y0s.shape[1]
    m = periods * (n_samples - 1) + 1
    for i in prange(N):
        T = 1.0 / kins[i, 1]
        if keep:
            t_grid = t_grids[i]
            y_grid = y_grids[i]
            outs = outss[i]
        else:
            t_grid = np.empty(m)
            y_grid = np.empty((m, n))
            outs = np.empty((m if want_outputs else 1, O_LEN))
        _run_wingbeats(model, kins[i], ins, y0s[i], T, periods, n_samples, rtol, atols[i],
                      h0s[i], max_steps, w1, w2, want_outputs, t_grid, y_grid, outs,
                      y_ends[i], scals[i])
        for q in range(n):
            y_firsts[i, q] = y_grid[n_samples - 1, q]


_compile_notice()
_POOL: dict = {"pid": None, "pool": None, "size": 0}


def _threaded_rows(rows):
    """An ahead-of-time N-gait entry (compiled serially) run over ``numba.get_num_threads()``
    threads: contiguous chunks of rows, as ``prange`` splits them; each row is computed by
    the same code either way, so the split does not change a bit."""

    def run(kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
            w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals):
        N = kins.shape[0]
        k = min(N, get_num_threads())
        if k <= 1:
            rows(kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
                 w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals)
            return
        pool = _POOL["pool"]
        if pool is None or _POOL["pid"] != os.getpid() or _POOL["size"] < k - 1:  # a forked child gets a new pool
            pool = _POOL["pool"] = ThreadPoolExecutor(max_workers=k - 1, thread_name_prefix="flapgym-rows")
            _POOL["pid"], _POOL["size"] = os.getpid(), k - 1
        cuts = [N * j // k for j in range(k + 1)]

        def chunk(j):
            a, b = cuts[j], cuts[j + 1]
            if keep:
                tg, yg, og = t_grids[a:b], y_grids[a:b], outss[a:b]
            else:
                tg, yg, og = t_grids, y_grids, outss
            rows(kins[a:b], ins, y0s[a:b], periods, n_samples, rtol, atols[a:b], h0s[a:b], max_steps,
                 w1, w2, want_outputs, keep, tg, yg, og, y_ends[a:b], y_firsts[a:b], scals[a:b])

        futures = [pool.submit(chunk, j) for j in range(1, k)]
        chunk(0)
        for f in futures:
            f.result()

    run.aot = rows  # the compiled entry it spreads
    return run


def _entries(code):
    """Compiled entries with the model code fixed: a Python call of a kernel that takes the
    code as a compile-time constant (``numba.literally``) would go through numba's slow
    dispatch on every call; these have plain signatures."""

    @njit(cache=True, nogil=True, error_model="numpy")
    def wingbeats(kin, ins, y0, T, periods, n_samples, rtol, atol, h0, max_steps,
                  w1, w2, want_outputs, t_grid, y_grid, outs, y_end, scal):
        _run_wingbeats(code, kin, ins, y0, T, periods, n_samples, rtol, atol, h0, max_steps,
                       w1, w2, want_outputs, t_grid, y_grid, outs, y_end, scal)

    @njit(cache=True, error_model="numpy")
    def rows(kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
             w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals):
        _run_rows(code, kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
                  w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals)

    return wingbeats, rows


def _entry(code):
    """(one gait, N gaits) for model ``code``: the ahead-of-time ones where the install compiled
    them (:func:`flapgym.sim._aot.entry`), else the just-in-time ones."""
    jit_one, jit_rows = _entries(code)
    one = _aot.entry("wingbeats", code)
    rows = _aot.entry("rows", code)
    return (jit_one if one is None else one, jit_rows if rows is None else _threaded_rows(rows))


_ENTRY = {code: _entry(code) for code in MODEL_STATE_SIZE}


def run_wingbeats(model, kin, ins, y0, T, periods, n_samples, rtol, atol, h0, max_steps,
                  w1, w2, want_outputs, t_grid, y_grid, outs, y_end, scal):
    """:func:`_run_wingbeats` (arguments and results there) with ``ins`` passed read-only:
    one compiled version whether the caller holds the cached read-only array or a
    writable copy of it (a deep-copied or unpickled env), not one compile for each."""
    _ENTRY[int(model)][0](_inp(kin), read_only(ins), _inp(y0), T, periods, n_samples, rtol, _inp(atol), h0,
                          max_steps, w1, w2, want_outputs, t_grid, y_grid, outs, y_end, scal)


def run_rows(model, kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
             w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals):
    """:func:`_run_rows` with ``ins`` passed read-only (see :func:`run_wingbeats`)."""
    _ENTRY[int(model)][1](_inp(kins), read_only(ins), _inp(y0s), periods, n_samples, rtol, _inp(atols),
                          _inp(h0s), max_steps, w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends,
                          y_firsts, scals)
