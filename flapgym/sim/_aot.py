"""Ahead-of-time compiled kernels: the loader (the build is :mod:`flapgym.sim._aot_build`).

numba compiles the simulator on first use, which takes 30-60 s of CPU per model with an empty
cache (every fresh container, CI job or read-only install pays it). Installing flapgym
(``pip install .`` or ``pip install -e .``) therefore also compiles the entries that the
prescribed, variational (Floquet) and passive-abdomen models' simulations go through into a
native extension module, ``flapgym/sim/_kernels_aot*.so``, with numba's ahead-of-time compiler
(``numba.pycc``, for this machine's CPU). Which entries, for which model, with which argument
types, is one table, :data:`flapgym.sim._aot_build.ENTRIES`. It is the same source compiled by
the same LLVM: the results equal the just-in-time kernels loaded from numba's cache bit for
bit, and every golden holds (tests/sim/test_aot.py; a kernel compiled in the running process
can differ from its own cached version in the last bits).

This module is a leaf of :mod:`flapgym.sim` (it imports none of the simulator's modules): the
callers ask it for an entry by kind and model code, :func:`entry`, and get the compiled
function or None (then they compile just in time). :func:`load` hands the module out when

- it was built from exactly the sources of this tree (a stamp of the kernel sources is
  compiled into it: an edited kernel falls back to just-in-time compilation, with a line
  saying why, instead of running stale code),
- it was built for this machine's CPU (its name and features, as LLVM reports them, are
  stamped in too: a venv on a shared file system, built on a newer CPU, would otherwise run
  instructions an older one lacks; numba's own cache keys on the same), and
- ``FLAPGYM_AOT`` is not ``0`` (set it to force the just-in-time path).

Build: ``python -m flapgym.sim._aot --out DIR`` (setup.py runs it; ``FLAPGYM_BUILD_AOT=0``
skips it, and a failed build leaves the just-in-time path, with a warning in the build log).
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

__all__ = ["MODULE", "SOURCES", "source_stamp", "host_stamp", "load", "status", "entry", "export_name"]

#: the extension module's import name
MODULE = "flapgym.sim._kernels_aot"
_HERE = Path(__file__).resolve().parent
#: the sources the compiled kernels are made of (any edit there makes the module stale):
#: every module of flapgym.physics, the driver, integrator and model hooks, this loader and
#: the build with its table of entries
SOURCES = (*sorted((_HERE.parent / "physics").glob("*.py")),
           *(_HERE / n for n in ("core.py", "integrate.py", "models.py", "_aot.py", "_aot_build.py")))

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


def export_name(kind: str, model: int) -> str:
    """The module's name for entry ``kind`` (``"wingbeats"``, ``"rows"``, ``"dp5"``) compiled
    for model code ``model``."""
    return f"{kind}_{int(model)}"


def entry(kind: str, model: int):
    """The compiled entry ``kind`` for ``model``, or None when the module is not in use (see
    :func:`status`) or has no such entry (the caller then compiles it just in time)."""
    mod = load()
    return None if mod is None else getattr(mod, export_name(kind, model), None)


if __name__ == "__main__":  # `python -m flapgym.sim._aot`: the build (kept under its old command)
    from flapgym.sim._aot_build import main

    sys.exit(main())
