"""No stale result in the README and the docs (benchmarks/docs_blocks.py).

Every generated block equals what its generator writes now from the files under
benchmarks/results/, and every RL or closed-loop figure quoted outside the blocks (ratios to the
optimizer, position RMS, settle times) is held by a results file. Both checks fail on a planted
stale figure in a temporary copy of the tree.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from _scripts import load_script

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def blocks():
    return load_script("benchmarks/docs_blocks.py", "flapgym_docs_blocks")


@pytest.fixture()
def tree(tmp_path, blocks):
    """A copy of the docs and results files: plant stale figures here, never in the tree."""
    for rel in blocks.DOCS:
        if (ROOT / rel).exists():
            (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(ROOT / rel, tmp_path / rel)
    return tmp_path


def test_every_block_and_figure_is_current(blocks):
    assert blocks.problems() == []


def test_the_docs_have_their_blocks(blocks):
    have = {rel: {n for n, _ in blocks.blocks_in((ROOT / rel).read_text())} for rel in blocks.DOCS
            if (ROOT / rel).exists()}
    assert {"results", "quick-train", "main-job"} <= have["README.md"]
    assert {"rl-protocol", "rl-runs"} <= have["docs/agents.md"]
    assert "robustness-rl" in have["docs/closed_loop.md"]
    assert "optimizer-table" in have["docs/optimizer.md"]
    # each generator reads its numbers: a block is never empty
    assert all(blocks.BLOCKS[n]().strip() for names in have.values() for n in names)


def test_a_stale_block_fails(blocks, tree):
    readme = tree / "README.md"
    text = readme.read_text()
    p = blocks._json("rl_protocol/protocol.json")["cases"]["hover"]["J_ratio_median"]
    old = f"{p:.4f} x"
    assert old in text  # the results table quotes the protocol's hover median
    readme.write_text(text.replace(old, "1.0123 x", 1))
    bad = blocks.problems(root=tree)
    assert bad == ["README.md: block results differs from what `python benchmarks/docs_blocks.py --write` writes"]
    blocks.write(root=tree)
    assert blocks.problems(root=tree) == [] and readme.read_text() == text


@pytest.mark.parametrize("planted, what", [
    ("The shipped default reached 9.8765 x the optimizer's J.", "ratio '9.8765 x'"),
    ("ARS held position with an RMS of 0.318 cm.", "RMS"),
    ("The LQR settles in 37-39 wingbeats.", "settle"),
    ("Flown open loop, the gait recovers 31.7 % of the trials.", "success"),
])
def test_a_stale_figure_in_prose_fails(blocks, tree, planted, what):
    agents = tree / "docs" / "agents.md"
    agents.write_text(agents.read_text() + f"\n{planted}\n")
    bad = blocks.problems(root=tree)
    assert len(bad) == 1 and bad[0].startswith(f"docs/agents.md: {what}"), bad


def test_a_recorded_figure_in_prose_passes(blocks, tree):
    rob = blocks._json("closed_loop/robustness_default_320.json")["results"]["lqr"]
    agents = tree / "docs" / "agents.md"
    agents.write_text(agents.read_text() + f"\nThe LQR holds an RMS of {100 * rob['position_error_rms']:.3g} cm, "
                      f"settles in {rob['settle_wingbeats_median']:.0f} wingbeats and has a success rate of "
                      f"{100 * rob['success_rate']:.3g} %.\n")
    assert blocks.problems(root=tree) == []


def test_held_rounds_at_the_quoted_digits(blocks):
    values = sorted([1.0033484601216671, 0.116280935])
    assert blocks.held("1.0033", values) and blocks.held("1.003", values) and blocks.held("0.116", values)
    assert not blocks.held("1.0034", values) and not blocks.held("1.0032", values)


def test_check_command_exits_nonzero_on_a_stale_block(blocks, tree):
    """The command line names the problem and exits 1 (run on the planted copy's generator)."""
    shutil.copytree(ROOT / "benchmarks" / "results", tree / "benchmarks" / "results")
    for gen in ("docs_blocks.py", "cruise.py"):  # the generators (docs_blocks reads cruise.py's tables)
        shutil.copy(ROOT / "benchmarks" / gen, tree / "benchmarks" / gen)
    agents = tree / "docs" / "agents.md"
    agents.write_text(re.sub(r"\| hover \| 100, 101, 102 \| \d\.\d{4}", "| hover | 100, 101, 102 | 1.0999",
                             agents.read_text(), count=1))
    r = subprocess.run([sys.executable, str(tree / "benchmarks" / "docs_blocks.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "docs/agents.md: block rl-protocol differs" in r.stdout, r.stdout


def test_a_nan_in_a_results_file_does_not_hide_the_other_figures(blocks, tmp_path):
    """A NaN (a settle time never reached) sorted into the recorded numbers broke the bisection
    of held(): figures that the results files do hold were reported as unheld."""
    (tmp_path / "a.json").write_text('{"settle": NaN, "ratio": [1.0045, 0.5, 3.25]}')
    (tmp_path / "b.md").write_text("| 100 | 1.0049 x |\n")
    vals = blocks.recorded_numbers(tmp_path)
    assert all(v == v for v in vals)
    assert blocks.held("1.0045", vals) and blocks.held("1.0049", vals) and blocks.held("3.25", vals)
    assert not blocks.held("1.0047", vals)
