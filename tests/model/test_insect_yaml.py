"""A new insect is a YAML file: the recipe of docs/extending.md ("Add an insect")."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import flapgym
from flapgym.errors import FlapgymValueError
from flapgym.model.insect import insect_names

DATA = Path(flapgym.__file__).parent / "data" / "insects"

# an insect file of the "scaled" kind (paper section 4.6): a test moth with the hawkmoth's numbers
TEST_MOTH = """\
name: test-moth
kind: scaled
scaling: {M: 1.648e-3, M_w: 4.7e-5, R: 0.0519, mean_chord: 0.01826}
length_unit: 0.01
f_n: 26.3
aero: {kind: sinusoidal, C_T: 1.678, C_D0: 0.07, C_Dpi2: 3.06}
"""


def test_a_yaml_insect_flies_like_the_shipped_one(tmp_path):
    p = tmp_path / "test-moth.yaml"
    p.write_text(TEST_MOTH)
    moth = flapgym.load_insect(p)
    assert moth.name == "test-moth"
    r = flapgym.simulate(p, "hawkmoth-hover")
    ref = flapgym.simulate("hawkmoth", "hawkmoth-hover")
    assert r.status == 0
    # the same numbers as the shipped hawkmoth: the file is all an insect is
    assert r.J == ref.J
    np.testing.assert_array_equal(r.x_T, ref.x_T)


def test_shipped_insects_are_the_yaml_files():
    assert insect_names() == sorted(p.stem for p in DATA.glob("*.yaml"))
    for name in insect_names():
        assert flapgym.load_insect(name).name == name


def test_a_bad_aero_kind_in_a_file_names_the_field(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text(TEST_MOTH.replace("kind: sinusoidal", "kind: flat-plate"))
    with pytest.raises(FlapgymValueError, match="aero.kind"):
        flapgym.load_insect(p)
