"""Ray RLlib PPO on flapgym/MonarchHover-v0 on a local two-CPU Ray (docs/scale.md, section 3).

    python -m pytest -m slow tests/scale/test_rllib.py

RLlib pins Gymnasium (Ray 2.61: gymnasium==1.2.2) while SB3/rl-zoo3 run on the current one, so
the test makes a venv of its own: flapgym's wheel plus ``ray[rllib]`` (pip installs the pinned
Gymnasium into that venv; torch and the rest are borrowed from the running interpreter, see
tests/_packaging.py). The env runner is a Ray worker process that never imports flapgym: the
plain id works there only through the installed Gymnasium hook. ``FLAPGYM_RLLIB_SPEC``
overrides the requirement (default ``ray[rllib]==2.61.0``, the Ray this was tested with).
"""

from __future__ import annotations

import json
import os

import pytest

from _packaging import build_wheel, clean_env, make_venv, run, setuptools_floor

pytestmark = pytest.mark.slow

ITERATIONS = 30  # x 500 wingbeats (15,000 in all)

SCRIPT = r"""
import json, gymnasium, ray
from ray.rllib.algorithms.ppo import PPOConfig

# compile the simulator into the new venv's cache first (what `flapgym warmup` is for): an env
# runner compiling on its first step misses RLlib's sample timeout and samples nothing
env = gymnasium.make("flapgym/MonarchHover-v0")
env.reset(seed=0)
env.step(env.action_space.sample())
env.close()

ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
config = (
    PPOConfig()
    .environment("flapgym/MonarchHover-v0")
    .env_runners(num_env_runners=1, num_envs_per_env_runner=1, rollout_fragment_length=500)
    .training(train_batch_size_per_learner=500, minibatch_size=100, num_epochs=10, lr=1e-3, gamma=0.9)
    .debugging(seed=0)
)
algo = config.build_algo()
for i in range({iterations}):
    r = algo.train().get("env_runners") or {{}}
    print(json.dumps({{"return": r.get("episode_return_mean"), "len": r.get("episode_len_mean")}}), flush=True)
algo.stop()
ray.shutdown()
"""


def test_rllib_ppo_reward_rises(tmp_path):
    wheel = build_wheel(tmp_path, f"setuptools~={setuptools_floor()}.0")
    py = make_venv(tmp_path / "venv")
    run([py, "-m", "pip", "install", "-q", os.environ.get("FLAPGYM_RLLIB_SPEC", "ray[rllib]==2.61.0")], timeout=1800)
    run([py, "-m", "pip", "install", "-q", "--no-deps", "--ignore-installed", wheel])
    r = run([py, "-c", SCRIPT.format(iterations=ITERATIONS)], cwd=tmp_path, env=clean_env(), timeout=3600)
    rows = [json.loads(line) for line in r.stdout.splitlines() if line.startswith("{")]
    assert len(rows) == ITERATIONS, r.stdout[-2000:]
    assert all(row["return"] is not None for row in rows), rows  # every iteration finished episodes
    # RLlib's episode_return_mean is a running mean over the last 100 episodes, so it moves
    # slowly: the random initial policy ends its episodes within about 4.4 wingbeats (return
    # about 1.44); on the machine this was written on, 30 iterations brought the first three
    # iterations' mean return of 1.44 to 2.01 in the last three (x 1.40, episodes 6 wingbeats).
    first = sum(row["return"] for row in rows[:3]) / 3
    last = sum(row["return"] for row in rows[-3:]) / 3
    assert last > 1.2 * first, rows
    assert rows[-1]["len"] > rows[0]["len"], rows  # PPO learns to stay up longer
