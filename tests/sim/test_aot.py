"""The ahead-of-time kernels (flapgym/sim/_aot.py, the table in flapgym/sim/_aot_build.py): built
by the install, current, used by the simulator for every model the table lists, and equal to the
just-in-time path, on one gait, on row batches split over threads, and on flows from any phase.

Equal bit for bit to the just-in-time kernels loaded from numba's cache (the goldens, recorded
from cached kernels, hold on the ahead-of-time path). A kernel compiled in the running process
can differ from its own cached version in the last bits (README, Developing flapgym; here the
monarch climb's flow at rel 1e-11 took 2411 right-hand sides compiled in the process, 2317 from
the cache and ahead of time), so the comparisons fill the cache in a subprocess first
(``FLAPGYM_AOT=0 flapgym warmup``: every model just in time, minutes of CPU; slow tests) and
then load the just-in-time kernels from it."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numba
import numpy as np
import pytest
from numba import typeof
from numba.core.typing.typeof import Purpose

import flapgym
from flapgym.physics import layout as L
from flapgym.sim import _aot, _aot_build, core, integrate
from flapgym.sim.models import MODEL_PASSIVE, MODEL_PRESCRIBED, MODEL_VARIATIONAL, MODEL_VARIATIONAL_PLAIN
from flapgym.sim.simulate import Simulator

_BUILT_OFF = os.environ.get("FLAPGYM_AOT", "1") == "0" or os.environ.get("FLAPGYM_BUILD_AOT", "1") == "0"


def _in_use(kind, code):
    """The function the simulator calls for entry ``kind`` of model ``code``."""
    if kind == "dp5":
        return integrate._DP5_ENTRY[code]
    f = core._ENTRY[code][0 if kind == "wingbeats" else 1]
    return getattr(f, "aot", f)  # the N-gait entry is spread over threads by a wrapper


def test_install_built_the_module_and_it_is_in_use():
    """The README's install compiles it; then every entry of the table runs through it."""
    if _BUILT_OFF:
        pytest.skip("FLAPGYM_AOT=0 or FLAPGYM_BUILD_AOT=0 in the environment")
    mod = _aot.load()
    assert mod is not None, _aot.status()
    assert mod.stamp() == _aot.source_stamp()
    assert mod.host() == _aot.host_stamp()
    for kind, code, _ in _aot_build.ENTRIES:
        fn = _aot.entry(kind, code)
        assert fn is not None and fn is getattr(mod, _aot.export_name(kind, code)), (kind, code)
        assert _in_use(kind, code) is fn, (kind, code)


def test_the_table_routes_any_model(monkeypatch):
    """An entry the module has (here a stand-in module) is what the callers use for that
    model; one it lacks is compiled just in time. A new model's rows need nothing more."""

    class Fake:
        @staticmethod
        def wingbeats_3(*a):
            pass

        @staticmethod
        def dp5_1(*a):
            pass

    monkeypatch.setattr(_aot, "load", lambda: Fake)
    one, rows = core._entry(MODEL_PASSIVE)
    assert one is Fake.wingbeats_3
    assert rows.py_func.__name__ == "rows"  # just in time: the module has no rows_3
    assert integrate._dp5_compiled(MODEL_VARIATIONAL) is Fake.dp5_1
    assert integrate._dp5_compiled(MODEL_PRESCRIBED).py_func.__name__ == "entry"
    monkeypatch.setattr(Fake, "rows_3", staticmethod(lambda *a: None), raising=False)
    assert core._entry(MODEL_PASSIVE)[1].aot is Fake.rows_3


def test_the_table_lists_each_entry_once_with_its_kinds_signature():
    sigs = {"wingbeats": _aot_build.SIG_WINGBEATS, "rows": _aot_build.SIG_ROWS, "dp5": _aot_build.SIG_DP5}
    names = [_aot.export_name(k, c) for k, c, _ in _aot_build.ENTRIES]
    assert len(names) == len(set(names))
    for kind, code, sig in _aot_build.ENTRIES:
        assert sig is sigs[kind], (kind, code)
    assert {(k, c) for k, c, _ in _aot_build.ENTRIES} >= {
        ("wingbeats", MODEL_PRESCRIBED), ("rows", MODEL_PRESCRIBED), ("dp5", MODEL_VARIATIONAL),
        ("wingbeats", MODEL_PASSIVE)}


