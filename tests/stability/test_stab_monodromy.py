"""Variational monodromy (with saltation) against central finite differences (issue 4, must show 1)."""

from __future__ import annotations

import numpy as np
import pytest
from stab_helpers import evaluate, random_gait

from flapgym.sim import Simulator
from flapgym.model.gait import load_gait
from flapgym.stability.monodromy import fd_monodromy, variational_monodromy



def _vm(r):
    return np.sort_complex(r.velocity_multipliers)


@pytest.mark.parametrize("insect", ["hawkmoth", "bumblebee", "fruitfly"])
def test_smooth_insects_agree_to_1e6(insect):
    v = evaluate(insect, f"{insect}-hover")
    f = evaluate(insect, f"{insect}-hover", method="fd")
    assert v.method == "variational" and f.method == "fd"
    assert np.max(np.abs(_vm(v) - _vm(f))) < 1e-6


@pytest.mark.parametrize("gait", ["monarch-hover", "monarch-hover-fixed-abdomen", "monarch-climb",
                                  "monarch-climb-fixed-abdomen"])
def test_monarch_table1_agree_to_1e4(gait):
    v = evaluate("monarch", gait)
    f = evaluate("monarch", gait, method="fd")
    assert np.max(np.abs(_vm(v) - _vm(f))) < 1e-4
    # the whole velocity block, not only its eigenvalues
    assert np.max(np.abs(v.monodromy[3:, 3:] - f.monodromy[3:, 3:])) < 1e-4


def test_random_in_bounds_monarch_gaits_with_find_orbit():
    rng = np.random.default_rng(20261214)
    for _ in range(3):
        g = random_gait(rng)
        v = evaluate("monarch", g, find_orbit=True)
        assert v.orbit.converged, v.message
        f = evaluate("monarch", g, v0=tuple(v.v0), method="fd")
        assert np.max(np.abs(_vm(v) - _vm(f))) < 1e-4


def test_saltation_is_what_makes_them_agree():
    """A plain variational equation (no saltation at the lift switches) is off by ~1e-2 on the monarch."""
    g = load_gait("monarch-hover")
    y0 = np.r_[0.0, 0.0, 0.0, g.v0]
    sim = Simulator("monarch", rtol=1e-11)
    ev = lambda M: np.sort_complex(np.linalg.eigvals(M[3:, 3:]))  # noqa: E731
    fd = ev(fd_monodromy(sim, kin := g.kin(), y0).M)
    with_s = ev(variational_monodromy(sim, kin, y0).M)
    plain = ev(variational_monodromy(sim, kin, y0, saltation=False).M)
    assert np.max(np.abs(with_s - fd)) < 1e-4
    assert np.max(np.abs(plain - fd)) > 5e-3


def test_monodromy_structure_and_eigenvectors():
    r = evaluate("monarch", "monarch-hover", n_samples=101)
    M = r.monodromy
    # no force depends on position: [[I, B], [0, A]] exactly
    np.testing.assert_array_equal(M[:3, :3], np.eye(3))
    np.testing.assert_array_equal(M[3:, :3], np.zeros((3, 3)))
    np.testing.assert_allclose(r.translation_multipliers, 1.0, atol=0)
    for i in range(6):
        v = r.eigenvectors[:, i]
        np.testing.assert_allclose(M @ v, r.multipliers[i] * v, atol=1e-12)
        assert np.linalg.norm(v) == pytest.approx(1.0)
    assert list(r.labels) == ["translation"] * 3 + ["longitudinal", "longitudinal", "lateral"]
    # characteristic solutions: delta x_i(T) = rho_i delta x_i(0); periodic parts repeat
    for i in range(3, 6):
        np.testing.assert_allclose(r.modes[i, -1], r.multipliers[i] * r.modes[i, 0], atol=1e-10)
        np.testing.assert_allclose(r.periodic_parts[i, -1], r.periodic_parts[i, 0], atol=1e-10)
    # paper eq 27 eigenvectors (hover): v4, v6 up to sign
    v4 = np.real(r.eigenvectors[:, 3])
    np.testing.assert_allclose(v4, [0.0655, 0, -0.0747, -0.6977, 0, 0.7094], atol=0.02)
    v6 = np.real(r.eigenvectors[:, 5])
    np.testing.assert_allclose(v6, [0, -0.3432, 0, 0, 0.9393, 0], atol=0.02)


def test_lateral_decoupled():
    r = evaluate("monarch", "monarch-climb")
    A = r.monodromy[3:, 3:]
    assert np.max(np.abs(A[1, [0, 2]])) < 1e-12 and np.max(np.abs(A[[0, 2], 1])) < 1e-12


def test_non_symmetric_state_agrees():
    """With lateral velocity both wings' switches are watched and each applies its own saltation."""
    v = evaluate("monarch", "monarch-hover", v0=(-0.3069, 0.05, -0.0543))
    f = evaluate("monarch", "monarch-hover", v0=(-0.3069, 0.05, -0.0543), method="fd")
    assert np.max(np.abs(v.monodromy - f.monodromy)) < 1e-4


def test_sampled_fundamental_matrix_agrees():
    """Psi(t) inside the wingbeat (dense output with the switches' saltation) against fd of the samples."""
    g = load_gait("monarch-climb")
    y0 = np.r_[0.0, 0.0, 0.0, g.v0]
    sim = Simulator("monarch", rtol=1e-11)
    rv = variational_monodromy(sim, g.kin(), y0, n_samples=41)
    rf = fd_monodromy(sim, g.kin(), y0, n_samples=41)
    np.testing.assert_array_equal(rv.t, rf.t)
    assert np.max(np.abs(rv.Psi - rf.Psi)) < 1e-4
    np.testing.assert_allclose(rv.y, rf.y, atol=1e-8)
