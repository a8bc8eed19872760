"""The ahead-of-time kernels (flapgym/sim/_aot.py): built by the install, current, and equal to
the just-in-time path, on one gait and on row batches split over threads.

Equal bit for bit to the just-in-time kernels loaded from numba's cache (the goldens, recorded
from cached kernels, hold on the ahead-of-time path); a kernel compiled in the running process
can differ from its own cached version in the last bits (README, Developing flapgym: seen for
the monarch climb), so against a cold cache the comparison allows rel 1e-12."""

from __future__ import annotations

import os

import numba
import numpy as np
import pytest
from numba import typeof
from numba.core.typing.typeof import Purpose

import flapgym
from flapgym.physics import layout as L
from flapgym.sim import _aot, core
from flapgym.sim.models import MODEL_PRESCRIBED
from flapgym.sim.simulate import Simulator

_BUILT_OFF = os.environ.get("FLAPGYM_AOT", "1") == "0" or os.environ.get("FLAPGYM_BUILD_AOT", "1") == "0"


def test_install_built_the_module_and_it_is_in_use():
    """The README's install compiles it; then the prescribed model runs through it."""
    if _BUILT_OFF:
        pytest.skip("FLAPGYM_AOT=0 or FLAPGYM_BUILD_AOT=0 in the environment")
    assert _aot.load() is not None, _aot.status()
    assert core._ENTRY[MODEL_PRESCRIBED][0] is _aot.load().wingbeats
    assert _aot.load().stamp() == _aot.source_stamp()
    assert _aot.load().host() == _aot.host_stamp()


class _Got(Exception):
    pass


def test_signatures_are_the_types_the_simulator_passes(monkeypatch):
    """The module was compiled for exactly the argument types Simulator.run hands the entries
    (an array of another layout would be misread, not converted)."""
    seen = {}

    def recorder(kind):
        def f(*args):
            seen[kind] = tuple(typeof(a, Purpose.argument) for a in args)
            raise _Got

        return f

    monkeypatch.setitem(core._ENTRY, MODEL_PRESCRIBED, (recorder("one"), recorder("rows")))
    g = flapgym.load_gait("monarch-hover")
    kin, y0 = g.kin(), np.array([0.0, 0.0, 0.0, *g.v0])
    sim = Simulator("monarch")
    for call in (lambda: sim.run(kin, y0, n_samples=11), lambda: sim.run(kin, y0, n_samples=11, outputs=True),
                 lambda: sim.run(np.tile(kin, (3, 1)), np.tile(y0, (3, 1)), n_samples=11),
                 lambda: sim.run(np.tile(kin, (3, 1)), np.tile(y0, (3, 1)), n_samples=11, outputs=True)):
        with pytest.raises(_Got):
            call()
    sig_one, sig_rows = _aot._signatures()
    assert seen["one"] == sig_one.args
    assert seen["rows"] == sig_rows.args


_real_stamp = _aot.source_stamp


def test_a_source_edit_or_another_cpu_keeps_the_module_out(monkeypatch):
    def fresh():
        monkeypatch.setattr(_aot, "_state", {"loaded": False, "module": None, "reason": ""})

    in_use = _aot.load() is not None
    fresh()
    monkeypatch.setattr(_aot, "source_stamp", lambda: -1)
    assert _aot.load() is None
    if in_use:
        assert "other sources" in _aot.status()
        fresh()
        monkeypatch.setattr(_aot, "source_stamp", _real_stamp)
        monkeypatch.setattr(_aot, "host_stamp", lambda: -2)
        assert _aot.load() is None and "another CPU" in _aot.status()
    fresh()
    monkeypatch.setenv("FLAPGYM_AOT", "0")
    assert _aot.load() is None and "FLAPGYM_AOT=0" in _aot.status()


def test_every_kernel_source_is_stamped():
    """A module with numba kernels that the stamp missed would let stale code run."""
    stamped = {p.resolve() for p in _aot.SOURCES}
    root = os.path.dirname(flapgym.__file__)
    for sub in ("sim", "physics"):
        for name in os.listdir(os.path.join(root, sub)):
            p = os.path.join(root, sub, name)
            if name.endswith(".py") and "@njit" in open(p, encoding="utf-8").read():
                assert os.path.realpath(p) in {str(s) for s in stamped}, name


def _gaits(n):
    rng = np.random.default_rng(7)
    out = []
    for name in ("monarch-hover", "monarch-climb"):
        g = flapgym.load_gait(name)
        out.append((g.kin(), np.array([0.0, 0.0, 0.0, *g.v0])))
    while len(out) < n:
        k, y = out[len(out) % 2]
        k = k.copy()
        k[L.K_F] *= 1 + rng.uniform(-0.05, 0.05)
        k[L.K_BETA] += rng.uniform(-0.05, 0.05)
        y = y.copy()
        y[3:6] += rng.normal(0, 0.05, 3)
        out.append((k, y))
    return out


def _close(a, b, what):
    """Equal to rel 1e-12 of the array's scale (a component near 0 of a vector of order 1 may
    differ in its last bits absolutely, not relatively)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * float(np.max(np.abs(b))) + 1e-300, err_msg=what)


@pytest.mark.parametrize("outputs", [False, True])
def test_aot_equals_jit(monkeypatch, outputs):
    mod = _aot.load()
    if mod is None:
        pytest.skip(f"ahead-of-time kernels not in use: {_aot.status()}")
    jit = core._entries(MODEL_PRESCRIBED)
    sim = Simulator("monarch")
    gaits = _gaits(5)
    kins = np.array([k for k, _ in gaits])
    y0s = np.array([y for _, y in gaits])
    res = {}
    for name, entry in (("aot", (mod.wingbeats, core._aot_rows)), ("jit", jit)):
        monkeypatch.setitem(core._ENTRY, MODEL_PRESCRIBED, entry)
        one = [sim.run(k, y, n_samples=101, outputs=outputs, periods=2) for k, y in gaits[:2]]
        prev = numba.get_num_threads()
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        try:
            rows = sim.run(kins, y0s, n_samples=101, outputs=outputs, periods=2)
        finally:
            numba.set_num_threads(prev)
        res[name] = (one, rows)
    for a, b in zip(res["aot"][0] + [res["aot"][1]], res["jit"][0] + [res["jit"][1]]):
        np.testing.assert_array_equal(a.status, b.status)
        np.testing.assert_array_equal(a.nfev, b.nfev)
        for key in ("J", "x_T", "v_T", "y_T", "energy_integral", "torque_integral", "mean_power"):
            _close(getattr(a, key), getattr(b, key), key)
        if outputs:
            _close(a.outputs, b.outputs, "outputs")
            _close(a.y, b.y, "y")
    assert np.isfinite(res["aot"][1].J).all()
