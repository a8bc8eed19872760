"""flapgym's free thorax against Pinocchio (issue 28, item 2): the same four bodies on
spherical joints, the joint motions prescribed by the gait, the blade-element forces and root
moments applied to the wings as external wrenches. At 200 random states (time in the
wingbeat, thorax attitude, rates and velocity) the floating-base accelerations agree to
1e-9 relative (docs/model.md, Free thorax)."""

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

from pin_reference import build_model, params_from_packed, pin_free_accelerations  # noqa: E402

import flapgym  # noqa: E402
from flapgym.physics.dynamics import live_aux, wing_forces  # noqa: E402
from flapgym.physics.free import free_accel  # noqa: E402
from flapgym.physics.kinematics import frames_of  # noqa: E402
from flapgym.sim.simulate import ModelOptions, pack_insect  # noqa: E402


def _m(t):
    return np.asarray(t, dtype=float).reshape(3, 3)


@pytest.mark.parametrize("gait,frame,row", [("monarch-hover", "paper", "virtual-work"),
                                            ("monarch-hover", "paper", "paper"),
                                            ("monarch-climb", "consistent", "virtual-work"),
                                            ("hawkmoth-hover", "paper", "virtual-work")])
def test_free_accelerations_equal_pinocchio(gait, frame, row):
    g = flapgym.load_gait(gait)
    kin = g.kin()
    ins = pack_insect(flapgym.load_insect(gait.split("-")[0]), ModelOptions(body_rate_frame=frame, thorax_row=row))
    params = params_from_packed(ins)
    model = build_model(params, params["g"])
    live = live_aux(ins)
    rng = np.random.default_rng(28)
    n = 200 if gait == "monarch-hover" and row == "virtual-work" else 40
    worst = 0.0
    for _ in range(n):
        t = rng.uniform(0.0, 1.0 / g.f)
        R = pin.exp3(rng.normal(0.0, 1.5, 3))
        W = rng.normal(0.0, 15.0, 3)
        v = rng.normal(0.0, 1.0, 3)
        fr0 = frames_of(kin, t)
        fr = (tuple(R.ravel()), tuple(W), (0.0, 0.0, 0.0)) + tuple(fr0[3:])
        FR, MR, FL, ML = wing_forces(ins, fr, tuple(v), live)
        xdd, Wd = free_accel(ins, fr, FR, MR, FL, ML, (0.0, 0.0, 0.0))
        Q = {"R": _m(fr0[3]), "L": _m(fr0[6]), "A": _m(fr0[9])}
        Wrel = {"R": np.asarray(fr0[4]), "L": np.asarray(fr0[7]), "A": np.asarray(fr0[10])}
        Wdr = {"R": np.asarray(fr0[5]), "L": np.asarray(fr0[8]), "A": np.asarray(fr0[11])}
        px, pw = pin_free_accelerations(params, R, W, v, Q, Wrel, Wdr, {"R": FR, "L": FL}, {"R": MR, "L": ML},
                                        params["g"], model=model, thorax_row=row)
        ex = np.abs(np.asarray(xdd) - px).max() / np.abs(px).max()
        ew = np.abs(np.asarray(Wd) - pw).max() / np.abs(pw).max()
        worst = max(worst, ex, ew)
    assert worst <= 1e-9, worst
