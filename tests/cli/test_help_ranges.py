"""``--help`` and the validation agree on every range (issue 31): every numeric flag of every
flapgym subcommand whose help states a range ("1 to 1000", "> 0 to 60", "in (0, 1e-3]",
">= 0") is probed at both ends and just outside them. Just outside: exit 2 naming the flag.
At an end: the validation lets it through, which the probe sees when the command reaches the
simulator (a patched ``Simulator.__init__`` stops it there), so no probe flies anything."""

from __future__ import annotations

import re

import pytest

from flapgym.cli import build_parser, main

NUM = r"-?\d+(?:\.\d+)?(?:e-?\d+)?"


class Reached(BaseException):
    """Raised where the work would start: the validation passed (not caught by ``except Exception``)."""


def parse_range(help_text: str) -> tuple[float, float | None, bool] | None:
    """(lo, hi, lo_open) of a help text's stated range, or None."""
    m = re.search(rf"in ([\[(])({NUM}), ({NUM})\]", help_text)
    if m:
        return float(m[2]), float(m[3]), m[1] == "("
    m = re.search(rf"(?:^|[\s(,=])(>\s*)?({NUM}) to ({NUM})\b", help_text)
    if m:
        return float(m[2]), float(m[3]), bool(m[1])
    m = re.search(rf"(>=|>) ({NUM})\b", help_text)
    if m:
        return float(m[2]), None, m[1] == ">"
    return None


def _ranges() -> list[tuple[str, str, type, float, float | None, bool]]:
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    out = []
    for name, sp in sub.choices.items():
        for a in sp._actions:
            if a.type in (int, float) and a.option_strings and a.help:
                r = parse_range(a.help % {"default": a.default} if "%" in a.help else a.help)
                if r is not None:
                    out.append((name, a.option_strings[0] + ("" if a.nargs in (None, "+") else f"*{a.nargs}"),
                                a.type, *r))
    return out


RANGES = _ranges()
# the other arguments a probe needs (so that only the probed flag can be refused)
BASE = {
    "simulate": ["--gait", "monarch-hover", "--samples", "3"],
    "passive": [],
    "floquet": [],
    "bench": [],
    "robustness": ["--trials", "1", "--num-envs", "1"],
    "envelope": ["--out", "envelope-out"],
    "optimize": ["--insect", "monarch", "--task", "cruise", "--out", "optimize-out"],
}
EXTRA = {("simulate", "--samples"): ["--periods", "1"], ("passive", "--k"): [], ("passive", "--c"): [],
         # the spring flags of simulate and floquet act on the passive abdomen only
         **{(cmd, f): ["--passive-abdomen"] for cmd in ("simulate",) for f in ("--k", "--c", "--tau0")},
         **{("floquet", f): ["--body", "free", "--passive-abdomen"] for f in ("--k", "--c", "--tau0")}}


def test_the_ranges_are_found():
    """The parser finds the documented ranges (a help rewording that hides one fails here)."""
    found = {(c, f) for c, f, *_ in RANGES}
    for want in [("simulate", "--periods"), ("simulate", "--samples"), ("floquet", "--start-periods"),
                 ("floquet", "--rtol"), ("bench", "--repeats"), ("bench", "--seconds"), ("bench", "--batch"),
                 ("passive", "--wingbeats"), ("passive", "--k"), ("robustness", "--trials"),
                 ("robustness", "--num-envs"), ("robustness", "--seed"), ("robustness", "--gust-std")]:
        assert want in found, (want, sorted(found))
    assert parse_range("x, > 0 to 60 s (default 0.4 s)") == (0.0, 60.0, True)
    assert parse_range("tolerance, in (0, 1e-3] (default 1e-11)") == (0.0, 1e-3, True)
    assert parse_range("wingbeats, 2 to 2000 (default 30)") == (2.0, 2000.0, False)


def _probes():
    for cmd, flag, typ, lo, hi, lo_open in RANGES:
        if typ is int:
            yield cmd, flag, str(int(lo) - 1), False
            yield cmd, flag, str(int(lo)), True
            if hi is not None:
                yield cmd, flag, str(int(hi)), True
                yield cmd, flag, str(int(hi) + 1), False
        else:
            yield cmd, flag, repr(lo if lo_open else lo - max(1e-6, abs(lo) * 1e-3)), False
            yield cmd, flag, repr(lo + (hi or 1.0) * 1e-6 if lo_open else lo), True
            if hi is not None:
                yield cmd, flag, repr(hi), True
                yield cmd, flag, repr(hi * (1 + 1e-3)), False


PROBES = list(_probes())


@pytest.mark.parametrize("cmd,flag,value,ok", PROBES, ids=[f"{c}{f}={v}" for c, f, v, _ in PROBES])
def test_help_range_holds_at_both_ends(cmd, flag, value, ok, monkeypatch, tmp_path, capsys):
    from flapgym.sim import simulate as S

    def reached(*a, **k):
        raise Reached

    monkeypatch.setattr(S.Simulator, "__init__", reached)
    monkeypatch.chdir(tmp_path)
    flag, _, n = flag.partition("*")  # an option of n values: the value n times
    argv = [cmd, *BASE.get(cmd, []), *EXTRA.get((cmd, flag), []), flag, *[value] * int(n or 1)]
    try:
        rc = main(argv)
    except Reached:
        rc = "reached"
    except SystemExit as e:  # argparse
        rc = e.code
    err = capsys.readouterr().err.strip()
    if ok:
        assert rc == "reached", (argv, rc, err)
    else:
        assert rc == 2 and flag in err and "\n" not in err, (argv, rc, err)
