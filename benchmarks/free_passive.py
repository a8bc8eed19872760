"""The passive abdomen flown with a free body (docs/free_flight.md): compute, store, print the rows.

    python benchmarks/free_passive.py --out benchmarks/results/free_flight            # compute (CPU minutes)
    python benchmarks/free_passive.py --out benchmarks/results/free_flight --docs-only

Writes ``OUT/passive.json`` (:func:`flapgym.stability.free_passive.free_passive_rows`), each part
(``fitted``: the published gaits with the paper's fit; ``hover``/``climb``: the stiffness sweep
and its best spring) stored as soon as it is done; a rerun keeps the parts already there
(``--fresh`` computes them again), so an interrupted run loses nothing. Prints the markdown of
:func:`flapgym.stability.free_passive.passive_markdown`, beside the undulating and fixed abdomen's
orbits of ``OUT/orbits.json`` when it is there. Nothing is written outside ``OUT``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

PARTS = ("fitted", "hover", "climb")


def _save(path: Path, d: dict) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(d, indent=1))
    tmp.replace(path)


def main(argv=None) -> int:
    from flapgym.sim.simulate import ModelOptions
    from flapgym.stability import free_passive as fp

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, required=True, help="output folder (everything is written inside it)")
    p.add_argument("--parts", nargs="+", choices=PARTS, default=list(PARTS))
    p.add_argument("--fresh", action="store_true", help="compute every part again")
    p.add_argument("--docs-only", action="store_true", help="compute nothing; print the markdown from OUT/passive.json")
    a = p.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    path = a.out / "passive.json"
    d = json.loads(path.read_text()) if path.exists() and not a.fresh else {}
    opts = ModelOptions()
    d.update(body_rate_frame=opts.body_rate_frame, thorax_row=opts.thorax_row)
    d.setdefault("cpu_s", {})
    if not a.docs_only:
        for part in a.parts:
            if part in d.get("done", []):
                print(f"[{part}] kept", flush=True)
                continue
            c0 = time.process_time()
            if part == "fitted":
                d["fitted"] = [fp.free_passive_case(g, s, dd, options=opts) for g, s, dd in fp.PASSIVE_CASES]
            else:
                # one row per stiffness factor, each stored as soon as it is done (a rerun keeps them)
                gait = f"monarch-{part}"
                rows = d.setdefault(f"sweep_{part}", [])
                have = {r["stiffness_factor"] for r in rows}
                for s in fp.STIFFNESS_SWEEP:
                    if s in have:
                        continue
                    rows.append(fp.free_passive_case(gait, s, options=opts, fly=False))
                    rows.sort(key=lambda r: r["stiffness_factor"])
                    _save(path, d)
                    print(f"[{part}] s = {s:g} done", flush=True)
                ok = [r for r in rows if r["pitch_multiplier"] is not None]
                best = min(ok, key=lambda r: r["pitch_multiplier"]) if ok else None
                if best is not None:
                    best = fp.free_passive_case(gait, best["stiffness_factor"], options=opts)
                d[f"best_{part}"] = best
            d["cpu_s"][part] = time.process_time() - c0
            d["done"] = sorted(set(d.get("done", [])) | {part})
            d["generated"] = time.strftime("%Y-%m-%d", time.gmtime())
            _save(path, d)
            print(f"[{part}] wrote {path} ({d['cpu_s'][part]:.0f} CPU s)", flush=True)
    orbits = a.out / "orbits.json"
    ref = json.loads(orbits.read_text())["rows"] if orbits.exists() else []
    print(fp.passive_markdown(d, ref))
    return 0


if __name__ == "__main__":
    sys.exit(main())
