"""The optimizer table of docs/optimizer.md: the seven paper cases with default settings.

Runs ``flapgym optimize`` (the Python API, same defaults) for each case, one case at a
time, into ``runs/optimize/<case>-seed<S>/``, then writes the table (case, paper J,
flapgym J, ratio, periodicity residuals at rel 1e-10, wall time, wingbeat simulations)
to ``benchmarks/results/optimizer_table.md`` / ``.json`` and between the markers of
``docs/optimizer.md``.

    python benchmarks/optimizer_table.py                    # all seven cases (~15-30 min)
    python benchmarks/optimizer_table.py --cases monarch-hover hawkmoth-hover
    python benchmarks/optimizer_table.py --table-only       # rebuild the table from runs/
    python benchmarks/optimizer_table.py --workers 1 --starts 4 --config configs/optimizer/default.yaml

A case that already has a finished ``result.json`` with the same settings is not rerun
unless ``--rerun`` is given (so the table can be built up one case at a time).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: case -> (insect, task, abdomen, tolerance factor of the issue); the paper's J is flapgym.paper.J[case]
_CASES = {
    "monarch-hover": ("monarch", "hover", True, 1.005),
    "monarch-hover-fixed-abdomen": ("monarch", "hover", False, 1.005),
    "monarch-climb": ("monarch", "climb", True, 1.005),
    "monarch-climb-fixed-abdomen": ("monarch", "climb", False, 1.005),
    "hawkmoth-hover": ("hawkmoth", "hover", True, 1.01),
    "bumblebee-hover": ("bumblebee", "hover", True, 1.01),
    "fruitfly-hover": ("fruitfly", "hover", True, 1.01),
}


def _cases() -> dict:
    """case -> (insect, task, abdomen, paper J, tolerance factor)."""
    from flapgym import paper

    return {c: (ins, task, ab, paper.J[c], tol) for c, (ins, task, ab, tol) in _CASES.items()}


CASES = _cases()
BEGIN, END = "<!-- optimizer-table:begin -->", "<!-- optimizer-table:end -->"


def run_case(case: str, settings, runs: Path, rerun: bool) -> dict:
    from flapgym.baselines import optimize

    insect, task, abdomen, _, _ = CASES[case]
    out = runs / f"{case}-seed{settings.seed}"
    res_path = out / "result.json"
    if res_path.exists() and not rerun:
        d = json.loads(res_path.read_text())
        keep = {k: d["settings"].get(k, "reduced" if k == "formulation" else None)
                for k in ("starts", "n_design", "n_samples", "maxiter", "seed", "formulation")}
        want = {k: getattr(settings, k) for k in keep}
        if keep == want and d["starts_done"] == settings.starts:
            print(f"{case}: reusing {res_path}", file=sys.stderr)
            return d
    if out.exists():
        for f in ("starts.jsonl", "result.json", "best_gait.yaml", "config.json"):
            (out / f).unlink(missing_ok=True)
    print(f"{case}: running ...", file=sys.stderr, flush=True)
    res = optimize(insect, task, abdomen, settings, out=out, progress=True)
    print(f"{case}: {res.message} in {res.wall_s:.0f} s", file=sys.stderr, flush=True)
    return json.loads(res_path.read_text())


def row(case: str, d: dict | None) -> dict:
    insect, task, abdomen, J_paper, factor = CASES[case]
    if d is None:
        return {"case": case, "J_paper": J_paper, "J": None}
    J = d.get("J")
    return {
        "case": case, "J_paper": J_paper, "J": J,
        "ratio": None if J is None else J / J_paper,
        "target": factor, "meets_target": bool(J is not None and J <= factor * J_paper and d["status"] in (0, 1)),
        "max_dx": None if not d.get("dx") else max(map(abs, d["dx"])),
        "max_dv": None if not d.get("dv") else max(map(abs, d["dv"])),
        "wall_s": d.get("wall_s"), "evaluations": d.get("evaluations"), "starts": d.get("starts_done"),
        "workers": d["settings"].get("workers"), "status": d.get("status"),
    }


def table_md(rows: list[dict]) -> str:
    lines = [
        "| case | paper J | flapgym J | J / paper | max abs dx (m) | max abs dv (m/s) | wall (s) | evaluations | starts |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if r.get("J") is None:
            lines.append(f"| {r['case']} | {r['J_paper']:.4g} | not run yet | | | | | | |")
            continue
        lines.append(
            f"| {r['case']} | {r['J_paper']:.4g} | {r['J']:.5g} | {r['ratio']:.4f} | {r['max_dx']:.1e} | "
            f"{r['max_dv']:.1e} | {r['wall_s']:.0f} | {r['evaluations']} | {r['starts']} |"
        )
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", nargs="*", default=list(CASES), choices=list(CASES))
    ap.add_argument("--runs", default=str(ROOT / "runs" / "optimize"))
    ap.add_argument("--config", default=None, help="optimizer settings YAML (default: the built-in defaults)")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--starts", type=int, default=None)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--table-only", action="store_true", help="do not run; tabulate what runs/ holds")
    ap.add_argument("--no-docs", action="store_true", help="do not edit docs/optimizer.md")
    a = ap.parse_args(argv)

    from flapgym.baselines import OptimizerSettings, load_settings

    over = dict(workers=a.workers, starts=a.starts, seed=a.seed)
    settings = (load_settings(a.config, **over) if a.config
                else OptimizerSettings(**{k: v for k, v in over.items() if v is not None}))
    runs = Path(a.runs)
    results: dict[str, dict | None] = {}
    for case in CASES:
        p = runs / f"{case}-seed{settings.seed}" / "result.json"
        results[case] = json.loads(p.read_text()) if p.exists() else None
    if not a.table_only:
        for case in a.cases:
            results[case] = run_case(case, settings, runs, a.rerun)
    rows = [row(c, results[c]) for c in CASES]
    md = table_md(rows)
    meta = (f"Settings: {settings.to_dict() | {'workers': settings.resolved_workers()}}; "
            f"machine: {os.cpu_count()} cores ({platform.processor() or platform.machine()}), "
            f"table written {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}.")
    print(md)
    print(meta)
    outdir = ROOT / "benchmarks" / "results"
    outdir.mkdir(parents=True, exist_ok=True)
    (outdir / "optimizer_table.md").write_text(md + "\n\n" + meta + "\n")
    (outdir / "optimizer_table.json").write_text(json.dumps({"rows": rows, "meta": meta}, indent=2) + "\n")
    doc = ROOT / "docs" / "optimizer.md"
    if not a.no_docs and doc.exists():
        text = doc.read_text()
        if BEGIN in text and END in text:
            pre, rest = text.split(BEGIN, 1)
            _, post = rest.split(END, 1)
            doc.write_text(pre + BEGIN + "\n" + md + "\n\n" + meta + "\n" + END + post)
    return 0


if __name__ == "__main__":
    sys.exit(main())
