"""The ahead-of-time build: which entries are compiled, for which model, and the compile itself.

:data:`ENTRIES` is the table, one row per exported function: the entry kind, the model code
and the argument types. The kinds are the simulator's three compiled entries from Python:

- ``"wingbeats"``: one gait, :func:`flapgym.sim.core._run_wingbeats` (``Simulator.run``, one row);
- ``"rows"``: N gaits, :func:`flapgym.sim.core._run_rows` compiled serially (numba's AOT
  compiler has no ``parallel=True``), its rows spread over threads by
  :func:`flapgym.sim.core.run_rows` as the just-in-time ``prange`` does;
- ``"dp5"``: the integrator from any phase, :func:`flapgym.sim.integrate.dp5_kernel`
  (``Simulator.flow``: Floquet, shooting, the central-difference monodromy).

Each is the just-in-time entry's own function (``py_func``) with the model code fixed, so the
two paths compile the same source. A new model adds its rows here, e.g.
``("wingbeats", MODEL_FREE, SIG_WINGBEATS)``; the loader (:func:`flapgym.sim._aot.entry`) and
the callers then use them with no other change, and a tree whose module lacks them (built
before) is stale by its source stamp and compiles just in time.

``python -m flapgym.sim._aot --out DIR`` (setup.py) runs :func:`main` in its own process with
``NUMBA_CACHE_DIR`` pointed at a scratch folder.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from numba import njit, types

from flapgym.sim import _aot
from flapgym.sim.models import MODEL_FREE, MODEL_FREE_PASSIVE, MODEL_PASSIVE, MODEL_PRESCRIBED, MODEL_VARIATIONAL, MODEL_VARIATIONAL_PLAIN

__all__ = ["ENTRIES", "SIG_WINGBEATS", "SIG_ROWS", "SIG_DP5", "build", "main"]


def _ro(nd):
    return types.Array(types.float64, nd, "C", readonly=True)


def _rw(nd):
    return types.Array(types.float64, nd, "C")


_f8, _i8, _b1 = types.float64, types.int64, types.boolean
# The entries' argument types, exactly as the simulator passes them: inputs C-contiguous
# read-only float64 (flapgym.physics.kernel_io.kernel_input), outputs C-contiguous writable
# float64 (tests/sim/test_aot.py checks that they are the types the just-in-time path records).
#: (kin, ins, y0, T, periods, n_samples, rtol, atol, h0, max_steps, w1, w2, want_outputs,
#: t_grid, y_grid, outs, y_end, scal)
SIG_WINGBEATS = types.void(_ro(1), _ro(1), _ro(1), _f8, _i8, _i8, _f8, _ro(1), _f8, _i8, _f8, _f8, _b1,
                           _rw(1), _rw(2), _rw(2), _rw(1), _rw(1))
#: (kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps, w1, w2, want_outputs, keep,
#: t_grids, y_grids, outss, y_ends, y_firsts, scals)
SIG_ROWS = types.void(_ro(2), _ro(1), _ro(2), _i8, _i8, _f8, _ro(2), _ro(1), _i8, _f8, _f8, _b1, _b1,
                      _rw(2), _rw(3), _rw(3), _rw(2), _rw(2), _rw(2))
#: (kin, ins, t0, t1, y0, rtol, atol, h0, max_steps, t_eval, y_eval, y_end) ->
#: (status, nfev, n_accepted, n_rejected)
SIG_DP5 = types.UniTuple(_i8, 4)(_ro(1), _ro(1), _f8, _f8, _ro(1), _f8, _ro(1), _f8, _i8, _ro(1),
                                 _rw(2), _rw(1))

#: what the install compiles: (entry kind, model code, signature), one row per function
ENTRIES = (
    ("wingbeats", MODEL_PRESCRIBED, SIG_WINGBEATS),   # every simulation, the envs' step
    ("rows", MODEL_PRESCRIBED, SIG_ROWS),             # batched runs, vector envs, the optimizer
    ("dp5", MODEL_PRESCRIBED, SIG_DP5),               # flows from any phase (central differences)
    ("dp5", MODEL_VARIATIONAL, SIG_DP5),              # Floquet, orbit shooting
    ("wingbeats", MODEL_VARIATIONAL, SIG_WINGBEATS),  # Simulator.run(model="variational")
    ("dp5", MODEL_VARIATIONAL_PLAIN, SIG_DP5),        # without saltation (what the saltation is worth)
    ("wingbeats", MODEL_PASSIVE, SIG_WINGBEATS),      # flapgym passive, the passive orbit
    ("wingbeats", MODEL_FREE, SIG_WINGBEATS),         # the free thorax (flapgym simulate --body free)
    ("rows", MODEL_FREE, SIG_ROWS),                   # free-thorax batches
    ("dp5", MODEL_FREE, SIG_DP5),                     # free-flight Floquet (central differences), orbits
    ("wingbeats", MODEL_FREE_PASSIVE, SIG_WINGBEATS),  # free thorax, passive abdomen (simulate --body free --passive-abdomen)
    ("dp5", MODEL_FREE_PASSIVE, SIG_DP5),              # its Floquet (14 coordinates) and orbits
)


def _functions():
    """entry kind -> (model code -> the Python function to compile): the just-in-time
    entries' own functions, the model code fixed in each."""
    from flapgym.sim import core, integrate

    # the same function as the parallel entry, compiled without threads: prange is range
    run_rows = njit(nogil=True, error_model="numpy")(core._run_rows.py_func)

    def rows(code):
        def rows(kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
                 w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals):
            run_rows(code, kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
                     w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals)
        return rows

    return {
        "wingbeats": lambda code: core._entries(code)[0].py_func,
        "rows": rows,
        "dp5": lambda code: integrate._dp5_entry(code).py_func,
    }


