"""Behaviour is unchanged by refactoring: today's numbers equal the recorded goldens.

``tests/goldens/*.json`` were recorded by ``benchmarks/goldens.py record`` from the tree
before the simulator-entry/task redesign (rel 1e-9). Every registered env id's seeded
rollout (observations, rewards, flags, J and every reward term, single and batched), the
shipped gaits' simulations and the Floquet figures must come out the same. The optimizer
and report categories are slow and live under ``-m slow``.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GOLDENS = Path(__file__).resolve().parent / "goldens"


def _goldens_module():
    spec = importlib.util.spec_from_file_location("flapgym_goldens", ROOT / "benchmarks" / "goldens.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


G = _goldens_module()


def _check(category: str) -> None:
    path = GOLDENS / f"{category}.json"
    old = json.loads(path.read_text())
    new = json.loads(json.dumps(G.record(category)))
    d = G.diff(old, new)
    assert not d, f"{category}: {len(d)} numbers changed, first: " + "; ".join(d[:5])


@pytest.mark.parametrize("category", G.FAST)
def test_fast_goldens_unchanged(category):
    _check(category)


@pytest.mark.slow
@pytest.mark.parametrize("category", G.SLOW)
def test_slow_goldens_unchanged(category):
    _check(category)


def test_diff_detects_a_change():
    assert G.diff({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 * (1 + 1e-12)]}) == []
    assert G.diff({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 * (1 + 1e-8)]})
    assert G.diff({"a": 1}, {"b": 1})
    assert G.diff({"t": True}, {"t": False})
