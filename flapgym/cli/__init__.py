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

__all__ = ["main", "print_json", "run_guarded", "script_parser"]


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


#: Longest error line printed (a message is cut to fit, keeping its start).
MAX_ERROR_LINE = 299


def run_guarded(prog: str, func: Any, *args: Any) -> int:
    """``func(*args)`` as an exit code: bad input (FlapgymValueError, SimulationError) prints
    ``<prog>: error: <message>`` as one line on stderr and gives 2, Ctrl-C gives 130.

    The one error handling of the ``flapgym`` subcommands and the agent scripts
    (``agents/train.py``, ``evaluate.py``, ``compare.py``, ``summarize.py``).
    """
    try:
        return int(func(*args) or 0)
    except (FlapgymValueError, SimulationError) as e:
        line = f"{prog}: error: {e}".replace("\n", " ")
        if len(line) > MAX_ERROR_LINE:
            line = line[: MAX_ERROR_LINE - 3] + "..."
        print(line, file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130


def script_parser(prog: str, description: str) -> argparse.ArgumentParser:
    """An argument parser whose errors are one line and exit 2, as the subcommands' (for the agent scripts)."""
    return _Parser(prog=prog, description=description)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    return run_guarded(f"flapgym {args.command}", args.func, args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
