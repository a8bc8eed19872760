"""The files of an optimizer run: the output folder, ``starts.jsonl``, gait YAML, JSON."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from flapgym.errors import FlapgymValueError
from flapgym.model.gait import Gait

__all__ = ["atomic_write", "prepare_out", "read_starts", "write_gait_yaml", "jsonable"]


def atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def prepare_out(out: str | Path) -> Path:
    """Create ``out`` and check it is writable; raise FlapgymValueError otherwise."""
    p = Path(out)
    try:
        p.mkdir(parents=True, exist_ok=True)
        probe = p / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as e:
        raise FlapgymValueError(f"out {str(p)!r} is not a writable directory: {e.strerror or e}") from None
    return p


def read_starts(path: Path) -> dict[int, dict[str, Any]]:
    """Finished starts of ``starts.jsonl`` (a half-written last line is ignored)."""
    done: dict[int, dict[str, Any]] = {}
    if not path.exists():
        return done
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line:
            continue
        try:
            r = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(r, dict) and isinstance(r.get("start"), int):
            done[r["start"]] = r
    return done


def write_gait_yaml(path: Path, gait: Gait, insect: str = "monarch") -> None:
    import yaml

    d = gait.to_dict()
    head = (f"# {insect} gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.\n"
            f"# Fly it with `flapgym simulate --insect {insect} --gait {path.name}"
            + (" --body free` (it starts on its orbit).\n" if gait.orbit is not None else "`.\n"))
    atomic_write(path, head + yaml.safe_dump(d, sort_keys=False, default_flow_style=None))



def jsonable(o: Any) -> Any:
    """``o`` with numpy scalars and arrays as JSON types."""
    from flapgym._json import jsonable as _j

    return _j(o)
