"""SPEC 3 and SPEC 4 check values: morphology from the chord table and the scaling recipe."""

import numpy as np
import pytest

import flapgym
from flapgym.model.insect import monarch

REL = 1e-6


def close(a, b, rel=REL):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.all(np.abs(a - b) <= rel * np.abs(b) + 1e-300)


def test_monarch_chord_polynomial_matches_spec():
    spec = [-0.0057601166, 0.0980170465, -0.582324213, 1.3617447948, -1.1626452031, 1.5570547119, 0.1649147133]
    assert np.allclose(monarch().chord_poly, spec, rtol=1e-8, atol=1e-10)


def test_monarch_check_values():
    m = flapgym.load_insect("monarch")
    assert close(m.S, 1.2751313e-3)
    assert close(m.mean_chord, 2.0904820e-2)
    JR = np.array([[2.7568250e-8, 2.4957004e-9, 0], [2.4957004e-9, 2.5799075e-9, 0], [0, 0, 3.0148157e-8]])
    assert close(m.J_R[JR != 0], JR[JR != 0]) and np.all(m.J_R[JR == 0] == 0)
    assert close(m.nu_R()[:2], [-4.4377817e-3, 1.5176339e-2])
    assert close(np.diag(m.J_B), [5.988708e-10, 2.9481420e-9, 2.9481420e-9])
    assert close(np.diag(m.J_A), [1.8787997e-10, 1.1089084e-8, 1.1089084e-8])
    assert close(m.m, 3.079e-4, rel=1e-12)


def test_left_wing_is_the_mirror():
    m = monarch()
    assert m.J_L[0, 1] == -m.J_R[0, 1] and m.J_L[0, 0] == m.J_R[0, 0]
    assert np.array_equal(m.nu_L() * [1, -1, 1], m.nu_R())


def test_physical_centroid_is_twice_the_paper_spanwise_entry():
    m = monarch()
    assert m.nu_R("physical")[1] == pytest.approx(2 * m.nu_R("paper")[1], rel=1e-12)
    assert m.nu_R("physical")[1] == pytest.approx(3.04e-2, rel=2e-3)


@pytest.mark.parametrize(
    "name,S,JR",
    [
        ("hawkmoth", 9.4451185e-4, (3.1296924e-8, 1.5953494e-9, 3.2892273e-8)),
        ("bumblebee", 5.2885823e-5, (1.9814119e-11, 7.5677426e-13, 2.0570894e-11)),
        ("fruitfly", 1.3488556e-6, (8.6750157e-16, 3.9301079e-17, 9.0680265e-16)),
    ],
)
def test_scaled_insects(name, S, JR):
    i = flapgym.load_insect(name)
    assert close(i.S, S)
    assert close(np.diag(i.J_R), JR)
    assert abs(i.J_R[0, 1]) < 1e-12 * i.J_R[0, 0]
    if name == "hawkmoth":
        assert close(i.nu_R()[1], 1.0955100e-2)
    assert abs(i.nu_R()[0]) < 1e-12


def test_scaling_recipe_masses():
    h = flapgym.load_insect("hawkmoth")
    assert h.m == pytest.approx(1.648e-3, rel=1e-12)
    assert h.m_B == pytest.approx(0.6 * (1.648e-3 - 2 * 4.7e-5))
    s = (1.648e-3 / 3.079e-4) ** (1 / 3)
    assert h.h_B == pytest.approx(1.463e-2 * s)


def test_unknown_insect_lists_the_valid_names():
    with pytest.raises(ValueError, match="monarch"):
        flapgym.load_insect("dragonfly")
