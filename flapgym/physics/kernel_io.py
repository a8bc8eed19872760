"""How arrays are handed to the compiled kernels from Python.

numba compiles one specialisation per argument type, and a writable and a read-only array,
or a C-contiguous and a strided one, are different types: each flavour a caller passes
compiles the kernel (and everything it calls) again, and numba then reuses whichever
compatible version a process compiled first, which vectorise differently (last-bit
differences that depend on call order). Every Python-side call passes its arrays through
:func:`kernel_input`, so each kernel exists in one version.
"""

from __future__ import annotations

import numpy as np

__all__ = ["read_only", "kernel_input"]


def read_only(a: np.ndarray) -> np.ndarray:
    """``a`` itself if read-only, else a read-only view of it (no copy): the kernels are
    compiled for read-only ``ins`` only, so a writable copy does not compile them again."""
    if not a.flags.writeable:
        return a
    v = a.view()
    v.setflags(write=False)
    return v


def kernel_input(a) -> np.ndarray:
    """An input array as the kernels are compiled for it: C-contiguous float64, read-only."""
    return read_only(np.ascontiguousarray(a, dtype=np.float64))
