"""benchmarks/ars_signal.py: the start rows of its batched measurement fly the base controller
(a = 0 on the residual env is the LQR, paired_returns.py's returns on the same resets), and a
direction's plus and minus candidates swap when the direction does."""

from __future__ import annotations

import numpy as np
import pytest

from tests._scripts import load_script

ENV = "flapgym/MonarchHoverGust-v0"


@pytest.fixture(scope="module")
def sig():
    return load_script("benchmarks/ars_signal.py", "flapgym_ars_signal")


def test_start_rows_are_the_lqr_and_directions_are_antisymmetric(sig):
    paired = load_script("benchmarks/paired_returns.py", "flapgym_paired_returns")
    from flapgym.evaluation.robustness import trial_seeds

    out = sig.measure(ENV, "lqr", directions=2, delta_std=0.01, episodes=2, seed=21)
    lqr = paired.returns("lqr", ENV, 2, 21)
    assert out["start_return_mean"] == pytest.approx(lqr.mean(), rel=1e-6)  # float32 policy vs the LQR's path
    # the first direction (the script's draw, re-derived) flown both ways round
    probe = out["per_direction"][0]
    na, no = (int(x) for x in out["policy"].split(",")[1].split("+")[0].split("x"))
    zz = np.random.default_rng([21, 2]).standard_normal((2, na * no + na))[0] * 0.01
    rows = np.stack([zz, -zz, -zz, zz])
    W, b = rows[:, : na * no].reshape(-1, na, no), rows[:, na * no:]
    s = trial_seeds(21, 2)
    R = sig.fly(ENV, {"residual": "lqr"}, np.repeat(W, 2, 0), np.repeat(b, 2, 0), s * 4).reshape(4, 2)
    d = R[0] - R[1]
    np.testing.assert_allclose(d.mean(), probe["mean_difference"], rtol=1e-9)
    np.testing.assert_allclose(R[2] - R[3], -d, rtol=1e-9)
