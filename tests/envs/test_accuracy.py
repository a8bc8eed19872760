"""The env's objective (sim_rtol 1e-6, 101 samples) is within 0.1% of the paper's reference
(1001 samples, rtol 2e-7), for the shipped gaits and for random gaits from random states."""

from __future__ import annotations

import numpy as np
import pytest

from flapgym.envs.engine import DEFAULT_N_SAMPLES, DEFAULT_SIM_RTOL, FlightEngine
from flapgym.model.gait import load_gait
from flapgym.sim.simulate import REFERENCE_SAMPLES, Simulator


@pytest.mark.parametrize("gait,insect", [
    ("monarch-hover", "monarch"), ("monarch-climb", "monarch"), ("monarch-hover-fixed-abdomen", "monarch"),
    ("hawkmoth-hover", "hawkmoth"), ("bumblebee-hover", "bumblebee"), ("fruitfly-hover", "fruitfly"),
])
def test_shipped_gaits_J(gait, insect):
    task = {"monarch": "monarch-hover", "hawkmoth": "hawkmoth-hover", "bumblebee": "bumblebee-hover",
            "fruitfly": "fruitfly-hover"}[insect]
    if gait == "monarch-climb":
        task = "monarch-climb"
    eng = FlightEngine(task, 1, reset_noise_scale=0.0, abdomen="fixed" not in gait)
    g = load_gait(gait)
    y0 = np.array([[0, 0, 0, *g.v0]], float)
    eng.v[:] = y0[:, 3:]
    out = eng.step(eng.map.to_action(g)[None])
    ref = Simulator(insect).wingbeat(g.kin(), y0[0], n_samples=REFERENCE_SAMPLES)
    assert abs(out["info"]["J"][0] / ref["J"] - 1) < 1e-3


@pytest.mark.parametrize("task", ["monarch-hover", "fruitfly-hover"])
def test_random_gaits_J(task):
    eng = FlightEngine(task, 1)
    assert (eng.options.rtol, eng.n_samples) == (DEFAULT_SIM_RTOL, DEFAULT_N_SAMPLES)
    rng = np.random.default_rng(7)
    eng.reset_rows([0], [rng])
    ref = Simulator(eng.insect)
    errs = []
    while len(errs) < 25:
        out = eng.step(rng.uniform(-1, 1, (1, eng.action_dim)))
        r = ref.wingbeat(eng.last_kins[0], eng.last_y0[0], n_samples=REFERENCE_SAMPLES)
        errs.append(abs(out["info"]["J"][0] / r["J"] - 1))
        if out["terminated"][0]:
            eng.reset_rows([0], [rng])
    assert max(errs) < 1e-3, max(errs)
