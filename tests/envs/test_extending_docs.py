"""docs/extending.md's environment recipes run as written (a toy task that registers and
steps, a toy reward term that appears in info and sums)."""

from __future__ import annotations

import re
import sys
import types
from pathlib import Path

import gymnasium as gym
import pytest

DOC = Path(__file__).resolve().parents[2] / "docs" / "extending.md"


def _blocks(heading: str) -> list[str]:
    text = DOC.read_text()
    m = re.search(rf"^## {re.escape(heading)}\n(.*?)(?=^## |\Z)", text, flags=re.S | re.M)
    assert m, f"docs/extending.md has no '## {heading}' section"
    return re.findall(r"```python\n(.*?)```", m.group(1), flags=re.S)


@pytest.mark.parametrize("heading", ["Add a task", "Add a reward term"])
def test_recipe_runs(heading, capsys):
    blocks = _blocks(heading)
    assert blocks
    name = "flapgym_doc_recipe_" + heading.lower().replace(" ", "_")
    mod = types.ModuleType(name)  # a real module, so "module:Class" task paths resolve
    sys.modules[name] = mod
    try:
        for code in blocks:
            exec(compile(code, f"{DOC}:{heading}", "exec"), mod.__dict__)
    finally:
        sys.modules.pop(name, None)
        for env_id in [k for k in gym.registry if k.startswith("mytasks/")]:
            gym.registry.pop(env_id)
    if heading == "Add a reward term":
        assert "| reward_speed |" in capsys.readouterr().out