class _Got(Exception):
    pass


def _passive_start(g):
    kin = g.kin()
    kin[L.K_SPRING_K] = 1e-4
    return kin, np.r_[0.0, 0.0, 0.0, g.v0, 0.0, 0.0]


def test_signatures_are_the_types_the_simulator_passes(monkeypatch):
    """The module was compiled for exactly the argument types Simulator.run and Simulator.flow
    hand the entries (an array of another layout would be misread, not converted)."""
    seen = {}

    def recorder(kind):
        def f(*args):
            seen.setdefault(kind, set()).add(tuple(typeof(a, Purpose.argument) for a in args))
            raise _Got

        return f

    for code in (MODEL_PRESCRIBED, MODEL_PASSIVE, MODEL_VARIATIONAL):
        monkeypatch.setitem(core._ENTRY, code, (recorder("wingbeats"), recorder("rows")))
    for code in (MODEL_PRESCRIBED, MODEL_VARIATIONAL, MODEL_VARIATIONAL_PLAIN):
        monkeypatch.setitem(integrate._DP5_ENTRY, code, recorder("dp5"))
    g = flapgym.load_gait("monarch-hover")
    kin, y0 = g.kin(), np.array([0.0, 0.0, 0.0, *g.v0])
    pkin, py0 = _passive_start(g)
    z0 = np.r_[y0, np.eye(6).ravel()]
    sim = Simulator("monarch")
    for call in (lambda: sim.run(kin, y0, n_samples=11), lambda: sim.run(kin, y0, n_samples=11, outputs=True),
                 lambda: sim.run(np.tile(kin, (3, 1)), np.tile(y0, (3, 1)), n_samples=11),
                 lambda: sim.run(np.tile(kin, (3, 1)), np.tile(y0, (3, 1)), n_samples=11, outputs=True),
                 lambda: sim.run(pkin, py0, n_samples=11, model="passive"),
                 lambda: sim.flow(kin, y0, 0.01, 0.05), lambda: sim.flow(kin, y0, 0.0, 0.05, t_eval=[0.0, 0.05]),
                 lambda: sim.flow(kin, z0, 0.0, 0.05, model="variational"),
                 lambda: sim.flow(kin, z0, 0.0, 0.05, model="variational-plain"),
                 lambda: sim.run(kin, z0, n_samples=11, model="variational")):
        with pytest.raises(_Got):
            call()
    sigs = {"wingbeats": _aot_build.SIG_WINGBEATS, "rows": _aot_build.SIG_ROWS, "dp5": _aot_build.SIG_DP5}
    for kind, got in seen.items():
        assert got == {sigs[kind].args}, kind
    assert set(seen) == set(sigs)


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
    """A module with numba kernels (or the build that compiles them) that the stamp missed
    would let stale code run."""
    stamped = {p.resolve() for p in _aot.SOURCES}
    root = os.path.dirname(flapgym.__file__)
    for sub in ("sim", "physics"):
        for name in os.listdir(os.path.join(root, sub)):
            p = os.path.join(root, sub, name)
            if name.endswith(".py") and "njit" in Path(p).read_text(encoding="utf-8"):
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
    """Equal bit for bit (NaN where NaN)."""
    np.testing.assert_array_equal(np.asarray(a, float), np.asarray(b, float), err_msg=what)


@pytest.fixture(scope="module")
def jit_cached():
    """The just-in-time kernels of every model compiled into this process's cache by another
    process, so that the comparisons load them from the cache as a user's second run would."""
    if _aot.load() is None:
        pytest.skip(f"ahead-of-time kernels not in use: {_aot.status()}")
    root = os.path.dirname(os.path.dirname(flapgym.__file__))
    env = dict(os.environ, FLAPGYM_AOT="0", PYTHONPATH=os.pathsep.join([root, os.environ.get("PYTHONPATH", "")]))
    subprocess.run([sys.executable, "-m", "flapgym", "warmup"], check=True, env=env, capture_output=True,
                   timeout=3600)
    return _aot.load()


