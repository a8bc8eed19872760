"""Reading user files safely: size limits, UTF-8, plain YAML, one-line errors.

Every file loader of flapgym (gaits, insects, optimizer configs, tasks, motion capture)
reads through here, so every bad file gives the same kind of answer: a
:class:`~flapgym.errors.FlapgymValueError` whose one-line message names the file and
what is wrong, in bounded time and memory:

- the path must be an existing regular file (not a directory), at most
  :data:`MAX_CONFIG_BYTES` (YAML/JSON) or :data:`MAX_CSV_BYTES` (motion capture);
- the text must be UTF-8;
- YAML is read with the safe loader, without anchors and aliases (``&a`` / ``*a``: a few
  hundred bytes of aliases can expand to gigabytes) and without ``!!python`` tags;
- syntax errors are reported with their line and column.
"""

from __future__ import annotations

import functools
import json
import re
import reprlib
from pathlib import Path
from typing import Any

from flapgym.errors import FlapgymValueError

__all__ = ["MAX_CONFIG_BYTES", "MAX_CSV_BYTES", "read_text", "load_mapping_file", "short", "looks_like_path"]

#: Largest gait, insect, task or optimizer-config file read (bytes); the shipped ones are under 2 kB.
MAX_CONFIG_BYTES = 1_000_000
#: Largest motion-capture CSV read (bytes); the shipped trial is 30 kB.
MAX_CSV_BYTES = 64_000_000

_repr = reprlib.Repr()
_repr.maxstring = 40
_repr.maxother = 40
_repr.maxlist = 6
_repr.maxtuple = 6
_repr.maxdict = 4
_repr.maxlevel = 2


def short(value: Any) -> str:
    """A repr of ``value`` cut to a few dozen characters (for error messages)."""
    s = _repr.repr(value)
    return s if len(s) <= 80 else s[:77] + "..."


def looks_like_path(s: str) -> bool:
    """A name with a folder or a file suffix is a path the user meant, not a shipped name
    (so a missing one is "no such file", not "unknown name")."""
    return "/" in s or "\\" in s or s.lower().endswith((".yaml", ".yml", ".json", ".csv"))


def _name(path: Path) -> str:
    s = str(path)
    return s if len(s) <= 100 else "..." + s[-97:]


def read_text(path: str | Path, what: str, max_bytes: int = MAX_CONFIG_BYTES) -> str:
    """The UTF-8 text of ``path`` (a ``what`` file), or a one-line FlapgymValueError."""
    p = Path(path)
    n = _name(p)
    try:
        if p.is_dir():
            raise FlapgymValueError(f"{what} file {n!r} is a directory; give a {what} file")
        if not p.is_file():
            raise FlapgymValueError(f"cannot read {what} file {n!r}: no such file (or not a regular file)")
        size = p.stat().st_size
        if size > max_bytes:
            raise FlapgymValueError(f"{what} file {n!r} is {size} bytes; the limit is {max_bytes} bytes")
        data = p.read_bytes()[: max_bytes + 1]
    except OSError as e:
        raise FlapgymValueError(f"cannot read {what} file {n!r}: {e.strerror or e}") from None
    if len(data) > max_bytes:  # grew while we looked, or a special file
        raise FlapgymValueError(f"{what} file {n!r} is over the limit of {max_bytes} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise FlapgymValueError(
            f"{what} file {n!r} is not UTF-8 text (byte {e.start} is 0x{data[e.start]:02x}); "
            f"is it a binary file?"
        ) from None


#: Deepest nesting of lists and mappings accepted in a YAML file.
MAX_YAML_DEPTH = 64


class _Refused(Exception):
    pass


