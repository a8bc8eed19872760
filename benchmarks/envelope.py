"""The flight envelope of docs/envelope.md: ship a sweep's results and regenerate the docs.

    flapgym envelope --out runs/envelope                         # the sweep (13 speeds x 2 abdomen settings)
    python benchmarks/envelope.py --ship runs/envelope           # copy it to benchmarks/results/envelope
                                                                 # and flapgym/data/envelope/monarch
    python benchmarks/envelope.py --baselines                    # lookup / interpolation at held-out speeds
    python benchmarks/envelope.py --write-docs                   # docs/envelope.md's block and figure

``--ship DIR`` copies the sweep's ``envelope.json``, its gaits and each case's optimizer
``config.json``/``result.json``/``analysis.json`` into ``benchmarks/results/envelope/``, and
``envelope.json`` with the gaits into the package (``flapgym/data/envelope/monarch/``, what
:func:`flapgym.baselines.envelope.shipped_envelope` loads). ``--write-docs`` replaces the block
between ``<!-- envelope:begin -->`` and ``<!-- envelope:end -->`` of docs/envelope.md with the
table built from ``benchmarks/results/envelope/envelope.json`` and redraws
docs/figures/envelope.png. ``--baselines`` flies the two open-loop baselines (the nearest
sweep gait, the interpolated gait) at the midpoints between the shipped sweep's feasible
speeds (at most 9) and writes ``benchmarks/results/envelope/open_loop.json``; the docs'
block includes them. Without options it prints the block.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results" / "envelope"
PACKAGE = ROOT / "flapgym" / "data" / "envelope" / "monarch"
DOCS = ROOT / "docs" / "envelope.md"
FIGURE = ROOT / "docs" / "figures" / "envelope.png"
SOURCE = "benchmarks/results/envelope/envelope.json (`flapgym envelope --out runs/envelope`, shipped by `python benchmarks/envelope.py --ship runs/envelope`)"


def ship(src: Path) -> None:
    d = json.loads((src / "envelope.json").read_text())
    for dest in (RESULTS, PACKAGE):
        if dest.exists():
            shutil.rmtree(dest)
        (dest / "gaits").mkdir(parents=True)
        (dest / "envelope.json").write_text(json.dumps(d, indent=2) + "\n")
        for g in sorted((src / "gaits").glob("*.yaml")):
            shutil.copy(g, dest / "gaits" / g.name)
    for r in d["rows"]:
        (RESULTS / "runs" / r["case"]).mkdir(parents=True)
        for f in ("config.json", "result.json", "analysis.json"):
            if (src / r["case"] / f).exists():
                shutil.copy(src / r["case"] / f, RESULTS / "runs" / r["case"] / f)


def baselines() -> None:
    from flapgym.baselines.envelope import load_envelope, open_loop_check

    env = load_envelope(RESULTS)
    sp = [r["speed"] for r in env.feasible(True)]
    mids = [0.5 * (a + b) for a, b in zip(sp, sp[1:])][:9]
    rows = open_loop_check(env, mids, abdomen=True)
    (RESULTS / "open_loop.json").write_text(json.dumps({"speeds": mids, "rows": rows}, indent=2) + "\n")


def block() -> str:
    sys.path.insert(0, str(ROOT))
    from flapgym.report.envelope import results_block

    d = json.loads((RESULTS / "envelope.json").read_text())
    ol = RESULTS / "open_loop.json"
    return results_block(d, "figures/envelope.png", SOURCE, json.loads(ol.read_text())["rows"] if ol.exists() else None)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    p.add_argument("--ship", metavar="DIR", default=None, help="copy a finished sweep folder into the repository")
    p.add_argument("--baselines", action="store_true", help="fly the lookup and interpolation baselines at held-out speeds")
    p.add_argument("--write-docs", action="store_true", help="replace docs/envelope.md's block and redraw its figure")
    a = p.parse_args(argv)
    if a.ship:
        ship(Path(a.ship))
    if a.baselines:
        baselines()
    if a.write_docs:
        from flapgym.report.envelope import plot_envelope, write_docs_block

        write_docs_block(DOCS, block())
        plot_envelope(json.loads((RESULTS / "envelope.json").read_text()), FIGURE)
        print(f"wrote {DOCS.relative_to(ROOT)} and {FIGURE.relative_to(ROOT)}")
    elif not (a.ship or a.baselines):
        print(block())
    return 0


if __name__ == "__main__":
    sys.exit(main())
