"""The env goldens (recorded before the task redesign) differ from today's rollouts only where
issues 18/19 asked for new behaviour, and nowhere in the numbers:

- ``info["is_success"]`` is a new key;
- the vector env behaves as Gymnasium's SyncVectorEnv: a row reset by NEXT_STEP autoreset
  reports its reset's ``v0`` and ``wind`` (they were 0 and masked out), and under SAME_STEP an
  ended row's step info is in ``info["final_info"]`` (the one-shot gait id, whose rows all end
  every step: its top-level info holds only the reset's ``v0``/``wind``).

Every observation, reward, flag, J, reward term and raw quantity is unchanged to 1e-9
(the step infos of the gait id are compared inside ``final_info``)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from _scripts import load_script

ROOT = Path(__file__).resolve().parents[2]


def _g():
    return load_script("benchmarks/goldens.py", "flapgym_goldens")


def test_env_goldens_differ_only_by_the_documented_semantics(tmp_path):
    G = _g()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "goldens.py"), "record", "--out", str(tmp_path),
                    "--only", "envs"], check=True, env=env, capture_output=True)
    old = json.loads((ROOT / "tests" / "goldens" / "envs.json").read_text())
    new = json.loads((tmp_path / "envs.json").read_text())
    gait = "vector flapgym/MonarchHoverGait-v0 []"
    unexplained = []
    for line in G.diff(old, new, rtol=G.host_rtol()):
        path = line.split(":")[0]
        key = path.split("/")[-1].split("[")[0]
        if key == "is_success" and "only in new" in line:
            continue
        if path.startswith("/vector ") and key in ("v0", "wind") and (": 0.0 ->" in line or path.startswith("/" + gait)):
            continue
        if path.startswith("/" + gait) and line.endswith("only in old"):
            continue  # moved to final_info: compared below
        unexplained.append(line)
    assert not unexplained, f"{len(unexplained)} unexplained changes, first: " + "; ".join(unexplained[:5])
    # the gait id's step infos, now in final_info, equal the recorded top-level ones
    import gymnasium as gym
    import numpy as np

    import flapgym  # noqa: F401

    venv = gym.make_vec("flapgym/MonarchHoverGait-v0", num_envs=4)
    single = gym.make("flapgym/MonarchHoverGait-v0")
    rng = np.random.default_rng(3)
    venv.reset(seed=11)
    rec = []
    for t in range(20):
        a = np.stack([G._actions(single, rng, 2)[t % 2] for _ in range(4)])
        *_, info = venv.step(a)
        rec.append(G._info_numbers(info["final_info"]))
    rec = json.loads(json.dumps(G._clean(rec)))
    d = [x for x in G.diff(old[gait]["info"], rec, rtol=G.host_rtol()) if "is_success" not in x]
    assert not d, d[:5]
