"""Bad input gets a ValueError that names the field and the allowed range (issue 2, must-show 7)."""

import json
import math

import pytest
import yaml

import flapgym
from flapgym.model.gait import GAIT_KEYS, Gait, load_gait


def base():
    return load_gait("monarch-hover").to_dict()


def write(tmp_path, d, name="g.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(d) if name.endswith(".yaml") else json.dumps(d))
    return p


def test_roundtrip_yaml_and_json(tmp_path):
    g = load_gait("monarch-climb")
    for name in ("g.yaml", "g.json"):
        g2 = load_gait(write(tmp_path, g.to_dict(), name))
        assert g2.params().tolist() == g.params().tolist() and g2.v0 == g.v0 and g2.x_f == g.x_f


@pytest.mark.parametrize("key", ["phi_m", "v0", "theta_Aa"])
def test_missing_key(tmp_path, key):
    d = base()
    del d[key]
    with pytest.raises(ValueError, match=key):
        load_gait(write(tmp_path, d))


def test_unknown_key(tmp_path):
    d = base()
    d["phi_amplitude"] = 1.0
    with pytest.raises(ValueError, match="phi_amplitude"):
        load_gait(write(tmp_path, d))


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_non_finite(value):
    d = base()
    d["theta_0"] = value
    with pytest.raises(ValueError, match="theta_0.*finite"):
        Gait.from_dict(d)


def test_out_of_bounds_names_key_and_range():
    d = base()
    d["beta"] = 1.0
    g = Gait.from_dict(d)
    with pytest.raises(ValueError, match=r"beta.*\[-0.392699, 0.628319\]"):
        flapgym.simulate("monarch", g)


def test_nonlinear_constraint():
    d = base()
    d["phi_m"], d["phi_0"] = 1.2, 0.0
    d["phi_0"] = -0.2
    with pytest.raises(ValueError, match="phi_max"):
        flapgym.simulate("monarch", Gait.from_dict(d))


@pytest.mark.parametrize("key,value,match", [("phi_K", 0.0, r"phi_K.*\(0, 1\)"), ("phi_K", 1.0, r"phi_K.*\(0, 1\)"),
                                             ("phi_K", -0.3, "phi_K"), ("theta_C", 0.0, r"theta_C.*> 0"), ("theta_C", -1.0, "theta_C")])
def test_open_intervals(key, value, match):
    d = base()
    d[key] = value
    with pytest.raises(ValueError, match=match):
        Gait.from_dict(d)


def test_psi_N():
    d = base()
    d["psi_N"] = 3
    with pytest.raises(ValueError, match="psi_N"):
        Gait.from_dict(d)


def test_unknown_gait_name_lists_valid():
    with pytest.raises(ValueError, match="monarch-hover"):
        load_gait("monarch-hoverr")


def test_gait_keys_are_the_documented_ones():
    assert set(GAIT_KEYS) == set("f beta phi_m phi_K phi_0 theta_m theta_C theta_0 theta_a psi_m psi_N psi_a psi_0 "
                                 "theta_Bm theta_B0 theta_Ba theta_Am theta_A0 theta_Aa v0".split())
