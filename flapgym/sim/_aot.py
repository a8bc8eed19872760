"""Ahead-of-time compiled kernels: the prescribed model's wingbeat driver, built at install.

numba compiles the simulator on first use, which takes 30-60 s of CPU with an empty cache
(every fresh container, CI job or read-only install pays it). Installing flapgym
(``pip install .`` or ``pip install -e .``) therefore also compiles the two entries every
simulation of the prescribed model goes through, :func:`flapgym.sim.core._run_wingbeats`
(one gait) and :func:`flapgym.sim.core._run_rows` (N gaits), into a native extension
module, ``flapgym/sim/_kernels_aot*.so``, with numba's ahead-of-time compiler
(``numba.pycc``, for this machine's CPU). It is the same source compiled by the same
LLVM: the results equal the just-in-time kernels loaded from numba's cache bit for bit, and
every golden holds (tests/sim/test_aot.py; a kernel compiled in the running process can
differ from its own cached version in the last bits).

At run time :func:`load` hands the module to :mod:`flapgym.sim.core` when

- it was built from exactly the sources of this tree (a stamp of the kernel sources is
  compiled into it: an edited kernel falls back to just-in-time compilation, with a line
  saying why, instead of running stale code),
- it was built for this machine's CPU (its name and features, as LLVM reports them, are
  stamped in too: a venv on a shared file system, built on a newer CPU, would otherwise run
  instructions an older one lacks; numba's own cache keys on the same), and
- ``FLAPGYM_AOT`` is not ``0`` (set it to force the just-in-time path).

The variational and passive models (Floquet, passive abdomen) stay just-in-time: they
would double the install's compile time for paths a first use seldom takes.

The N-gait entry is compiled serially (numba's AOT compiler has no ``parallel=True``);
:func:`flapgym.sim.core.run_rows` spreads its rows over ``numba.get_num_threads()`` threads
(the compiled code runs without the GIL), as the just-in-time ``prange`` does.

Build: ``python -m flapgym.sim._aot --out DIR`` (setup.py runs it; ``FLAPGYM_BUILD_AOT=0``
skips it, and a failed build leaves the just-in-time path, with a warning in the build log).
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

__all__ = ["MODULE", "source_stamp", "host_stamp", "load", "status", "build"]

#: the extension module's import name
MODULE = "flapgym.sim._kernels_aot"
_HERE = Path(__file__).resolve().parent
#: the sources the compiled kernels are made of (any edit there makes the module stale):
#: every module of flapgym.physics, the driver, integrator and model hooks, and this build
SOURCES = (*sorted((_HERE.parent / "physics").glob("*.py")),
           *(_HERE / n for n in ("core.py", "integrate.py", "models.py", "_aot.py")))

_state: dict = {"loaded": False, "module": None, "reason": ""}


def source_stamp() -> int:
    """A 60-bit hash of the kernel sources (:data:`SOURCES`)."""
    h = hashlib.sha256()
    for p in SOURCES:
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return int(h.hexdigest()[:15], 16)


def host_stamp() -> int:
    """A 60-bit hash of this machine's CPU name and features as LLVM reports them (what the
    module is compiled for with ``target_cpu = "host"``)."""
    import llvmlite.binding as ll

    h = hashlib.sha256(f"{ll.get_host_cpu_name()}|{ll.get_host_cpu_features().flatten()}".encode())
    return int(h.hexdigest()[:15], 16)


def load():
    """The ahead-of-time module if it is there, current and enabled, else None (see
    :func:`status` for why). Checked once per process."""
    if _state["loaded"]:
        return _state["module"]
    _state["loaded"] = True
    if os.environ.get("FLAPGYM_AOT", "1").strip() == "0":
        _state["reason"] = "disabled by FLAPGYM_AOT=0"
        return None
    try:
        from flapgym.sim import _kernels_aot as mod  # type: ignore[attr-defined]
    except ImportError:
        _state["reason"] = "not built (install flapgym with pip to build it)"
        return None
    if mod.stamp() != source_stamp():
        _state["reason"] = (f"built from other sources than this tree's ({mod.__file__}); "
                            "rebuild it with `pip install -e .` or `python -m flapgym.sim._aot`")
        return None
    if mod.host() != host_stamp():
        _state["reason"] = (f"built for another CPU than this machine's ({mod.__file__}); "
                            "rebuild it here with `pip install .` or `python -m flapgym.sim._aot`")
        return None
    _state["module"] = mod
    _state["reason"] = f"in use ({mod.__file__})"
    return mod


def status() -> str:
    """One line: whether the ahead-of-time kernels are in use, and if not, why."""
    load()
    return _state["reason"]


def _signatures():
    """The entries' argument types, exactly as :mod:`flapgym.sim.core` passes them: inputs
    C-contiguous read-only float64 (:func:`flapgym.physics.kernel_io.kernel_input`),
    outputs C-contiguous writable float64 (tests/sim/test_aot.py checks that they are the
    types the just-in-time path records)."""
    from numba import types

    def ro(nd):
        return types.Array(types.float64, nd, "C", readonly=True)

    def rw(nd):
        return types.Array(types.float64, nd, "C")

    f8, i8, b1 = types.float64, types.int64, types.boolean
    wingbeats = (ro(1), ro(1), ro(1), f8, i8, i8, f8, ro(1), f8, i8, f8, f8, b1,
                 rw(1), rw(2), rw(2), rw(1), rw(1))
    rows = (ro(2), ro(1), ro(2), i8, i8, f8, ro(2), ro(1), i8, f8, f8, b1, b1,
            rw(2), rw(3), rw(3), rw(2), rw(2), rw(2))
    return types.void(*wingbeats), types.void(*rows)


def build(out_dir: str, *, verbose: bool = False) -> str:
    """Compile the extension module into ``out_dir`` (its package folder, ``.../flapgym/sim``);
    returns the file written. Imports numba's AOT compiler, so it runs in its own process
    (setup.py starts it) with ``NUMBA_CACHE_DIR`` pointed at a scratch folder."""
    import numba.pycc.compiler as pycc_compiler
    from numba import njit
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

    from flapgym.sim import core
    from flapgym.sim.models import MODEL_PRESCRIBED

    code = MODEL_PRESCRIBED
    # the one-gait entry is the just-in-time entry's own function
    wingbeats = core._entries(code)[0].py_func
    # the same function as the parallel entry, compiled without threads: prange is range
    run_rows = njit(nogil=True, error_model="numpy")(core._run_rows.py_func)
    stamp_value = source_stamp()
    host_value = host_stamp()

    def rows(kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
             w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals):
        run_rows(code, kins, ins, y0s, periods, n_samples, rtol, atols, h0s, max_steps,
                 w1, w2, want_outputs, keep, t_grids, y_grids, outss, y_ends, y_firsts, scals)

    def stamp():
        return stamp_value

    def host():
        return host_value

    sig_w, sig_r = _signatures()
    cc = CC(MODULE.rpartition(".")[2])
    cc.output_dir = out_dir
    cc.target_cpu = "host"  # as the just-in-time path: built where it is installed
    cc.verbose = verbose
    cc.export("wingbeats", sig_w)(wingbeats)
    cc.export("rows", sig_r)(rows)
    from numba import types

    cc.export("stamp", types.int64())(stamp)
    cc.export("host", types.int64())(host)
    cc.compile()
    out = [p for p in Path(out_dir).glob(MODULE.rpartition(".")[2] + ".*") if p.suffix in (".so", ".pyd")]
    if not out:
        raise RuntimeError(f"numba.pycc wrote no extension module into {out_dir}")
    return str(out[0])


def _main(argv: list[str] | None = None) -> int:
    import argparse
    import tempfile
    import time

    ap = argparse.ArgumentParser(prog="python -m flapgym.sim._aot",
                                 description="Compile the prescribed model's kernels ahead of time.")
    ap.add_argument("--out", default=str(_HERE), help="folder for the module (default: this package's)")
    ap.add_argument("--verbose", action="store_true")
    a = ap.parse_args(argv)
    os.environ["FLAPGYM_AOT"] = "0"  # never load (and so map) the module this run replaces
    scratch = None
    if "NUMBA_CACHE_DIR" not in os.environ:
        # the just-in-time compiles the build makes on the way go to scratch, not the tree
        scratch = tempfile.mkdtemp(prefix="flapgym-aot-build-")
        os.environ["NUMBA_CACHE_DIR"] = scratch
    t0 = time.process_time()
    try:
        path = build(a.out, verbose=a.verbose)
    finally:
        if scratch is not None:
            import shutil

            shutil.rmtree(scratch, ignore_errors=True)
    print(f"flapgym: compiled the prescribed model's kernels ahead of time in "
          f"{time.process_time() - t0:.0f} s CPU -> {path}", file=sys.stderr, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(_main())
