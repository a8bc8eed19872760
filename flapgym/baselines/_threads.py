"""Run a block with single-threaded OpenBLAS, so results do not depend on the backend.

OpenBLAS splits some reductions across threads, and the rounding then depends on the
thread count: Ray workers run with OMP_NUM_THREADS=1, a plain process with all cores,
and a multistart that amplifies last-digit differences would find different gaits. Every
start runs under :func:`single_thread_blas` so the same seed gives the same gait on any
backend and worker count. Linux: the loaded OpenBLAS copies are found in /proc/self/maps
(elsewhere this is a no-op).
"""

from __future__ import annotations

import contextlib
import ctypes
import os
from typing import Iterator

__all__ = ["single_thread_blas"]

_SYMBOLS = (
    ("scipy_openblas_get_num_threads64_", "scipy_openblas_set_num_threads64_"),
    ("scipy_openblas_get_num_threads", "scipy_openblas_set_num_threads"),
    ("openblas_get_num_threads64_", "openblas_set_num_threads64_"),
    ("openblas_get_num_threads", "openblas_set_num_threads"),
)


def _controls() -> list[tuple[object, object]]:
    out = []
    try:
        with open("/proc/self/maps") as fh:
            paths = {line.split()[-1] for line in fh if "openblas" in os.path.basename(line.split()[-1]).lower()}
    except OSError:
        return out
    for p in sorted(paths):
        try:
            lib = ctypes.CDLL(p)
        except OSError:
            continue
        for g, s in _SYMBOLS:
            if hasattr(lib, g) and hasattr(lib, s):
                out.append((getattr(lib, g), getattr(lib, s)))
                break
    return out


@contextlib.contextmanager
def single_thread_blas() -> Iterator[None]:
    ctl = _controls()
    saved = []
    for get, set_ in ctl:
        try:
            saved.append((set_, int(get())))
            set_(1)
        except Exception:  # noqa: BLE001 - best effort
            pass
    try:
        yield
    finally:
        for set_, n in saved:
            try:
                set_(n)
            except Exception:  # noqa: BLE001
                pass
