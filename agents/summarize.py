"""Summarize several ``agents/compare.py`` outputs: one table per env (with and without
the abdomen apart), the median and spread over seeds, and whether the learned gaits show
the abdomen's energy/power benefit (hover runs with and without it, against the optimizer's
pair).

    python agents/summarize.py --cmp runs/cmp-hover-s0 runs/cmp-hover-s1 runs/cmp-hover-s2 runs/cmp-noab-s0 \\
        --out runs/summary

Writes ``summary.md`` and ``summary.json`` into ``--out`` (only there). Every ``--cmp``
folder is read, and ``--out`` checked, before anything is written: bad ones exit 2 with one line.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from flapgym.errors import FlapgymValueError

#: keys of compare.json that the tables read
_NEEDED = ("env_id", "learned", "steady", "yardstick", "J_ratio_learned_to_yardstick", "polish_from_learned")


def load(cmp: Path) -> dict[str, Any]:
    """One compare.json, with seed / abdomen / steps filled in from the run folder for
    outputs written before compare.py recorded them."""
    from flapgym._files import load_mapping_file

    f = Path(cmp) / "compare.json"
    if not f.is_file():
        raise FlapgymValueError(f"--cmp {str(cmp)!r} is not a compare.py output folder (no compare.json)")
    d = load_mapping_file(f, "compare")
    missing = [k for k in _NEEDED if not isinstance(d, dict) or k not in d]
    if missing:
        raise FlapgymValueError(f"{f}: not a compare.py output (missing {', '.join(missing)})")
    run = Path(d.get("run") or load_mapping_file(Path(cmp) / "evaluation" / "evaluation.json", "evaluation")["run"])
    if "abdomen" not in d:
        cfg = load_mapping_file(run / "config.yml", "training run config", allow_aliases=True) if (run / "config.yml").exists() else {}
        d["seed"] = cfg.get("seed")
        d["abdomen"] = bool((cfg.get("env_kwargs") or {}).get("abdomen", True))
        ts = run / "train_summary.json"
        d["train_summary"] = load_mapping_file(ts, "training summary") if ts.exists() else None
    d["folder"] = str(cmp)
    return d


def row(d: dict[str, Any]) -> dict[str, Any]:
    L, s, ts = d["learned"], d["steady"], d.get("train_summary") or {}
    best = ts.get("best_model") or {}
    return {"seed": d.get("seed"), "steps": ts.get("timesteps"), "wall_min": (ts.get("wall_s") or float("nan")) / 60,
            "best_at": best.get("timesteps"), "J": L["J"], "J_ratio": d["J_ratio_learned_to_yardstick"],
            "dv_max": s["dv_max"], "drift": s["position_drift_per_wingbeat_max"],
            "distance": s["position_error_final"], "mean_power": L["mean_power"],
            "slowest_exponent": L["slowest_exponent"],
            "closed_loop_radius": (d.get("closed_loop") or {}).get("spectral_radius_excluding_lateral_position"),
            "theta_Am_deg": float(np.degrees(L["gait"]["theta_Am"])),
            "polish_ratio": (d["polish_from_learned"].get("J") or float("nan")) / d["yardstick"]["J"],
            "yardstick_J": d["yardstick"]["J"], "yardstick_power": d["yardstick"]["mean_power"]}


def _f(x, spec="{:.4g}"):
    return "-" if x is None or (isinstance(x, float) and not np.isfinite(x)) else spec.format(x)


def summarize(cmps: list[Path], out: Path) -> dict[str, Any]:
    groups: dict[tuple[str, bool], list[dict[str, Any]]] = {}
    loaded = [load(c) for c in cmps]  # every input read before anything is written
    for d in loaded:
        groups.setdefault((d["env_id"], d["abdomen"]), []).append(row(d))
    out.mkdir(parents=True, exist_ok=True)
    md = ["# Learned gaits vs the optimizer", ""]
    res: dict[str, Any] = {"groups": []}
    for (env_id, abd), rows in sorted(groups.items()):
        rows.sort(key=lambda r: (r["seed"] is None, r["seed"]))
        ratios = np.array([r["J_ratio"] for r in rows])
        g = {"env_id": env_id, "abdomen": abd, "runs": rows, "J_ratio_median": float(np.median(ratios)),
             "J_ratio_min": float(ratios.min()), "J_ratio_max": float(ratios.max())}
        res["groups"].append(g)
        md += [f"## {env_id}, abdomen {'undulating' if abd else 'fixed'} ({len(rows)} run{'s' * (len(rows) > 1)})", "",
               "| seed | steps | minutes | best model at | J | J / optimizer | max abs(dv) (m/s) | drift per wingbeat (m) "
               "| distance from start (m) | closed-loop spectral radius | slowest exponent (1/s) | theta_Am (deg) "
               "| mean power (W) | local search from it |",
               "|" + "---|" * 14]
        for r in rows:
            md.append(f"| {r['seed']} | {_f(r['steps'], '{:,}')} | {_f(r['wall_min'], '{:.1f}')} | {_f(r['best_at'], '{:,}')} "
                      f"| {r['J']:.5g} | {r['J_ratio']:.4f} | {r['dv_max']:.1e} | {r['drift']:.1e} | {r['distance']:.3f} "
                      f"| {_f(r['closed_loop_radius'], '{:.3f}')} | {_f(r['slowest_exponent'], '{:.2f}')} "
                      f"| {r['theta_Am_deg']:.1f} | {r['mean_power']:.5g} | {_f(r['polish_ratio'], '{:.4f}')} x |")
        md += ["", f"J / optimizer: median {g['J_ratio_median']:.4f}, spread {g['J_ratio_min']:.4f}-{g['J_ratio_max']:.4f}; "
               f"optimizer J {rows[0]['yardstick_J']:.5g}, mean power {rows[0]['yardstick_power']:.5g} W.", ""]
    # the abdomen question: same env id with and without
    for env_id in sorted({k[0] for k in groups}):
        if (env_id, True) in groups and (env_id, False) in groups:
            w, wo = groups[(env_id, True)], groups[(env_id, False)]
            Jw, Jwo = np.array([r["J"] for r in w]), np.array([r["J"] for r in wo])
            Pw, Pwo = np.array([r["mean_power"] for r in w]), np.array([r["mean_power"] for r in wo])
            oJ = 1 - w[0]["yardstick_J"] / wo[0]["yardstick_J"]
            oP = 1 - w[0]["yardstick_power"] / wo[0]["yardstick_power"]
            dJ = 1 - Jw / np.median(Jwo)
            dP = 1 - Pw / np.median(Pwo)
            verdict = {"J": bool(np.all(dJ > 0)), "mean_power": bool(np.all(dP > 0))}
            res["abdomen"] = {"env_id": env_id, "J_saving": dJ.tolist(), "power_saving": dP.tolist(),
                              "optimizer_J_saving": oJ, "optimizer_power_saving": oP, "shows_benefit": verdict}
            md += [f"## Do the learned gaits show the abdomen's benefit? ({env_id})", "",
                   f"Against the median learned gait without undulation, the learned gaits with it save "
                   f"{100 * dJ.min():.1f} to {100 * dJ.max():.1f}% of J and {100 * dP.min():.1f} to {100 * dP.max():.1f}% "
                   f"of mean power (the optimizer's pair: {100 * oJ:.1f}% of J, {100 * oP:.1f}% of mean power). "
                   f"In J: {'yes' if verdict['J'] else 'not for every run'}; in mean power: "
                   f"{'yes' if verdict['mean_power'] else 'not for every run'}. Learned undulation amplitudes: "
                   + ", ".join(f"{r['theta_Am_deg']:.1f}" for r in w) + " deg."
                   + (" A learned gait that hardly undulates (below 2 deg) still beats the median gait without "
                      "undulation, so the difference is partly the gait each agent found, not the abdomen alone."
                      if any(r["theta_Am_deg"] < 2 and dj > 0 for r, dj in zip(w, dJ)) else ""), ""]
    (out / "summary.json").write_text(json.dumps(res, indent=2))
    (out / "summary.md").write_text("\n".join(md))
    return res


def main(argv=None) -> int:
    from flapgym.cli import run_guarded, script_parser

    p = script_parser("summarize.py", __doc__.split("\n\n")[0])
    p.add_argument("--cmp", type=Path, nargs="+", required=True, help="compare.py output folders")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    a = p.parse_args(argv)
    return run_guarded("summarize.py", _main, a)


def _main(a) -> int:
    from flapgym.cli._checks import check_out_dir

    check_out_dir("--out", a.out)
    summarize(a.cmp, a.out)
    print(f"wrote {a.out / 'summary.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
