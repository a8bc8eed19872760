"""Every registered aerodynamic model: the compiled force, its NumPy form and its derivatives agree.

A model added by the recipe in docs/extending.md ("Add an aerodynamic model") is checked by
these tests without editing them: they run over :data:`flapgym.physics.aero.AERO_KINDS`.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import flapgym
from flapgym.errors import FlapgymValueError
from flapgym.model.insect import AeroModel
from flapgym.physics import layout as L
from flapgym.physics.aero import (
    AERO_KINDS, aero_kind, coefficient_slopes, coefficients, station_force, station_jacobian,
)
from flapgym.sim.simulate import pack_insect

# parameters for the models that take some (the hawkmoth's, paper Table 2)
_PARAMS = {"C_T": 1.678, "C_D0": 0.07, "C_Dpi2": 3.06}


def _ins(kind: str) -> np.ndarray:
    spec = aero_kind(kind)
    aero = AeroModel(kind, **{p: _PARAMS[p] for p in spec.params})
    return pack_insect(dataclasses.replace(flapgym.load_insect("monarch"), aero=aero)), aero


@pytest.mark.parametrize("kind", sorted(AERO_KINDS))
def test_compiled_coefficients_equal_the_numpy_form(kind):
    ins, aero = _ins(kind)
    assert ins[L.I_AERO] == aero.code == AERO_KINDS[kind].code
    alpha = np.linspace(0.0, np.pi / 2, 37)
    CL, CD = aero.coefficients(alpha)
    got = np.array([coefficients(ins, np.cos(a), np.sin(a)) for a in alpha])
    np.testing.assert_allclose(got[:, 0], CL, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(got[:, 1], CD, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("kind", sorted(AERO_KINDS))
def test_slopes_are_the_derivatives_of_the_coefficients(kind):
    ins, _ = _ins(kind)
    h = 1e-6
    for a in np.linspace(0.05, np.pi / 2 - 0.05, 11):
        dCL, dCD = coefficient_slopes(ins, np.cos(a), np.sin(a))
        p = coefficients(ins, np.cos(a + h), np.sin(a + h))
        m = coefficients(ins, np.cos(a - h), np.sin(a - h))
        assert dCL == pytest.approx((p[0] - m[0]) / (2 * h), rel=1e-6, abs=1e-8)
        assert dCD == pytest.approx((p[1] - m[1]) / (2 * h), rel=1e-6, abs=1e-8)


@pytest.mark.parametrize("kind", sorted(AERO_KINDS))
def test_station_jacobian_is_the_derivative_of_the_station_force(kind):
    ins, _ = _ins(kind)
    rng = np.random.default_rng(3)
    w = 1e-4
    h = 1e-6
    for _ in range(8):
        U1, U3 = rng.uniform(-2.0, 2.0, 2)
        s1, s3 = np.sign(U1), np.sign(U3)
        G = station_jacobian(ins, U1, U3, s1, s3, w)
        d1 = (np.array(station_force(ins, U1 + h, U3, s1, s3, w)) - station_force(ins, U1 - h, U3, s1, s3, w)) / (2 * h)
        d3 = (np.array(station_force(ins, U1, U3 + h, s1, s3, w)) - station_force(ins, U1, U3 - h, s1, s3, w)) / (2 * h)
        np.testing.assert_allclose([G[0], G[2]], d1, rtol=1e-6, atol=1e-12)
        np.testing.assert_allclose([G[1], G[3]], d3, rtol=1e-6, atol=1e-12)


@pytest.mark.parametrize("kind", sorted(AERO_KINDS))
def test_an_insect_with_each_model_flies(kind):
    ins, aero = _ins(kind)
    ins_obj = dataclasses.replace(flapgym.load_insect("monarch"), aero=aero)
    r = flapgym.simulate(ins_obj, "monarch-hover")
    assert r.status == 0 and np.isfinite(r.J) and r.J > 0


def test_unknown_kind_names_the_registered_ones():
    with pytest.raises(FlapgymValueError, match="aero.kind must be one of 'monarch', 'sinusoidal'"):
        AeroModel("flat-plate")


def test_the_monarch_constants_have_one_home():
    """The paper's eqs 9-10 at alpha = 0 and 90 degrees, from the registry's NumPy form."""
    CL, CD = AERO_KINDS["monarch"].coefficients(np.radians([0.0, 90.0]))
    np.testing.assert_allclose(CL, [0.225 + 1.58 * np.sin(np.radians(-7.2)), 0.225 + 1.58 * np.sin(np.radians(2.13 * 90 - 7.2))])
    np.testing.assert_allclose(CD, [1.92 - 1.55 * np.cos(np.radians(-9.82)), 1.92 - 1.55 * np.cos(np.radians(2.04 * 90 - 9.82))])