def _scan(text: str, loader) -> None:
    """One pass over the parser's events: refuse anchors, aliases and deep nesting before building anything."""
    import yaml

    depth = 0
    for ev in yaml.parse(text, Loader=loader):
        if isinstance(ev, yaml.AliasEvent) or getattr(ev, "anchor", None) is not None:
            raise _Refused(f"line {ev.start_mark.line + 1}: YAML anchors and aliases (&name, *name) are not allowed")
        if isinstance(ev, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
            depth += 1
            if depth > MAX_YAML_DEPTH:
                raise _Refused(f"line {ev.start_mark.line + 1}: YAML nested too deeply (more than {MAX_YAML_DEPTH} levels)")
        elif isinstance(ev, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
            depth -= 1


@functools.lru_cache(maxsize=None)
def _unique_key_loader():
    """The safe loader (libyaml's when present) refusing a key repeated in one mapping: plain
    YAML keeps the last value silently, so ``f: 10`` then ``f: 20`` would fly 20 unannounced."""
    import yaml

    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml when present: 1 MB in well under a second

    class UniqueKeyLoader(base):  # type: ignore[misc, valid-type]
        def construct_mapping(self, node, deep=False):
            seen: set = set()
            if isinstance(node, yaml.MappingNode):
                for key_node, _ in node.value:
                    if key_node.tag == "tag:yaml.org,2002:merge":  # "<<: *defaults", then keys override it
                        continue
                    key = self.construct_object(key_node, deep=True)
                    try:
                        dup = key in seen
                        seen.add(key)
                    except TypeError:  # an unhashable key: the base class reports it
                        continue
                    if dup:
                        raise _Refused(f"line {key_node.start_mark.line + 1}: key {short(key)} appears twice in "
                                       f"one mapping (YAML would keep the last value silently)")
            return super().construct_mapping(node, deep=deep)

    return UniqueKeyLoader


def parse_yaml(text: str, source: str, allow_aliases: bool = False) -> Any:
    """Plain YAML (no aliases, no tags beyond the standard ones, no key repeated in a mapping)
    or a one-line FlapgymValueError. ``allow_aliases``: anchors and aliases too (rl-zoo3's
    hyperparameter files share settings with them; the size limit still bounds the text)."""
    import yaml

    loader = _unique_key_loader()
    try:
        if not allow_aliases:
            _scan(text, loader)
        return yaml.load(text, Loader=loader)  # noqa: S506 - a safe loader
    except _Refused as e:
        raise FlapgymValueError(f"{source}: {e}") from None
    except yaml.constructor.ConstructorError as e:
        m = e.problem_mark
        where = f"line {m.line + 1}: " if m is not None else ""
        tag = re.search(r"tag '([^']*)'", e.problem or "")
        what = (f"tag {tag.group(1).replace('tag:yaml.org,2002:', '!!')[:80]} is not allowed" if tag
                else (e.problem or "cannot construct a value")[:120])
        raise FlapgymValueError(f"{source}: {where}YAML {what} (only plain YAML: no !!python or other custom tags)") from None
    except yaml.MarkedYAMLError as e:
        m = e.problem_mark or e.context_mark
        where = f"line {m.line + 1}, column {m.column + 1}: " if m is not None else ""
        raise FlapgymValueError(f"{source}: YAML syntax error at {where}{(e.problem or e.context or '')[:120]}") from None
    except yaml.YAMLError as e:
        raise FlapgymValueError(f"{source}: YAML error: {str(e).splitlines()[0][:160]}") from None
    except RecursionError:
        raise FlapgymValueError(f"{source}: YAML nested too deeply") from None


def load_mapping_file(path: str | Path, what: str, max_bytes: int = MAX_CONFIG_BYTES,
                      allow_aliases: bool = False) -> Any:
    """Parse a YAML (or, by suffix ``.json``, JSON) ``what`` file; the parsed object."""
    p = Path(path)
    text = read_text(p, what, max_bytes)
    source = _name(p)
    if p.suffix == ".json":
        try:
            return json.loads(text)
        except json.JSONDecodeError as e:
            raise FlapgymValueError(f"{source}: JSON syntax error at line {e.lineno}, column {e.colno}: {e.msg}") from None
        except RecursionError:
            raise FlapgymValueError(f"{source}: JSON nested too deeply") from None
    return parse_yaml(text, source, allow_aliases)


def replace_marked_text(text: str, begin: str, end: str, body: str, source: str = "the text") -> str:
    """``text`` with what lies between the markers ``begin`` and ``end`` replaced by ``body`` (on
    lines of its own): the one way a generated results block is written into a docs page
    (benchmarks/docs_blocks.py, benchmarks/rl_protocol.py, benchmarks/free_flight.py, the
    envelope's docs block). A FlapgymValueError when a marker is missing."""
    if begin not in text or end not in text:
        raise FlapgymValueError(f"{source} has no {begin} ... {end} block")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{begin}\n{body}\n{end}{tail}"


def replace_marked_block(path: str | Path, begin: str, end: str, body: str) -> None:
    """Rewrite the file ``path`` with its ``begin`` ... ``end`` block replaced by ``body``
    (:func:`replace_marked_text`)."""
    p = Path(path)
    p.write_text(replace_marked_text(p.read_text(), begin, end, body, str(p)))
