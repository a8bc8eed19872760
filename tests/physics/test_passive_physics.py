"""The passive-abdomen equations against the core model (issue 9, must-show 4)."""

import numpy as np
import pytest

import flapgym
from flapgym.physics import layout as L
from flapgym.physics.dynamics import live_aux, sample_outputs, wing_forces
from flapgym.physics.kinematics import angles
from flapgym.physics.passive import abdomen_pitch_torque, passive_accel, passive_frames
from flapgym.sim.simulate import pack_insect


@pytest.mark.parametrize("name", ["monarch-hover", "monarch-climb", "hawkmoth-hover"])
def test_forced_undulation_torque_equals_core_tau_A(name):
    """theta_A forced onto the prescribed undulation: the passive model's joint torque
    is the core simulator's tau_A2, and the 4x4 solve returns the prescribed motion."""
    g = flapgym.load_gait(name)
    ins = pack_insect(flapgym.load_insect(name.split("-")[0]))
    kin = g.kin()
    live = live_aux(ins)
    rng = np.random.default_rng(1)
    for _ in range(5):
        t = rng.uniform(0, 1 / g.f)
        v = tuple(np.asarray(g.v0) + rng.normal(0, 0.2, 3))
        out = np.zeros(L.O_LEN)
        sample_outputs(t, (0.0, 0.0, 0.0), v, kin, ins, out)
        a = angles(kin, t)
        fr = passive_frames(kin, t, a[12], a[13])
        tau = abdomen_pitch_torque(ins, fr, tuple(out[0:3]), a[14])
        assert tau == pytest.approx(out[L.O_TAUA + 1], rel=1e-9)
        FR, MR, FL, ML = wing_forces(ins, fr, v, live)
        xdd, thA2 = passive_accel(ins, fr, FR, FL, out[L.O_TAUA + 1])
        assert np.allclose(xdd, out[0:3], rtol=1e-9, atol=1e-12)
        assert thA2 == pytest.approx(a[14], rel=1e-9, abs=1e-9)


def test_true_sign_forces_read_only_aux0():
    # at the true signs (aux[0] == 0) the blade-element loop computes the signs itself: a
    # one-entry aux gives the same forces as the integrator-sized one, to the last bit
    g = flapgym.load_gait("monarch-hover")
    ins = pack_insect(flapgym.load_insect("monarch"))
    fr = passive_frames(g.kin(), 0.01, 0.0, 0.0)
    short = wing_forces(ins, fr, tuple(g.v0), np.zeros(1))
    full = wing_forces(ins, fr, tuple(g.v0), live_aux(ins))
    for a, b in zip(short, full):
        assert np.array_equal(np.asarray(a), np.asarray(b)) and np.isfinite(np.asarray(a)).all()


@pytest.mark.parametrize("name", ["monarch-hover", "hawkmoth-hover"])
def test_sampling_with_one_aux_for_all_points_equals_a_fresh_one_each(name):
    # the simulator's sampling loop hands one true-sign aux to every grid point: the
    # true-sign path reads aux[0] only and writes nothing, so the outputs are those of a
    # fresh aux per point, to the last bit, and the aux stays all zeros
    from flapgym.physics.dynamics import sample_outputs_into

    g = flapgym.load_gait(name)
    ins = pack_insect(flapgym.load_insect(name.split("-")[0]))
    kin = g.kin()
    aux = live_aux(ins)
    rng = np.random.default_rng(2)
    for t in rng.uniform(0, 1 / g.f, 20):
        v = tuple(np.asarray(g.v0) + rng.normal(0, 0.2, 3))
        x = tuple(rng.normal(0, 0.01, 3))
        a, b = np.zeros(L.O_LEN), np.zeros(L.O_LEN)
        sample_outputs(t, x, v, kin, ins, a)
        sample_outputs_into(t, x, v, kin, ins, aux, b)
        assert np.array_equal(a, b) and np.isfinite(a).all()
    assert not aux.any()