@pytest.mark.slow  # the just-in-time kernels of every model are compiled for the comparison
@pytest.mark.parametrize("outputs", [False, True])
def test_aot_equals_jit(monkeypatch, jit_cached, outputs):
    mod = jit_cached
    jit = core._entries(MODEL_PRESCRIBED)
    sim = Simulator("monarch")
    gaits = _gaits(5)
    kins = np.array([k for k, _ in gaits])
    y0s = np.array([y for _, y in gaits])
    res = {}
    aot = (mod.wingbeats_0, core._threaded_rows(mod.rows_0))
    for name, entry in (("aot", aot), ("jit", jit)):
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
        _same_run(a, b, outputs)
    assert np.isfinite(res["aot"][1].J).all()


def _same_run(a, b, outputs):
    np.testing.assert_array_equal(a.status, b.status)
    np.testing.assert_array_equal(a.nfev, b.nfev)
    for key in ("J", "x_T", "v_T", "y_T", "energy_integral", "torque_integral", "mean_power"):
        _close(getattr(a, key), getattr(b, key), key)
    if outputs:
        _close(a.outputs, b.outputs, "outputs")
        _close(a.y, b.y, "y")


@pytest.mark.slow
def test_aot_equals_jit_passive(monkeypatch, jit_cached):
    mod = jit_cached
    g = flapgym.load_gait("monarch-hover")
    kin, y0 = _passive_start(g)
    sim = Simulator("monarch")
    res = {}
    for name, one in (("aot", mod.wingbeats_3), ("jit", core._entries(MODEL_PASSIVE)[0])):
        monkeypatch.setitem(core._ENTRY, MODEL_PASSIVE, (one, core._ENTRY[MODEL_PASSIVE][1]))
        res[name] = sim.run(kin, y0, n_samples=101, periods=3, outputs=True, model="passive")
    _same_run(res["aot"], res["jit"], True)
    assert res["aot"].ok[0] and np.ptp(res["aot"].y[0, :, 6]) > 0  # the abdomen moved


@pytest.mark.slow
def test_aot_equals_jit_variational_run(monkeypatch, jit_cached):
    """``Simulator.run(model="variational")``: the orbit and the fundamental matrix at T."""
    mod = jit_cached
    g = flapgym.load_gait("monarch-hover")
    z0 = np.r_[0.0, 0.0, 0.0, g.v0, np.eye(6).ravel()]
    sim = Simulator("monarch", rtol=1e-10)
    res = {}
    for name, one in (("aot", mod.wingbeats_1), ("jit", core._entries(MODEL_VARIATIONAL)[0])):
        monkeypatch.setitem(core._ENTRY, MODEL_VARIATIONAL, (one, core._ENTRY[MODEL_VARIATIONAL][1]))
        res[name] = sim.run(g.kin(), z0, n_samples=11, model="variational", outputs=True)
    np.testing.assert_array_equal(res["aot"].nfev, res["jit"].nfev)
    _close(res["aot"].y_T, res["jit"].y_T, "y_T")
    _close(res["aot"].y, res["jit"].y, "y")


@pytest.mark.slow
@pytest.mark.parametrize("code", [MODEL_PRESCRIBED, MODEL_VARIATIONAL, MODEL_VARIATIONAL_PLAIN])
def test_aot_flow_equals_jit(monkeypatch, jit_cached, code):
    """``Simulator.flow`` (Floquet, shooting, central differences) from mid-wingbeat, with the
    dense output, at the Floquet evaluator's tolerance."""
    mod = jit_cached
    g = flapgym.load_gait("monarch-climb")
    T = 1.0 / g.f
    y0 = np.array([0.0, 0.0, 0.0, *g.v0])
    model = "prescribed"
    if code != MODEL_PRESCRIBED:
        y0, model = np.r_[y0, np.eye(6).ravel()], "variational" if code == MODEL_VARIATIONAL else "variational-plain"
    sim = Simulator("monarch", rtol=1e-11)
    te = 0.3 * T + T * np.linspace(0.0, 1.0, 7)
    res = {}
    for name, fn in (("aot", getattr(mod, _aot.export_name("dp5", code))), ("jit", integrate._dp5_entry(code))):
        monkeypatch.setitem(integrate._DP5_ENTRY, code, fn)
        res[name] = sim.flow(g.kin(), y0, 0.3 * T, T, model=model, t_eval=te)
    (sa, ya, ea, na), (sb, yb, eb, nb) = res["aot"], res["jit"]
    assert sa == sb == 0 and na == nb
    _close(ya, yb, "y_end")
    _close(ea, eb, "y_eval")