def build(out_dir: str, *, verbose: bool = False, entries=ENTRIES) -> str:
    """Compile the extension module with ``entries`` into ``out_dir`` (its package folder,
    ``.../flapgym/sim``); returns the file written. Imports numba's AOT compiler, so it runs
    in its own process (setup.py starts it) with ``NUMBA_CACHE_DIR`` pointed at a scratch
    folder."""
    import numba.pycc.compiler as pycc_compiler
    from numba.core.compiler import Flags
    from numba.pycc import CC

    class _NoGILFlags(Flags):
        """numba.pycc compiles its wrappers with the GIL held; release it, as the
        just-in-time entries' ``nogil=True`` does, so that row chunks run in parallel."""

        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.release_gil = True

    pycc_compiler.Flags = _NoGILFlags
    from flapgym.sim import _compile

    _compile._state["shown"] = True  # the first-use notice is not for the build

    fns = _functions()
    stamp_value = _aot.source_stamp()
    host_value = _aot.host_stamp()

    def stamp():
        return stamp_value

    def host():
        return host_value

    cc = CC(_aot.MODULE.rpartition(".")[2])
    cc.output_dir = out_dir
    cc.target_cpu = "host"  # as the just-in-time path: built where it is installed
    cc.verbose = verbose
    names = set()
    for kind, code, sig in entries:
        name = _aot.export_name(kind, code)
        if name in names:
            raise ValueError(f"ENTRIES lists {name} twice")
        names.add(name)
        cc.export(name, sig)(fns[kind](code))
    cc.export("stamp", types.int64())(stamp)
    cc.export("host", types.int64())(host)
    cc.compile()
    out = [p for p in Path(out_dir).glob(_aot.MODULE.rpartition(".")[2] + ".*") if p.suffix in (".so", ".pyd")]
    if not out:
        raise RuntimeError(f"numba.pycc wrote no extension module into {out_dir}")
    return str(out[0])


def main(argv: list[str] | None = None) -> int:
    import argparse
    import tempfile
    import time

    ap = argparse.ArgumentParser(prog="python -m flapgym.sim._aot",
                                 description="Compile the simulator's kernels ahead of time.")
    ap.add_argument("--out", default=str(Path(_aot.__file__).resolve().parent),
                    help="folder for the module (default: this package's)")
    ap.add_argument("--verbose", action="store_true")
    a = ap.parse_args(argv)
    os.environ["FLAPGYM_AOT"] = "0"  # never load (and so map) the module this run replaces
    scratch = None
    if "NUMBA_CACHE_DIR" not in os.environ:
        # the just-in-time compiles the build makes on the way go to scratch, not the tree
        scratch = tempfile.mkdtemp(prefix="flapgym-aot-build-")
        os.environ["NUMBA_CACHE_DIR"] = scratch
    from numba.core import config

    config.reload_config()  # numba read the environment when this module imported it
    t0 = time.process_time()
    try:
        path = build(a.out, verbose=a.verbose)
    finally:
        if scratch is not None:
            import shutil

            shutil.rmtree(scratch, ignore_errors=True)
    print(f"flapgym: compiled the simulator's kernels ahead of time ({len(ENTRIES)} entries) in "
          f"{time.process_time() - t0:.0f} s CPU -> {path}", file=sys.stderr, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
