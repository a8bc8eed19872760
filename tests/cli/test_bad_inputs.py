"""Every CLI command and every file loader, given bad input, answers in one line.

One table: each case is a command line (with ``{name}`` standing for a bad file made by
the ``files`` fixture) and words its error must contain. Every case must exit 2 with one
line on stderr under 300 characters, no traceback, nothing on stdout and nothing written
in the working folder. A second table calls the loaders directly (FlapgymValueError from
the API). A third runs the expensive inputs (alias bomb, huge files, many keys, deep
nesting) in a child process and bounds its CPU time and memory.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import flapgym
from flapgym.baselines.optimizer import load_settings
from flapgym.cli import build_parser, main
from flapgym.envs.tasks import load_task
from flapgym.model.task import load_task_spec
from flapgym.errors import FlapgymValueError
from flapgym.experiment.mocap import default_data_path, load_mocap
from flapgym.model.insect import _DATA as INSECT_DATA
from flapgym.model.insect import load_insect

MAX_LINE = 300


def _gait_dict() -> dict:
    return flapgym.load_gait("monarch-hover").to_dict()


def _insect_dict() -> dict:
    return yaml.safe_load((INSECT_DATA / "monarch.yaml").read_text())


def _alias_bomb() -> str:
    lines = ["a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 10)]
    return "\n".join(lines) + "\nf: *a9\n"


def _mocap_lines() -> list[str]:
    return default_data_path().read_text().splitlines()


def _mocap_scaled(col_from: str, col_to: str) -> str:
    """The shipped trial with its header's unit suffixes renamed (values unchanged)."""
    out = []
    for ln in _mocap_lines():
        if ln.startswith("frame,"):
            ln = ln.replace(col_from, col_to)
        out.append(ln)
    return "\n".join(out) + "\n"


