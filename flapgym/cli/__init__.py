"""The ``flapgym`` command line.

Every module in this package that defines ``register(subparsers)`` is a subcommand:
``register`` adds its parser and sets ``func`` (called with the parsed args, returns
an exit code). Bad input raises :class:`flapgym.errors.FlapgymValueError`; ``main``
prints its message and exits 2, without a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import json
import pkgutil
import sys
from typing import Any, Sequence

from flapgym.errors import FlapgymValueError, SimulationError

__all__ = ["main", "print_json"]


def print_json(obj: Any) -> None:
    """Print one JSON object (NaN becomes null)."""
    print(json.dumps(_clean(obj), indent=2))


def _clean(o: Any) -> Any:
    from flapgym._json import jsonable

    return jsonable(o)


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (the usage is one ``--help`` away)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    from flapgym import __version__

    p = _Parser(prog="flapgym", description="Flapping-wing insect flight: simulate, optimise, analyse, learn.")
    p.add_argument("--version", action="version", version=f"flapgym {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for m in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if m.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{__name__}.{m.name}")
        if hasattr(mod, "register"):
            mod.register(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (FlapgymValueError, SimulationError) as e:
        print(f"flapgym {args.command}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"flapgym {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
