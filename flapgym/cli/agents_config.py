"""``flapgym agents-config``: where the installed package keeps its rl-zoo3 agent configs.

The hyperparameter files (rl-zoo3 format, keyed by env id) ship inside the package, so a pip
install can train without a clone::

    python -m rl_zoo3.train --algo sac --env flapgym/MonarchHover-v0 --gym-packages flapgym \\
        --conf-file "$(flapgym agents-config --algo sac)"

``configs/agents/`` in the source tree is the same set of files (a test keeps them equal).
"""

from __future__ import annotations

import argparse
from importlib import resources
from pathlib import Path

from flapgym.errors import FlapgymValueError

__all__ = ["register", "run", "agents_config_dir", "agents_config_path"]


def agents_config_dir() -> Path:
    """The folder of the shipped agent configs (``<site-packages>/flapgym/data/agents``)."""
    return Path(str(resources.files("flapgym") / "data" / "agents"))


def algos() -> list[str]:
    return sorted(p.stem for p in agents_config_dir().glob("*.yml"))


def agents_config_path(algo: str) -> Path:
    """The shipped config file of ``algo`` (e.g. ``"sac"``); FlapgymValueError names the choices."""
    path = agents_config_dir() / f"{algo}.yml"
    if not path.is_file():
        raise FlapgymValueError(f"algo must be one of {algos()}, got {algo!r}")
    return path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("agents-config", help="print the path of the shipped rl-zoo3 agent configs",
                       description="Print the folder of the agent configs shipped in the package, or with "
                                   "--algo the path of one file, ready for rl-zoo3's --conf-file.")
    p.add_argument("--algo", default=None, help="one config: " + ", ".join(algos()) + " (default: print the folder)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    print(agents_config_path(args.algo) if args.algo else agents_config_dir())
    return 0
