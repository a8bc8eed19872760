"""The free-flight results of docs/free_flight.md: compute them, store them, write the docs block.

    python benchmarks/free_flight.py --out benchmarks/results/free_flight               # compute (a few CPU minutes)
    python benchmarks/free_flight.py --out benchmarks/results/free_flight --write-docs  # also the docs block
    python benchmarks/free_flight.py --out benchmarks/results/free_flight --docs-only --write-docs

Each part is written to ``OUT/<part>.json`` as soon as it is done, and a rerun keeps every
part already there (``--fresh`` computes them again), so an interrupted run loses nothing.
Parts: ``published`` (:func:`flapgym.stability.free_flight.published_free_flight`: the
published gaits flown free, pitch after 1, 2, 5 wingbeats and the hidden pitching moment),
``floquet`` (:func:`flapgym.stability.free_floquet.free_floquet` of the published hover
and climb wingbeats, abdomen undulating and fixed) and ``orbits``
(:func:`flapgym.stability.free_floquet.published_free_orbits`: periodic free orbits of the
published wing and abdomen motion and their multipliers) and ``trim``
(:func:`flapgym.stability.free_flight.trim_rows`: the shipped free trims of ``flapgym optimize
--body free`` against the prescribed optima, the live monarch's pitch, their multipliers; with
``--trim-runs DIR`` the optimizer runs' summaries ``DIR/<case>/result.json`` and CPU seconds
``DIR/cpu.json`` are stored with it). ``--write-docs`` replaces the block
between ``<!-- free-flight:begin -->`` and ``<!-- free-flight:end -->`` of docs/free_flight.md
with the tables built from ``OUT/*.json``. Nothing is written outside ``OUT`` but that block.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BEGIN, END = "<!-- free-flight:begin -->", "<!-- free-flight:end -->"
PARTS = ("published", "floquet", "orbits", "trim")


def trim_runs(runs: Path | None) -> list[dict]:
    """Summaries of the free-trim optimizer runs in ``runs/<case>/result.json`` (status, message, J,
    starts, closest) with their CPU seconds from ``runs/cpu.json`` (case -> s), if given."""
    if runs is None or not runs.is_dir():
        return []
    from flapgym.baselines.files import read_starts
    from flapgym.baselines.optimizer import _closest

    cpu = json.loads((runs / "cpu.json").read_text()) if (runs / "cpu.json").exists() else {}
    out = []
    for c in sorted(runs.glob("*/config.json")):
        p = c.parent / "result.json"
        if p.exists():
            d = json.loads(p.read_text())
            out.append({"case": d["problem"]["case"], "status": d["status"], "message": d["message"], "J": d["J"],
                        "starts_done": d["starts_done"], "evaluations": d["evaluations"], "closest": d.get("closest"),
                        "settings": {k: d["settings"].get(k) for k in ("starts", "n_design", "maxiter", "seed", "workers")},
                        "cpu_s": cpu.get(d["problem"]["case"])})
            continue
        # a run stopped before its end: what its starts.jsonl holds (nothing finished is lost)
        cfg = json.loads(c.read_text())
        recs = [r for _, r in sorted(read_starts(c.parent / "starts.jsonl").items())]
        feas = [r for r in recs if r.get("feasible")]
        cl = _closest(recs)
        msg = (f"run stopped after {len(recs)} finished start(s); "
               + (f"best feasible J = {min(r['J'] for r in feas):.6g}" if feas else
                  "no feasible gait" + ("" if cl is None else
                                        f"; smallest periodicity residual {cl['periodicity_residual']:.3g} "
                                        f"(start {cl['start']}, J {cl['J']:.4g}), active: "
                                        + (", ".join(cl["active_bounds"]) or "none"))))
        out.append({"case": cfg["problem"]["case"], "status": None, "message": msg, "J": None, "starts_done": len(recs),
                    "evaluations": sum(int(r.get("n_sim", 0)) for r in recs), "closest": cl,
                    "settings": {k: cfg["settings"].get(k) for k in ("starts", "n_design", "maxiter", "seed", "workers")},
                    "cpu_s": None})
    return out


def compute(part: str, runs: Path | None = None) -> dict:
    if part == "trim":
        from flapgym.stability.free_flight import live_monarch_pitch, trim_rows

        return {"rows": trim_rows(), "live": live_monarch_pitch(), "runs": trim_runs(runs)}
    if part == "published":
        from flapgym.stability.free_flight import published_free_flight

        rows = published_free_flight()
        return {"rows": [{k: v for k, v in r.items() if k != "series"} for r in rows]}
    if part == "orbits":
        from flapgym.stability.free_floquet import published_free_orbits

        return {"rows": published_free_orbits()}
    from flapgym.stability.free_floquet import published_free_floquet

    return {"rows": published_free_floquet()}


def block(out: Path) -> str:
    from flapgym.stability.free_flight import published_table

    parts = []
    cmd = "`python benchmarks/free_flight.py --out benchmarks/results/free_flight --write-docs`"
    p = out / "published.json"
    if p.exists():
        d = json.loads(p.read_text())
        parts += ["**The published gaits flown free** (5 wingbeats from the gait's v0 and thorax law at t = 0):", "",
                  published_table(d["rows"]), ""]
    f = out / "floquet.json"
    if f.exists():
        from flapgym.stability.free_floquet import floquet_table

        d = json.loads(f.read_text())
        parts += ["**Floquet multipliers of the first free wingbeat** (12 tangent coordinates, eq 14 as printed, "
                  "the paper's thorax row):", "", floquet_table(d["rows"]), ""]
    o = out / "orbits.json"
    orbit_rows: list = []  # the passive table's reference orbits too
    if o.exists():
        from flapgym.stability.free_flight import orbit_verdict
        from flapgym.stability.free_floquet import orbit_table

        d = json.loads(o.read_text())
        orbit_rows = d["rows"]
        parts += ["**Periodic free orbits of the published wing and abdomen motion** (Newton shooting on the initial "
                  "pitch, v1, v3, W2; periodic in attitude, velocity and angular velocity, not in position; "
                  "multipliers of the orbit's wingbeat, 12 tangent coordinates less the three position ones, "
                  "eq 14 as printed):", "", orbit_table(d["rows"]), "",
                  orbit_verdict(d["rows"]), ""]
    pv = out / "passive.json"
    if pv.exists():  # written by benchmarks/free_passive.py
        from flapgym.stability.free_passive import passive_markdown

        parts += [passive_markdown(json.loads(pv.read_text()), orbit_rows), ""]
    t = out / "trim.json"
    if t.exists():
        from flapgym.stability.free_flight import trim_table, trim_verdict

        d = json.loads(t.read_text())
        parts += ["**Free trims** (`flapgym optimize --body free`, shipped in `flapgym/data/gaits/optimized/`; J on "
                  "1001 samples at rel 1e-10 from the orbit; the prescribed optimum of the same task and abdomen "
                  "setting beside it; pitch mean and first-harmonic amplitude along the orbit; multipliers of the "
                  "orbit's wingbeat, 12 tangent coordinates less the three position ones; eq 14 as printed, the "
                  "paper's thorax row):", "", trim_table(d["rows"], d.get("live")), "", trim_verdict(d["rows"]), ""]
        for r in d.get("runs", []):
            cpu = "" if r.get("cpu_s") is None else f", {r['cpu_s']:.0f} CPU s"
            parts.append(f"- `{r['case']}` ({r['starts_done']} starts, {r['evaluations']} wingbeats{cpu}): {r['message']}")
        if d.get("runs"):
            parts.append("")
    stamp = json.loads((out / "published.json").read_text()).get("generated", "") if p.exists() else ""
    parts.append(f"Generated by {cmd} ({stamp}) from `benchmarks/results/free_flight/*.json`.")
    return "\n".join(parts)


def write_block(path: Path, text: str) -> None:
    """Replace the text between the free-flight markers of ``path`` with ``text``."""
    from flapgym._files import replace_marked_block
    from flapgym.errors import FlapgymValueError

    try:
        replace_marked_block(path, BEGIN, END, text)
    except FlapgymValueError as e:
        raise SystemExit(f"free_flight.py: error: {e}") from None


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, required=True, help="output folder (everything is written inside it)")
    p.add_argument("--parts", nargs="+", choices=PARTS, default=list(PARTS))
    p.add_argument("--fresh", action="store_true", help="compute every part again")
    p.add_argument("--docs-only", action="store_true", help="compute nothing; build the block from OUT/*.json")
    p.add_argument("--write-docs", action="store_true", help="put the tables into docs/free_flight.md's block")
    p.add_argument("--docs", type=Path, default=ROOT / "docs" / "free_flight.md")
    p.add_argument("--trim-runs", type=Path, default=None,
                   help="folder of the free-trim optimizer runs (<case>/result.json, cpu.json) summarised in trim.json")
    a = p.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    if not a.docs_only:
        from flapgym.baselines.files import atomic_write

        for part in a.parts:
            path = a.out / f"{part}.json"
            if path.exists() and not a.fresh:
                print(f"[{part}] kept: {path}", flush=True)
                continue
            c0 = time.process_time()
            d = compute(part, a.trim_runs)
            d["generated"] = time.strftime("%Y-%m-%d", time.gmtime())
            d["cpu_s"] = time.process_time() - c0
            atomic_write(path, json.dumps(d, indent=1))
            print(f"[{part}] wrote {path} ({d['cpu_s']:.0f} CPU s)", flush=True)
    text = block(a.out)
    if a.write_docs:
        write_block(a.docs, text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
