import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session", autouse=True)
def compiled_from_the_cache():
    """Fill numba's compile cache (``flapgym warmup``, in a subprocess) before any test runs,
    so that every test process loads the simulator's kernels from the cache.

    A kernel compiled in the process that runs it and the same kernel loaded from the cache
    can differ in the last bits (docs/performance.md, "Developing flapgym"). With two xdist workers
    sharing one cache, one worker could load the single-row entry that the other had just
    written while compiling the batched one itself, and the bit-for-bit comparisons between
    the two paths failed on a clean clone. Loading both from the cache makes them agree;
    with a full cache this takes a few seconds. The kernels compiled ahead of time at install
    load from their module instead. Without the module (``FLAPGYM_AOT=0``) the plain variational
    equation (no saltation), which one test compares with, is left to that test: each xdist
    worker runs this fixture, and both compiling it here would cost each a minute and a half."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    subprocess.run([sys.executable, "-m", "flapgym", "warmup", "--only", "prescribed", "batch", "variational",
                    "passive"], check=True, env=env, capture_output=True)


@pytest.fixture(scope="session")
def monarch():
    import flapgym

    return flapgym.load_insect("monarch")
