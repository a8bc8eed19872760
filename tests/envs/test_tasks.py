"""Tasks and reward terms as objects: the one table of terms builds info, the reward and the
docstring; a new task registers and steps; a new term appears in info and sums; a task's
disturbance hooks act; the nominal-gait action map stays admissible."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import flapgym.envs.flight as flight
from flapgym.envs import rewards as R
from flapgym.envs.action import ACTION_PARAMS, NominalGaitMap
from flapgym.envs.disturbances import Disturbance
from flapgym.envs.engine import FlightEngine
from flapgym.envs.options import EnvOptions
from flapgym.envs.task import FlightTask, GaitTask, make_task
from flapgym.model.gait import PARAM_NAMES, load_gait


def test_docstring_reward_table_is_generated_from_the_table():
    for cls in (flight.FlightEnv, flight.GaitEnv):
        doc = cls.__doc__
        for t in R.TERMS:
            row = f"| {t.name} | {t.formula} | {t.default_weight()} |"
            assert row in doc, (cls.__name__, row)
        assert R.sum_formula() in doc and "@REWARD" not in doc
    assert R.REWARD_TERMS == tuple(t.name for t in R.TERMS)
    assert len(R.REWARD_TERMS) == 7


@pytest.mark.parametrize("env_id", ["flapgym/MonarchHover-v0", "flapgym/MonarchHoverGait-v0"])
def test_terms_sum_to_reward_and_every_term_is_in_info(env_id):
    env = gym.make(env_id, termination_penalty=0.2)
    env.reset(seed=4)
    rng = np.random.default_rng(4)
    for _ in range(25):
        _, r, term, trunc, info = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        assert [k for k in info if k.startswith("reward_")] == list(R.REWARD_TERMS)
        total = 0.0
        for t in R.TERMS:  # in table order, as the env sums them
            total = total + info[t.name]
        assert r == total
        if term or trunc:
            env.reset()


def _drift(d: R.StepData) -> np.ndarray:
    """A toy term: -0.05 s(|dx| / 1 cm)."""
    return -0.05 * R.sat(d.extra["dx_norm"] / 0.01)


class DriftTask(FlightTask):
    """A toy task: hover, plus a reward term on the wingbeat's displacement and a tighter
    envelope of 5 cm (termination owned by the task)."""

    default_spec = "monarch-hover"
    reward_terms = R.TERMS + (R.Term("reward_drift", None, "-0.05 s(norm(dx) / 1 cm)", _drift),)

    def measure(self, eng, rows, params, kins, x0, v0, wind, res):
        d, raw = super().measure(eng, rows, params, kins, x0, v0, wind, res)
        d.extra["dx_norm"] = np.linalg.norm(raw["dx"], axis=1)
        return d, raw

    def get_termination(self, d):
        return d.ended | (d.position_error > 0.05)


def test_a_new_task_registers_and_steps():
    gym.register(id="flapgym-test/Drift-v0", entry_point="flapgym.envs.flight:FlightEnv",
                 vector_entry_point="flapgym.envs.vector:FlightVectorEnv", max_episode_steps=20,
                 kwargs={"task": f"{__name__}:DriftTask"})
    try:
        env = gym.make("flapgym-test/Drift-v0", reset_noise_scale=0.0)
        assert isinstance(env.unwrapped.task, DriftTask) and env.unwrapped.task.options.reset_noise_scale == 0
        env.reset(seed=0)
        a = env.unwrapped.gait_to_action("monarch-hover").astype(np.float32)
        _, r, term, _, info = env.step(a)
        assert not term and "reward_drift" in info and info["reward_drift"] < 0
        assert r == pytest.approx(sum(info[t.name] for t in DriftTask.reward_terms), rel=1e-15)
        # the task's own termination: a wild gait leaves the 5 cm envelope long before 5 l = 0.3 m
        env.reset(seed=0)
        rng = np.random.default_rng(1)
        for n in range(1, 21):
            _, _, term, trunc, info = env.step(rng.uniform(-1, 1, 18).astype(np.float32))
            if term:
                break
        assert term and np.linalg.norm(info["position_error"]) > 0.05 and not info["out_of_envelope"]
        venv = gym.make_vec("flapgym-test/Drift-v0", num_envs=3)
        venv.reset(seed=0)
        _, rew, *_, vinfo = venv.step(np.zeros((3, 18), np.float32))
        assert vinfo["_reward_drift"].all() and np.all(np.isfinite(rew))
        assert "| reward_drift | -0.05 s(norm(dx) / 1 cm) | - |" in R.markdown_table(DriftTask.reward_terms)
    finally:
        gym.registry.pop("flapgym-test/Drift-v0", None)


class Kick(Disturbance):
    """A toy disturbance: a velocity kick of 0.1 m/s up (-z) before wingbeat 2."""

    def before_step(self, eng, rows, rngs, wind):
        hit = rows[eng.k[rows] == 2]
        eng.v[hit] += np.array([0.0, 0.0, -0.1])
        return wind


class KickTask(FlightTask):
    def make_disturbances(self):
        return list(super().make_disturbances()) + [Kick()]


def test_disturbance_hooks_kick_the_flight():
    calm = FlightEngine("monarch-hover", 2, reset_noise_scale=0.0)
    kicked = FlightEngine(KickTask("monarch-hover", EnvOptions(reset_noise_scale=0.0)), 2)
    rng = [np.random.default_rng(0), np.random.default_rng(1)]
    for e in (calm, kicked):
        e.reset_rows([0, 1], rng)
    a = np.tile(calm.ref_action, (2, 1))
    for k in range(4):
        oc, ok = calm.step(a)["info"], kicked.step(a)["info"]
        if k < 2:
            np.testing.assert_array_equal(oc["v0"], ok["v0"])
        elif k == 2:  # the kicked wingbeat starts 0.1 m/s faster upwards
            np.testing.assert_allclose(ok["v0"] - oc["v0"], [[0, 0, -0.1]] * 2, atol=1e-15)
    assert np.all(kicked.x[:, 2] < calm.x[:, 2] - 1e-3)  # it climbed away (NED: z down)


def test_nominal_gait_map_is_a_bounded_admissible_correction():
    g = load_gait("monarch-hover")
    m = NominalGaitMap(10.2247, ACTION_PARAMS, g, scale=0.1)
    P0, V0 = m(np.zeros((1, m.dim)))
    np.testing.assert_allclose(P0[0], g.params(), rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(m.to_action(g), np.zeros(m.dim))
    rng = np.random.default_rng(0)
    acts = np.vstack([rng.uniform(-1, 1, (500, m.dim)), rng.choice([-1.0, 1.0], (200, m.dim))])
    P, _ = m(acts)
    for p in P[::5]:
        assert m.gait(p, (0.0, 0.0, 0.0)).violations(10.2247) == []
    # each parameter moves at most 10% of its interval (the amplitudes: of their room)
    width = m.hi - m.lo
    for j, name in enumerate(m.names):
        if name in ("phi_m", "psi_m"):
            continue
        col = PARAM_NAMES.index(name)
        assert np.all(np.abs(P[:, col] - g.params()[col]) <= 0.1 * width[j] * (1 + 1e-12))
    # inverse on the image
    a = rng.uniform(-1, 1, m.dim)
    Pa, Va = m(a[None])
    np.testing.assert_allclose(m.to_action(m.gait(Pa[0], Va[0])), a, atol=1e-9)


def test_nominal_gait_option_flies_the_nominal_gait_at_zero():
    env = gym.make("flapgym/MonarchHover-v0", nominal_gait="monarch-hover", reset_noise_scale=0.0)
    ref = gym.make("flapgym/MonarchHover-v0", reset_noise_scale=0.0)
    obs, _ = env.reset(seed=0)
    ref.reset(seed=0)
    assert np.all(obs[6:] == 0)  # the previous action at reset: the nominal gait = 0
    _, r, _, _, info = env.step(np.zeros(18, np.float32))
    _, r_ref, _, _, info_ref = ref.unwrapped.step(ref.unwrapped.gait_to_action("monarch-hover"))
    # both fly the Table 1 gait to rounding
    np.testing.assert_allclose(info["gait_params"], info_ref["gait_params"], rtol=1e-13, atol=1e-15)
    assert info["J"] == pytest.approx(info_ref["J"], rel=1e-9) and r == pytest.approx(r_ref, rel=1e-9)
    with pytest.raises(ValueError, match="nominal_scale"):
        gym.make("flapgym/MonarchHover-v0", nominal_gait="monarch-hover", nominal_scale=0.0)


def test_make_task_forms():
    opt = EnvOptions(abdomen=False)
    assert type(make_task("monarch-climb", opt)) is FlightTask
    assert type(make_task("monarch-climb", opt, GaitTask)) is GaitTask
    t = make_task("flapgym.envs.task:GaitTask", opt)
    assert type(t) is GaitTask and t.name == "monarch-hover" and t.map.dim == 19
    with pytest.raises(ValueError, match="cannot import"):
        make_task("flapgym.envs.task:Nope")
    with pytest.raises(ValueError, match="unknown task"):
        make_task("no-such-task")


def test_options_object_and_keywords_agree():
    kw = dict(energy_weight=0.2, max_speed=2.0, gust_std=0.1, abdomen=False)
    o = EnvOptions.from_kwargs(**kw)
    assert o.reward.energy_weight == 0.2 and o.envelope.max_speed == 2.0 and o.gust_std == (0.1, 0.0, 0.1)
    assert EnvOptions.from_kwargs(**o.to_kwargs()) == o
    e1 = gym.make("flapgym/MonarchHover-v0", **kw).unwrapped
    e2 = gym.make("flapgym/MonarchHover-v0", options=o).unwrapped
    assert e1.task.options == e2.task.options
    with pytest.raises(ValueError, match=r"unknown argument\(s\) \['energy_wieght'\]"):
        EnvOptions.from_kwargs(energy_wieght=1.0)
