"""flapgym.rl: the SB3 glue lives there (import flapgym never imports torch or SB3), the
VecEnv adapter honours ``indices``, and the old import path still loads (deprecated)."""

import subprocess
import sys
import warnings

import numpy as np
import pytest


def test_import_flapgym_and_make_an_env_never_imports_torch_or_sb3():
    code = ("import sys, gymnasium as gym, flapgym, flapgym.envs\n"
            "env = gym.make('flapgym/MonarchHover-v0'); env.reset(seed=0)\n"
            "bad = sorted(m for m in ('torch', 'stable_baselines3') if m in sys.modules)\n"
            "assert not bad, bad\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]


pytest.importorskip("stable_baselines3")


def test_env_method_reset_with_indices_resets_only_those_rows():
    from flapgym.rl import make_sb3_vec_env

    venv = make_sb3_vec_env("flapgym/MonarchHover-v0", num_envs=3, seed=5)
    obs = venv.reset()
    a = np.zeros((3, venv.action_space.shape[0]), np.float32)
    for _ in range(3):
        obs, _, _, infos = venv.step(a)
    before = obs.copy()
    out = venv.env_method("reset", indices=[1])
    assert len(out) == 1 and out[0][0].shape == venv.observation_space.shape
    _, _, _, infos = venv.step(a)
    assert [int(i["wingbeat"]) for i in infos] == [4, 1, 4]
    # resetting all rows one call each is N masked resets of one row, not N full resets
    assert len(venv.env_method("reset")) == 3
    _, _, _, infos = venv.step(a)
    assert [int(i["wingbeat"]) for i in infos] == [1, 1, 1]
    assert not np.array_equal(before[1], out[0][0])


def test_get_attr_and_env_method_return_one_entry_per_index():
    from flapgym.rl import make_sb3_vec_env

    venv = make_sb3_vec_env("flapgym/MonarchHover-v0", num_envs=4, seed=0)
    assert venv.get_attr("num_envs", indices=[0, 2]) == [4, 4]
    assert venv.get_attr("num_envs", indices=3) == [4]
    assert len(venv.env_method("render", indices=[1, 3])) == 2


def test_old_import_path_is_a_deprecated_alias():
    sys.modules.pop("flapgym.envs.sb3", None)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        from flapgym.envs.sb3 import SACAnneal
    import flapgym.rl

    assert SACAnneal is flapgym.rl.SACAnneal
    assert any(issubclass(x.category, DeprecationWarning) and "flapgym.rl" in str(x.message) for x in w)


def test_train_lists_the_algorithms_flapgym_rl_offers():
    sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2] / "agents"))
    import train as T

    from flapgym.rl.algos import ALGOS, algo_class

    assert T.ALGOS == ALGOS
    import stable_baselines3 as sb3

    assert algo_class("sac") is sb3.SAC
    with pytest.raises(ValueError, match="algorithm must be one of"):
        algo_class("dqn")
