"""``flapgym warmup``: compile every simulator kernel now and say where the cache lives."""

from __future__ import annotations

import argparse
import time

__all__ = ["register", "run"]

_GROUPS = ("prescribed", "batch", "variational", "variational-plain", "passive", "free", "free-passive")  # flapgym.sim.warmup.GROUPS


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "warmup", help="compile the simulator's kernels ahead of time (for container images and CI caches)",
        description="Compile (or load from the compile cache) every kernel of the simulator: the prescribed "
                    "model (single and batched paths, used by simulate and the envs), the variational model "
                    "(Floquet), the passive abdomen and the free thorax. The compiled code is cached on disk in NUMBA_CACHE_DIR "
                    "if set, else in __pycache__ folders beside flapgym's sources; later processes load it "
                    "instead of compiling. Point NUMBA_CACHE_DIR at a writable folder for a read-only install. "
                    "The entries of the prescribed, variational and passive models are compiled at install (ahead "
                    "of time, into flapgym/sim/_kernels_aot*.so): this command says whether they are in use, "
                    "and compiles only what they do not cover.")
    p.add_argument("--only", nargs="+", choices=_GROUPS, default=list(_GROUPS), metavar="GROUP",
                   help=f"kernel groups to compile (default all: {', '.join(_GROUPS)})")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from flapgym.sim import _aot
    from flapgym.sim._compile import cache_dir
    from flapgym.sim.warmup import warmup

    t0 = time.process_time()
    print(f"flapgym warmup: compile cache: {cache_dir()}")
    print(f"  kernels compiled at install: {_aot.status()}")
    took = warmup(tuple(args.only), verbose=False)
    for name, s in took.items():
        print(f"  {name:12s} {s:7.1f} s CPU")
    print(f"done: {time.process_time() - t0:.1f} s CPU in total; later runs load the kernels from {cache_dir()}")
    return 0