def _make_files(d: Path) -> dict[str, Path]:
    f: dict[str, Path] = {}

    def put(name: str, data: str | bytes) -> None:
        p = d / name
        p.write_bytes(data if isinstance(data, bytes) else data.encode())
        f[name.rsplit(".", 1)[0]] = p

    put("binary.yaml", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe")
    put("latin1.yaml", "notes: 'caf\xe9'\n".encode("latin-1"))
    put("syntax.yaml", "f: [1, 2\nbeta: 0.1\n")
    put("pytag.yaml", "f: !!python/object/apply:os.system ['echo owned']\n")
    put("bomb.yaml", _alias_bomb())
    put("huge.yaml", "# padding\n" * 200_000)  # 2 MB
    g = _gait_dict()
    g["f"] = "1e6"
    put("yaml11.yaml", yaml.safe_dump(g).replace("'1e6'", "1e6"))
    g = _gait_dict()
    g["v0"] = [0.0] * 200_000
    put("bigv0.json", json.dumps(g))
    g = _gait_dict()
    g.update({f"k{i}": i for i in range(60_000)})
    put("keys.yaml", yaml.safe_dump(g))
    put("deep.yaml", "[" * 200_000)  # 200 kB: libyaml stops at 1000 levels
    put("deep100.yaml", "a: " + "[" * 100 + "]" * 100 + "\n")  # flapgym stops at 64
    put("list.yaml", "- 1\n- 2\n")
    (d / "folder.yaml").mkdir()
    f["folder"] = d / "folder.yaml"
    put("plainfile.txt", "not a folder\n")
    # insects
    for name, change in {
        "negchord": lambda t: t[3].__setitem__(1, -0.5),
        "swapped": lambda t: [row.__setitem__(slice(2, 4), [row[3], row[2]]) for row in t],
        "zerolength": lambda t: [row.__setitem__(0, 0.0) for row in t],
    }.items():
        ins = _insect_dict()
        change(ins["chord_table"])
        put(f"{name}.yaml", yaml.safe_dump(ins))
    ins = _insect_dict()
    ins["masses"] = "abc"
    put("massesabc.yaml", yaml.safe_dump(ins))
    ins = _insect_dict()
    ins["f_n"] = "1e6"
    put("insect_yaml11.yaml", yaml.safe_dump(ins).replace("'1e6'", "1e6"))
    # optimizer configs
    put("cfg_unknown.yaml", "starts: 2\nbogus: 1\n")
    put("cfg_starts.yaml", "starts: -1\n")
    put("cfg_settings.yaml", "settings: abc\n")
    # motion capture
    put("mm_as_m.csv", _mocap_scaled("_mm", "_m"))
    put("s_as_ms.csv", _mocap_scaled("time_s", "time_ms"))
    lines = _mocap_lines()
    i = next(k for k, ln in enumerate(lines) if ln.startswith("frame,")) + 5
    short = lines.copy()
    short[i] = ",".join(short[i].split(",")[:10])
    put("shortrow.csv", "\n".join(short) + "\n")
    text = default_data_path().read_text()
    put("cut.csv", text[: text.rstrip("\n").rfind(",") - 3])
    put("binarycsv.csv", b"frame,time_s\n\xff\xfe\x00\x01\n")
    # issue 31: gaits outside the bounds, a non-integer psi_N, a repeated key, implausible insects
    for name, change in {"thetaC1e6": {"theta_C": 1.0e6}, "f10k": {"f": 1.0e4}, "psiN25": {"psi_N": 2.5},
                         "fall": {"v0": [0.0, 0.0, 3.0]}}.items():
        g = _gait_dict()
        g.update(change)
        put(f"{name}.yaml", yaml.safe_dump(g))
    put("dupkey.yaml", yaml.safe_dump(_gait_dict()) + "f: 20.0\n")
    put("monarch_opt.yaml", yaml.safe_dump(_gait_dict()))
    for name, change in {"heavy": lambda d: d["masses"].__setitem__("m_B", 1.0e6),
                         "tinywing": lambda d: d.__setitem__("length_unit", 1.0e-8),
                         "neg_unit": lambda d: d.__setitem__("length_unit", -0.01)}.items():
        ins = _insect_dict()
        change(ins)
        put(f"{name}.yaml", yaml.safe_dump(ins))
    lines = _mocap_lines()
    i = next(k for k, ln in enumerate(lines) if ln.startswith("frame,"))
    head = lines[i].split(",")
    row = lines[i + 7].split(",")
    row[head.index("T1_x_mm")] = "1e7"
    glitch = lines.copy()
    glitch[i + 7] = ",".join(row)
    put("glitch.csv", "\n".join(glitch) + "\n")
    row[head.index("T1_x_mm")] = "1e300"
    glitch[i + 7] = ",".join(row)
    put("glitch300.csv", "\n".join(glitch) + "\n")
    (d / "notarun").mkdir()
    (d / "notarun" / "notes.txt").write_text("my notes\n")
    f["notarun"] = d / "notarun"
    cmp = d / "cmp_corrupt"
    cmp.mkdir()
    (cmp / "compare.json").write_text("{not json")
    f["cmp_corrupt"] = cmp
    return f


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("inputs")
    return _make_files(d)


@pytest.fixture
def files(inputs, tmp_path, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    return inputs, work


BAD_FILES = ["binary", "latin1", "folder", "syntax", "pytag", "bomb", "huge", "deep", "list"]
# (command, words) per kind of bad file: what the message must say
FILE_WORDS = {
    "binary": ["not UTF-8"], "latin1": ["not UTF-8"], "folder": ["directory"], "syntax": ["syntax error", "line"],
    "pytag": ["!!python", "not allowed"], "bomb": ["aliases", "not allowed"], "huge": ["limit", "bytes"],
    "deep": ["line 1", "nest"], "list": ["mapping"],
}

OUT_BAD = {  # an output path and what the message must say
    "proc": ("/proc/flapgym-nope/{leaf}", ["cannot write"]),
    "under_file": ("{plainfile}/{leaf}", ["is a file"]),
}

CASES: list[tuple[str, list[str], list[str]]] = []


def case(cid: str, argv: list[str], words: list[str]) -> None:
    CASES.append((cid, argv, words))


for kind in BAD_FILES:
    words = FILE_WORDS[kind]
    case(f"simulate-gait-{kind}", ["simulate", "--gait", f"{{{kind}}}"], words)
    case(f"simulate-insect-{kind}", ["simulate", "--gait", "monarch-hover", "--insect", f"{{{kind}}}"], words)
    case(f"floquet-gait-{kind}", ["floquet", "--gait", f"{{{kind}}}"], words)
    case(f"optimize-config-{kind}", ["optimize", "--insect", "monarch", "--task", "hover", "--config", f"{{{kind}}}",
                                     "--out", "run"], words)
    if kind in ("binary", "latin1", "folder"):  # the CSV reader's kin (YAML kinds are YAML-only)
        case(f"experiment-data-{kind}", ["experiment", "--data", f"{{{kind}}}"], words)
case("bench-gait-binary", ["bench", "--gait", "{binary}"], ["not UTF-8"])
# the free thorax (issue 28): its model name and initial state
case("simulate-body-unknown", ["simulate", "--gait", "monarch-hover", "--body", "floating"],
     ["--body", "prescribed, free", "'floating'"])
case("bench-body-unknown", ["bench", "--body", "loose"], ["--body", "prescribed, free"])
case("simulate-R0-not-orthogonal", ["simulate", "--gait", "monarch-hover", "--body", "free", "--R0",
                                    "1", "0", "0", "0", "1", "0", "0", "0.1", "1"], ["--R0", "rotation matrix"])
case("simulate-R0-reflection", ["simulate", "--gait", "monarch-hover", "--body", "free", "--R0",
                                "1", "0", "0", "0", "1", "0", "0", "0", "-1"], ["--R0", "det R = +1"])
case("simulate-R0-nan", ["simulate", "--gait", "monarch-hover", "--body", "free", "--R0",
                         "1", "0", "0", "0", "nan", "0", "0", "0", "1"], ["--R0", "finite"])
case("simulate-omega0-nan", ["simulate", "--gait", "monarch-hover", "--body", "free", "--omega0", "0", "nan", "0"],
     ["--omega0", "finite", "rad/s"])
case("simulate-R0-prescribed", ["simulate", "--gait", "monarch-hover", "--omega0", "0", "1", "0"],
     ["--omega0", "--body free"])
# the passive abdomen (issue 28, item 1): its flags
case("simulate-spring-without-passive", ["simulate", "--gait", "monarch-hover", "--k", "1e-4"],
     ["--k", "--passive-abdomen"])
case("simulate-passive-and-fixed", ["simulate", "--gait", "monarch-hover", "--passive-abdomen", "--no-abdomen"],
     ["--no-abdomen", "--passive-abdomen"])
case("simulate-passive-negative-c", ["simulate", "--gait", "monarch-hover", "--body", "free", "--passive-abdomen",
                                     "--c=-1e-6"], ["--c", ">= 0", "--allow-negative"])
case("simulate-passive-nan-k", ["simulate", "--gait", "monarch-hover", "--passive-abdomen", "--k", "nan"], ["--k"])
case("simulate-passive-other-gait", ["simulate", "--gait", "hawkmoth-hover", "--passive-abdomen"],
     ["--k, --c and --tau0", "monarch-hover"])
case("floquet-passive-prescribed", ["floquet", "--gait", "monarch-hover", "--passive-abdomen"],
     ["--passive-abdomen", "--body free"])
case("simulate-gait-yaml11", ["simulate", "--gait", "{yaml11}"], ["gait.f", "1.0e6"])
case("simulate-gait-deep100", ["simulate", "--gait", "{deep100}"], ["line 1", "more than 64 levels"])
case("simulate-gait-bigv0", ["simulate", "--gait", "{bigv0}"], ["limit"])
case("simulate-gait-keys", ["simulate", "--gait", "{keys}"], ["unknown key", "more", "allowed: f, beta, phi_m/K/0"])
case("simulate-gait-missing", ["simulate", "--gait", "nope-hover"], ["unknown gait", "monarch-hover"])
for name, words in {"negchord": ["row 4", "chord c", "> 0"], "swapped": ["leading edge", "c_LE > c_TE"],
                    "zerolength": ["r must", "wing length"], "massesabc": ["masses", "m_B, m_A, m_R"],
                    "insect_yaml11": ["f_n", "1.0e6"]}.items():
    case(f"simulate-insect-{name}", ["simulate", "--gait", "monarch-hover", "--insect", f"{{{name}}}"], words)
for name, words in {"cfg_unknown": ["bogus", "allowed:"], "cfg_starts": ["starts", "positive integer"],
                    "cfg_settings": ["settings must be a mapping"]}.items():
    case(f"optimize-config-{name}", ["optimize", "--insect", "monarch", "--task", "hover", "--config", f"{{{name}}}",
                                     "--out", "run"], words)
for name, words in {"mm_as_m": ["from the thorax", "_m really in m"], "s_as_ms": ["m/s", "time_ms really in"],
                    "shortrow": ["10 of the header's 38 cells"], "cut": ["cut short"]}.items():
    case(f"experiment-data-{name}", ["experiment", "--data", f"{{{name}}}"], words)
# counts and numbers
G = ["simulate", "--gait", "monarch-hover"]
case("simulate-periods-huge", G + ["--periods", "1000000000"], ["--periods", "[1, 10000]"])
case("simulate-periods-0", G + ["--periods", "0"], ["--periods", "[1, 10000]"])
case("simulate-samples-huge", G + ["--samples", "1000000000"], ["--samples", "[3, 100001]"])
case("simulate-samples-1", G + ["--samples", "1"], ["--samples", "[3, 100001]"])
case("simulate-product", G + ["--periods", "10000", "--samples", "1001"], ["--periods x --samples", "2000000"])
case("simulate-periods-text", G + ["--periods", "many"], ["--periods", "invalid int"])
case("simulate-frame-choice", G + ["--body-rate-frame", "sideways"], ["--body-rate-frame", "'paper'"])
case("bench-repeats-0", ["bench", "--repeats", "0"], ["--repeats", "[1, 1000]"])
case("bench-batch-0", ["bench", "--batch", "0"], ["--batch", "[1, 4096]"])
case("bench-seconds-neg", ["bench", "--seconds", "-1"], ["--seconds", "(0, 60]"])
case("bench-seconds-nan", ["bench", "--seconds", "nan"], ["--seconds", "(0, 60]"])
case("passive-k-neg", ["passive", "--k", "-1"], ["--k must be >= 0", "--allow-negative"])
case("passive-c-neg", ["passive", "--c=-1e-7"], ["--c must be >= 0", "--allow-negative"])
case("passive-k-huge", ["passive", "--k", "1e9"], ["--k", "[-1, 1]"])
case("passive-wingbeats-1", ["passive", "--wingbeats", "1"], ["--wingbeats", "[2, 2000]"])
case("passive-wingbeats-huge", ["passive", "--wingbeats", "1000000000"], ["--wingbeats", "[2, 2000]"])
case("floquet-rtol-0", ["floquet", "--rtol", "0"], ["--rtol", "(0, 0.001]"])
case("floquet-start-neg", ["floquet", "--start-periods", "-1"], ["--start-periods", "[0, 1000]"])
case("floquet-v0-nan", ["floquet", "--v0", "nan", "0", "0"], ["--v0[0]", "[-10, 10]"])
case("floquet-compare-gait", ["floquet", "--compare-insects", "--gait", "monarch-hover"], ["--compare-insects"])
case("optimize-insect", ["optimize", "--insect", "moth", "--task", "hover", "--out", "run"], ["moth", "monarch"])
case("optimize-task", ["optimize", "--insect", "monarch", "--task", "glide", "--out", "run"], ["glide", "hover"])
case("optimize-starts-0", ["optimize", "--insect", "monarch", "--task", "hover", "--starts", "0", "--out", "run"],
     ["--starts", "positive"])
case("optimize-budget-neg", ["optimize", "--insect", "monarch", "--task", "hover", "--budget-s", "-1",
                             "--out", "run"], ["--budget-s", "positive"])
case("optimize-resume-no-out", ["optimize", "--insect", "monarch", "--task", "hover", "--resume"],
     ["--resume needs --out DIR"])
case("optimize-speed-nan", ["optimize", "--insect", "monarch", "--task", "cruise", "--speed", "nan", "--out", "run"],
     ["--speed", ">= 0 m/s", "nan"])
case("optimize-free-cruise", ["optimize", "--insect", "monarch", "--task", "cruise", "--speed", "1", "--body", "free",
                              "--out", "run"], ["--body free", "hover or climb", "cruise"])
case("optimize-body-unknown", ["optimize", "--insect", "monarch", "--task", "hover", "--body", "floating",
                               "--out", "run"], ["--body", "prescribed", "free", "floating"])
case("optimize-thorax-row-prescribed", ["optimize", "--insect", "monarch", "--task", "hover", "--thorax-row",
                                        "virtual-work", "--out", "run"], ["--thorax-row", "--body free"])
case("optimize-free-reduced", ["optimize", "--insect", "monarch", "--task", "hover", "--body", "free",
                               "--formulation", "reduced", "--out", "run"], ["--body free", "full"])
case("optimize-speed-missing", ["optimize", "--insect", "monarch", "--task", "cruise", "--out", "run"],
     ["--task cruise needs --speed"])
case("envelope-speed-neg", ["envelope", "--speeds", "0", "-1", "--out", "run"], ["--speeds", ">= 0 m/s", "-1"])
case("envelope-climb-angle", ["envelope", "--climb-angle", "95", "--out", "run"], ["--climb-angle", "[-90, 90]"])
case("envelope-starts-0", ["envelope", "--starts", "0", "--out", "run"], ["--starts", "[1, "])
case("lqr-gait-binary", ["lqr", "--gait", "{binary}"], ["not UTF-8"])
case("lqr-insect-syntax", ["lqr", "--insect", "{syntax}"], ["syntax error", "line"])
case("robustness-trials-0", ["robustness", "--trials", "0"], ["--trials", "[1, 100000]"])
case("agents-config-bogus", ["agents-config", "--bogus"], ["unrecognized arguments: --bogus"])
case("warmup-only-bogus", ["warmup", "--only", "bogus"], ["--only", "invalid choice", "prescribed"])
case("reproduce-only", ["reproduce", "--only", "bogus", "--out", "rep"], ["bogus", "table1"])
case("reproduce-rl", ["reproduce", "--rl", "{folder}", "--out", "rep"], ["--rl", "compare.json"])
# issue 31: one validation for every entry point (the same file, the same answer)
for cmd in (["simulate"], ["floquet"], ["lqr"]):
    c = cmd[0]
    icmd = cmd + (["--gait", "{monarch_opt}"] if c == "simulate" else [])  # simulate needs a gait
    case(f"{c}-gait-thetaC1e6", cmd + ["--gait", "{thetaC1e6}"], ["gait.theta_C = 1e+06 is outside its bounds [0, 3]",
                                                                   "--allow-out-of-bounds"])
    case(f"{c}-gait-f10k", cmd + ["--gait", "{f10k}"], ["gait.f = 10000 is outside its bounds", "for the monarch"])
    case(f"{c}-gait-fall", cmd + ["--gait", "{fall}"], ["gait.v0[2] = 3 m/s is outside its bounds [-2.0, 2.0]"])
    case(f"{c}-gait-psiN25", cmd + ["--gait", "{psiN25}"], ["gait.psi_N must be an integer, 1 or 2, got 2.5"])
    case(f"{c}-gait-dupkey", cmd + ["--gait", "{dupkey}"], ["line", "key 'f' appears twice"])
    case(f"{c}-gait-missing", cmd + ["--gait", "nope/gait.yaml"], ["'nope/gait.yaml'", "no such file"])
    case(f"{c}-insect-missing", icmd + ["--insect", "nope/moth.yaml"], ["'nope/moth.yaml'", "no such file"])
    case(f"{c}-insect-heavy", icmd + ["--insect", "{heavy}"], ["total mass", "1e+06", "not an insect's"])
    case(f"{c}-insect-tinywing", icmd + ["--insect", "{tinywing}"], ["wing length l (m) = 6.1e-08", "not an insect's"])
    case(f"{c}-insect-neg-unit", icmd + ["--insect", "{neg_unit}"], ["length_unit must be > 0", "-0.01"])
for c in ("simulate", "floquet", "lqr"):  # a monarch gait on a hawkmoth: the pairing simulate refuses
    case(f"{c}-pairing", [c, "--insect", "hawkmoth", "--gait", "{monarch_opt}"],
         ["gait.f", "for the hawkmoth", "f fits the monarch"])
case("lqr-default-gait-pairing", ["lqr", "--insect", "hawkmoth"], ["for the hawkmoth", "f fits the monarch"])
case("lqr-position-scale", ["lqr", "--position-scale", "-1"], ["--position-scale", "(0, 1000]"])
case("lqr-inputs", ["lqr", "--inputs", "bogus"], ["--inputs", "unknown LQR input 'bogus'"])
case("lqr-body", ["lqr", "--body", "tumbling"], ["--body must be one of prescribed, free", "'tumbling'"])
case("lqr-attitude-scale-prescribed", ["lqr", "--attitude-scale", "0.1"], ["--attitude-scale", "needs --body free"])
case("lqr-free-climb-default", ["lqr", "--body", "free", "--task", "monarch-climb"], ["--body free", "--gait"])
case("lqr-rate-scale", ["lqr", "--body", "free", "--rate-scale", "0"], ["--rate-scale", "(0, 1000]"])
case("lqr-difference-prescribed", ["lqr", "--inputs", "dphi_m"], ["--inputs", "'dphi_m'", "--body free"])
case("simulate-dphi-m", ["simulate", "--gait", "monarch-hover", "--dphi-m", "2"],
     ["--dphi-m = 2", "dphi_m must lie in [-1.2146, 1.2146]"])
case("simulate-dtheta-0-nan", ["simulate", "--gait", "monarch-hover", "--dtheta-0", "nan"], ["--dtheta-0", "finite"])
case("floquet-rtol-above", ["floquet", "--rtol", "0.002"], ["--rtol", "(0, 0.001]"])
# checks before the work
case("robustness-plot-file", ["robustness", "--plot", "{plainfile}"], ["--plot", "not a directory"])
case("robustness-seed-neg", ["robustness", "--seed", "-1"], ["--seed", "[0, 4294967295]"])
case("robustness-trials-huge", ["robustness", "--trials", "1000000000"], ["--trials", "[1, 100000]"])
case("robustness-num-envs-huge", ["robustness", "--num-envs", "100000"], ["--num-envs", "[1, 4096]"])
case("robustness-controller-missing", ["robustness", "--controller", "open-loop", "nope.zip"], ["nope.zip", "no such file"])
case("robustness-gust-neg", ["robustness", "--gust-std", "-1"], ["--gust-std", "[0, 10]"])
case("reproduce-rl-corrupt", ["reproduce", "--rl", "{cmp_corrupt}", "--out", "rep"], ["compare.json", "JSON syntax error"])
case("optimize-resume-not-a-run", ["optimize", "--insect", "monarch", "--task", "hover", "--resume", "--out",
                                   "{notarun}"], ["is not an optimize run", "no config.json"])
case("experiment-glitch", ["experiment", "--data", "{glitch}"], ["line", "column 'T1_x_mm'", "MADs", "--allow-outliers"])
case("experiment-glitch300", ["experiment", "--data", "{glitch300}"], ["1e300", "MADs"])
case("experiment-data-missing", ["experiment", "--data", "nope.csv"], ["nope.csv", "no such file"])
# output paths: checked before the work
for oid, (tmpl, words) in OUT_BAD.items():
    case(f"simulate-out-{oid}", G + ["--out", tmpl.format(leaf="x.npz", plainfile="{plainfile}")], ["--out", *words])
    case(f"simulate-plot-{oid}", G + ["--plot", tmpl.format(leaf="x.png", plainfile="{plainfile}")], ["--plot", *words])
    case(f"passive-plot-{oid}", ["passive", "--plot", tmpl.format(leaf="x.png", plainfile="{plainfile}")],
         ["--plot", *words])
    case(f"floquet-plot-{oid}", ["floquet", "--plot", tmpl.format(leaf="d", plainfile="{plainfile}")],
         ["--plot", *words])
    case(f"experiment-out-{oid}", ["experiment", "--out", tmpl.format(leaf="d", plainfile="{plainfile}")],
         ["--out", *words])
    case(f"reproduce-out-{oid}", ["reproduce", "--quick", "--out", tmpl.format(leaf="d", plainfile="{plainfile}")],
         ["--out", *words])
    case(f"optimize-out-{oid}", ["optimize", "--insect", "monarch", "--task", "hover",
                                 "--out", tmpl.format(leaf="d", plainfile="{plainfile}")], ["--out", *words])
    case(f"envelope-out-{oid}", ["envelope", "--out", tmpl.format(leaf="d", plainfile="{plainfile}")], ["--out", *words])
case("simulate-out-suffix", G + ["--out", "series.txt"], ["--out", ".npz or .csv"])
case("simulate-out-folder", G + ["--out", "{folder}"], ["--out", "is a directory"])
case("simulate-plot-suffix", G + ["--plot", "fig.gif"], ["--plot", ".png"])
case("experiment-out-file", ["experiment", "--out", "{plainfile}"], ["--out", "not a directory"])
case("reproduce-out-file", ["reproduce", "--quick", "--out", "{plainfile}"], ["--out", "not a directory"])
case("floquet-plot-file", ["floquet", "--plot", "{plainfile}"], ["--plot", "not a directory"])
case("optimize-out-file", ["optimize", "--insect", "monarch", "--task", "hover", "--out", "{plainfile}"],
     ["--out", "not a directory"])


def _tree(d: Path) -> list[str]:
    return sorted(str(p.relative_to(d)) for p in d.rglob("*"))


@pytest.mark.parametrize("cid,argv,words", CASES, ids=[c[0] for c in CASES])
def test_bad_input_one_line_exit_2(cid, argv, words, files, capsys):
    f, work = files
    args = [a.format(**{k: str(v) for k, v in f.items()}) for a in argv]
    before = _tree(work.parent)
    try:
        rc = main(args)
    except SystemExit as e:  # argparse
        rc = e.code
    cap = capsys.readouterr()
    err = cap.err.strip()
    assert rc == 2, (rc, err, cap.out[-300:])
    assert "\n" not in err and 0 < len(err) < MAX_LINE, err
    assert "Traceback" not in err and cap.out == "", (err, cap.out[:300])
    for w in words:
        assert w in err, (w, err)
    assert _tree(work.parent) == before, "something was written"


def test_nothing_written_check_can_fail(files):
    """The tree comparison above sees a file written in the working folder."""
    _, work = files
    before = _tree(work.parent)
    (work / "x.npz").write_bytes(b"")
    assert _tree(work.parent) != before


def test_every_command_has_cases():
    """A new subcommand needs rows in CASES."""
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    covered = {c[1][0] for c in CASES}
    assert set(sub.choices) <= covered, sorted(set(sub.choices) - covered)


LOADERS = {
    "gait": flapgym.load_gait,
    "insect": load_insect,
    "optimizer config": load_settings,
    "motion-capture": load_mocap,
    "task": load_task,
    "task spec": load_task_spec,
}


@pytest.mark.parametrize("loader", sorted(LOADERS))
@pytest.mark.parametrize("kind", ["binary", "latin1", "folder", "syntax", "pytag", "bomb", "huge"])
def test_loaders_raise_flapgym_value_error(loader, kind, inputs, tmp_path):
    p = inputs[kind]
    if loader in ("insect", "task", "task spec", "motion-capture"):
        # these find files by suffix: give the bad content the suffix they read
        q = tmp_path / "x" / (p.stem + (".csv" if loader == "motion-capture" else ".yaml"))
        q.parent.mkdir(exist_ok=True)
        if p.is_dir():
            q.mkdir()
        else:
            q.write_bytes(p.read_bytes())
        p = q
    if loader == "motion-capture" and kind not in ("binary", "latin1", "folder"):
        return  # YAML-only inputs; the CSV size limit is 64 MB (MAX_CSV_BYTES), tested below
    with pytest.raises(FlapgymValueError) as ei:
        LOADERS[loader](p)
    msg = str(ei.value)
    assert "\n" not in msg and len(msg) < MAX_LINE, msg
    assert p.name in msg, msg
    for w in FILE_WORDS[kind]:
        assert w in msg, (w, msg)


def test_insect_api_named_errors():
    from flapgym.model.insect import insect_from_dict

    d = _insect_dict()
    d["chord_table"][5][1] = -1.0
    with pytest.raises(FlapgymValueError, match=r"row 6: chord c = -1 must be > 0"):
        insect_from_dict(d, source="mine.yaml")
    d = _insect_dict()
    d["dimensions"] = [1, 2]
    with pytest.raises(FlapgymValueError, match=r"mine.yaml: dimensions must be a mapping with keys h_B"):
        insect_from_dict(d, source="mine.yaml")


def test_csv_size_limit(tmp_path, monkeypatch):
    import flapgym._files as F

    monkeypatch.setattr(F, "MAX_CSV_BYTES", 1000)
    with pytest.raises(FlapgymValueError, match=r"trial196.csv' is 29883 bytes; the limit is 1000 bytes"):
        load_mocap(default_data_path())


def test_simulate_plot_into_folder(files, capsys):
    """--plot DIR writes DIR/<gait>.png and says so."""
    _, work = files
    (work / "figs").mkdir()
    assert main(["simulate", "--gait", "monarch-hover", "--plot", "figs"]) == 0
    out = capsys.readouterr().out
    assert (work / "figs" / "monarch-hover.png").is_file()
    assert f"plot written to {Path('figs') / 'monarch-hover.png'}" in out
    assert _tree(work) == ["figs", "figs/monarch-hover.png"]


_CHILD = r"""
import resource, sys, time
from flapgym.errors import FlapgymValueError
from {mod} import {fn} as load
rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t = time.process_time()
try:
    load(sys.argv[1])
    print("accepted")
except FlapgymValueError as e:
    print("refused", len(str(e)))
print(time.process_time() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0)
"""


@pytest.mark.parametrize("kind,mod,fn", [
    ("bomb", "flapgym.model.gait", "load_gait"), ("keys", "flapgym.model.gait", "load_gait"),
    ("bigv0", "flapgym.model.gait", "load_gait"), ("deep", "flapgym.model.gait", "load_gait"),
    ("huge", "flapgym.model.insect", "load_insect"), ("bomb", "flapgym.model.insect", "load_insect"),
])
def test_expensive_inputs_bounded(kind, mod, fn, inputs):
    """Alias bombs, 60,000 keys, a 200,000-element v0, 200,000 nested brackets: seconds of CPU, peak memory up by < 200 MB."""
    r = subprocess.run([sys.executable, "-c", _CHILD.format(mod=mod, fn=fn), str(inputs[kind])],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    status, n, *_ = r.stdout.split()
    cpu, rss_kb = map(float, r.stdout.splitlines()[1].split())
    assert status == "refused" and int(n) < MAX_LINE, r.stdout
    assert cpu < 20.0, f"{cpu:.1f} s CPU"
    assert rss_kb < 200_000, f"peak memory grew by {rss_kb / 1e3:.0f} MB"


def test_passive_law_negative_needs_asking():
    """A negative k or c is refused unless asked for; the paper's negative climb damping stays runnable."""
    from flapgym.passive import FITTED, SpringDamperLaw

    with pytest.raises(FlapgymValueError, match=r"spring-damper c must be >= 0, got -1e-07.*allow_negative=True"):
        SpringDamperLaw(1e-4, -1e-7, 0.0)
    with pytest.raises(FlapgymValueError, match=r"spring-damper k must be >= 0"):
        SpringDamperLaw(-1.0, 0.0, 0.0)
    assert SpringDamperLaw(1e-4, -1e-7, 0.0, allow_negative=True).c == -1e-7
    law = SpringDamperLaw.paper("climb")
    assert (law.k, law.c, law.tau_0) == FITTED["climb"] and law.c < 0


# -- issue 31: the env contract and the API take the same validation ---------------------------------------

def _vec(**kw):
    import gymnasium as gym

    import flapgym.envs  # noqa: F401

    return gym.make_vec("flapgym/MonarchHover-v0", num_envs=kw.pop("num_envs", 2), **kw)


ENV_CASES = {  # case: (call, exception, words)
    "num_envs-float": (lambda: _vec(num_envs=2.5), FlapgymValueError, ["num_envs must be an integer >= 1, got 2.5"]),
    "sim_rtol-0": (lambda: _vec(sim_rtol=0.0), FlapgymValueError, ["sim_rtol must be a number in (0, 0.001]"]),
    "action_params-empty": (lambda: _vec(action_params=[]), FlapgymValueError,
                            ["action_params must name at least one gait parameter", "allowed: f, beta"]),
    "kick_window-past-episode": (
        lambda: __import__("gymnasium").make("flapgym/MonarchHoverGust-v0", kick_window=(5, 500)),
        FlapgymValueError, ["kick_window (5, 500) reaches past the episode", "at most 119"]),
    "vector-step-before-reset": (lambda: _vec().step(__import__("numpy").zeros((2, 17))), RuntimeError,
                                 ["call reset() before step()"]),
    "vector-reset-unknown-option": (lambda: _vec().reset(options={"reset_maks": None}), FlapgymValueError,
                                    ["unknown reset option(s) ['reset_maks']", "allowed: ['reset_mask']"]),
    "single-reset-unknown-option": (
        lambda: __import__("gymnasium").make("flapgym/MonarchHover-v0").reset(options={"v0": [0, 0, 0]}),
        FlapgymValueError, ["unknown reset option(s) ['v0']", "allowed: none"]),
    "api-floquet-bounds": (lambda: flapgym.floquet("monarch", flapgym.load_gait("monarch-hover").replace(theta_C=1e6)),
                           FlapgymValueError, ["gait.theta_C = 1e+06 is outside its bounds"]),
    "api-lqr-pairing": (lambda: __import__("flapgym.baselines.lqr", fromlist=["x"]).design_lqr("hawkmoth"),
                        FlapgymValueError, ["for the hawkmoth", "f fits the monarch"]),
    "env-nominal-gait-pairing": (
        lambda: __import__("gymnasium").make("flapgym/MonarchHover-v0", nominal_gait="hawkmoth-hover"),
        FlapgymValueError, ["nominal_gait: gait.f", "for the monarch", "f fits the hawkmoth"]),
    "api-psiN": (lambda: flapgym.load_gait("monarch-hover").replace(psi_N=2.5), FlapgymValueError,
                 ["gait.psi_N must be an integer"]),
}


@pytest.mark.parametrize("cid", sorted(ENV_CASES))
def test_env_and_api_bad_input(cid):
    call, exc, words = ENV_CASES[cid]
    with pytest.raises(exc) as ei:
        call()
    msg = str(ei.value)
    assert "\n" not in msg and len(msg) < MAX_LINE, msg
    for w in words:
        assert w in msg, (w, msg)


def test_allow_out_of_bounds_is_stated_in_the_results(inputs, capsys):
    """--allow-out-of-bounds flies an out-of-bounds gait as an experiment, and the output says so."""
    assert main(["simulate", "--gait", str(inputs["fall"]), "--allow-out-of-bounds", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["settings"]["out_of_bounds"] == ["gait.v0[2] = 3 m/s is outside its bounds [-2.0, 2.0]"]
    r = flapgym.floquet("monarch", str(inputs["fall"]), allow_out_of_bounds=True)
    assert any(w.startswith("out of bounds (allow_out_of_bounds): gait.v0[2]") for w in r.warnings)
    assert "out_of_bounds" not in flapgym.simulate("monarch", "monarch-hover").settings


@pytest.mark.parametrize("sep", [",", ";", "\t", "bom"])
def test_mocap_bom_and_separators_are_read(sep, tmp_path):
    """A CSV with a UTF-8 byte-order mark, or ';' or tab separators, reads as the comma file does."""
    text = default_data_path().read_text()
    text = "\ufeff" + text if sep == "bom" else text.replace(",", sep)
    p = tmp_path / "trial.csv"
    p.write_text(text, encoding="utf-8")
    a, b = load_mocap(p), load_mocap()
    assert np.array_equal(a.t, b.t) and all(np.array_equal(a.markers[k], b.markers[k]) for k in b.markers)


def test_mocap_glitch_allowed_is_listed(inputs):
    rec = load_mocap(inputs["glitch"], allow_outliers=True)
    assert len(rec.outliers) == 1 and "column 'T1_x_mm': 1e7" in rec.outliers[0]
    assert load_mocap().outliers == ()  # the shipped trial has none


def test_shipped_insects_are_plausible():
    from flapgym.model.insect import check_plausible_insect, insect_names

    for n in insect_names():
        check_plausible_insect(load_insect(n), n)
