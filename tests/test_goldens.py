"""Behaviour is unchanged by refactoring: today's numbers equal the recorded goldens.

``tests/goldens/*.json`` were recorded by ``benchmarks/goldens.py record`` from the tree
before the simulator-entry/task redesign (rel 1e-9). Every registered env id's seeded
rollout (observations, rewards, flags, J and every reward term, single and batched), the
shipped gaits' simulations and the Floquet figures must come out the same. The optimizer
and report categories are slow and live under ``-m slow``.

Each category is recorded in a fresh interpreter: numba reuses an already-loaded compiled
specialisation for a compatible argument type (a read-only array passed where a writable
one was compiled first, say), so inside one long pytest process the order of earlier tests
could pick other machine code and move central-difference Floquet figures at 1e-7.

And each records from the compile cache: a kernel compiled in the process that runs it and
the same kernel loaded from numba's cache can differ in the last bits (measured
2026-12-16: the monarch climb's end state and the passive abdomen's, a few ulp, which
the passive orbit's Newton iteration and the central-difference Floquet exponents amplify
to 1e-5). The goldens were recorded from cached kernels; ``tests/conftest.py`` runs
``flapgym warmup`` (a no-op when the cache is already full) before any test.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from _scripts import load_script

ROOT = Path(__file__).resolve().parent.parent
GOLDENS = Path(__file__).resolve().parent / "goldens"


def _goldens_module():
    return load_script("benchmarks/goldens.py", "flapgym_goldens")


G = _goldens_module()


def _check(category: str, tmp_path: Path) -> None:
    path = GOLDENS / f"{category}.json"
    old = json.loads(path.read_text())
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "goldens.py"), "record", "--out", str(tmp_path),
                    "--only", category], check=True, env=env, capture_output=True)
    new = json.loads((tmp_path / f"{category}.json").read_text())
    d = G.diff(old, new, rtol=G.host_rtol())
    assert not d, f"{category}: {len(d)} numbers changed (rtol {G.host_rtol():g}), first: " + "; ".join(d[:5])


# The envs category is compared by tests/envs/test_goldens_semantics.py: issue 18 asked for
# SyncVectorEnv's info semantics and a new info["is_success"], and that test accepts exactly
# those differences and checks every number else (and the moved step infos) against this file.
@pytest.mark.parametrize("category", [c for c in G.FAST if c != "envs"])
def test_fast_goldens_unchanged(category, tmp_path):
    _check(category, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("category", G.SLOW)
def test_slow_goldens_unchanged(category, tmp_path):
    _check(category, tmp_path)


def test_host_tolerance_is_one_of_the_two():
    assert G.host_rtol() in (G.RTOL, G.CROSS_ISA_RTOL)
    assert G.diff({"a": 1.0}, {"a": 1.0 + 5e-8}, rtol=G.CROSS_ISA_RTOL) == []
    assert G.diff({"a": 1.0}, {"a": 1.0 + 5e-7}, rtol=G.CROSS_ISA_RTOL)


def test_diff_detects_a_change():
    assert G.diff({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 * (1 + 1e-12)]}) == []
    assert G.diff({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 * (1 + 1e-8)]})
    assert G.diff({"a": 1}, {"b": 1})
    assert G.diff({"t": True}, {"t": False})
    # central-difference figures carry their own (documented) tolerance, nothing else does
    assert G.diff({"x fd": {"m": 1.0}}, {"x fd": {"m": 1.0 + 1e-5}}) == []
    assert G.diff({"x fd": {"m": 1.0}}, {"x fd": {"m": 1.0 + 1e-3}})
    assert G.diff({"x": {"m": 1.0}}, {"x": {"m": 1.0 + 1e-7}})
    # the passive orbit is a central-difference entry; its Newton path is not compared there
    po = {"passive orbit hover": {"iterations": 4, "residual_history": [1e-3, 1e-11], "moduli": [0.5]}}
    moved = {"passive orbit hover": {"iterations": 3, "residual_history": [1e-3], "moduli": [0.5 * (1 + 1e-5)]}}
    assert G.diff(po, moved) == []
    assert G.diff(po, {"passive orbit hover": {**moved["passive orbit hover"], "moduli": [0.5 * 1.001]}})
    assert G.diff({"orbit": {"iterations": 4}}, {"orbit": {"iterations": 3}})
