"""The flight envelope's table, figures and report section (from a ``flapgym envelope`` sweep).

One source for docs/envelope.md's results block (``benchmarks/envelope.py --write-docs``,
kept current by ``tests/report/test_envelope_docs.py``) and for ``flapgym reproduce``'s
envelope section. Numbers come from the sweep's ``envelope.json`` (see
:mod:`flapgym.baselines.envelope`); the power is the mean mechanical power (sum of the
joints' mean |P_i|, W), the cost of transport ``P / (m g U)`` (dimensionless), the
abdomen's saving ``1 - X_undulating / X_fixed`` at the same speed.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["summarise", "results_block", "plot_envelope", "write_docs_block", "sec_envelope", "BEGIN", "END"]

BEGIN, END = "<!-- envelope:begin -->", "<!-- envelope:end -->"
#: the command that regenerates docs/envelope.md's block and figure
GENERATOR = "python benchmarks/envelope.py --write-docs"


def _pct(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None or not b else 100.0 * (1.0 - a / b)


def summarise(d: dict[str, Any]) -> dict[str, Any]:
    """Per speed: both abdomen settings' rows side by side and the abdomen's savings; the
    minimum-power and maximum-range (least cost of transport) speeds of each setting; the
    speeds without a periodic gait."""
    rows = d["rows"]
    speeds = sorted({float(r["speed"]) for r in rows})
    by = {(float(r["speed"]), bool(r["abdomen"])): r for r in rows}
    table = []
    for U in speeds:
        a, f = by.get((U, True)), by.get((U, False))
        ok_a, ok_f = bool(a and a.get("feasible")), bool(f and f.get("feasible"))
        table.append({
            "speed": U, "undulating": a if ok_a else None, "fixed": f if ok_f else None,
            "J_saving_pct": _pct(a["J"], f["J"]) if ok_a and ok_f else None,
            "power_saving_pct": _pct(a["mean_power"], f["mean_power"]) if ok_a and ok_f else None,
        })
    marks = {}
    for ab, key in ((True, "undulating"), (False, "fixed")):
        ok = [r for r in rows if r.get("feasible") and bool(r["abdomen"]) == ab]
        mp = min(ok, key=lambda r: r["mean_power"]) if ok else None
        moving = [r for r in ok if r["speed"] > 0 and r.get("cost_of_transport") is not None]
        mr = min(moving, key=lambda r: r["cost_of_transport"]) if moving else None
        marks[key] = {"min_power_speed": mp and mp["speed"], "min_power": mp and mp["mean_power"],
                      "max_range_speed": mr and mr["speed"], "min_cost_of_transport": mr and mr["cost_of_transport"]}
    infeasible = [r for r in rows if not r.get("feasible")]
    feas = [r for r in rows if r.get("feasible")]
    worst_dv = max((r["orbit_residual"] for r in feas), default=None)
    return {"table": table, "marks": marks, "infeasible": infeasible, "worst_orbit_residual": worst_dv,
            "all_periodic": all(r.get("periodic") for r in feas), "n_feasible": len(feas), "n_cases": len(rows)}


def _f(v: float | None, fmt: str) -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else fmt.format(v)


def results_block(d: dict[str, Any], figure: str | None = None, source: str = "",
                  open_loop: list[dict[str, Any]] | None = None) -> str:
    """The markdown of the sweep's results: table, marked speeds, where no gait exists, the
    check; with ``open_loop`` (:func:`flapgym.baselines.envelope.open_loop_check` rows) the
    lookup and interpolation baselines at held-out speeds."""
    s = summarise(d)
    m = s["marks"]
    lines = []
    if source:
        lines += [f"Source: {source}.", ""]
    if figure:
        lines += [f"![the flight envelope: power, cost of transport, J, slowest Floquet multiplier and the "
                  f"abdomen's saving against speed]({figure})", ""]
    lines += ["| U (m/s) | J undulating | J fixed | J saving | P undulating (mW) | P fixed (mW) | power saving | "
              "CoT undulating | CoT fixed | max abs(rho) undulating | max abs(rho) fixed | f undulating (Hz) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for t in s["table"]:
        a, f = t["undulating"] or {}, t["fixed"] or {}
        lines.append(
            f"| {t['speed']:g} | {_f(a.get('J'), '{:.5g}')} | {_f(f.get('J'), '{:.5g}')} | "
            f"{_f(t['J_saving_pct'], '{:.2f} %')} | {_f(a.get('mean_power') and a['mean_power'] * 1e3, '{:.4g}')} | "
            f"{_f(f.get('mean_power') and f['mean_power'] * 1e3, '{:.4g}')} | {_f(t['power_saving_pct'], '{:.2f} %')} | "
            f"{_f(a.get('cost_of_transport'), '{:.3g}')} | {_f(f.get('cost_of_transport'), '{:.3g}')} | "
            f"{_f(a.get('slowest_multiplier'), '{:.4f}')} | {_f(f.get('slowest_multiplier'), '{:.4f}')} | "
            f"{_f(a.get('f'), '{:.4g}')} |")
    lines.append("")
    for key in ("undulating", "fixed"):
        k = m[key]
        lines.append(f"- Abdomen {key}: minimum power at U = {_f(k['min_power_speed'], '{:g}')} m/s "
                     f"({_f(k['min_power'] and k['min_power'] * 1e3, '{:.4g}')} mW); maximum range (least cost of "
                     f"transport) at U = {_f(k['max_range_speed'], '{:g}')} m/s (CoT "
                     f"{_f(k['min_cost_of_transport'], '{:.3g}')}).")
    if s["infeasible"]:
        for r in s["infeasible"]:
            why = "; ".join(r.get("closest_violations") or []) or "; ".join(r.get("reasons", []))
            lines.append(f"- No periodic gait at U = {r['speed']:g} m/s with the abdomen "
                         f"{'undulating' if r['abdomen'] else 'fixed'}: the best start's end point, re-shot for its "
                         f"periodic velocity, misses periodicity by {_f(r.get('closest_residual'), '{:.2g}')} "
                         f"(m or m/s; feasible needs 1e-5)" + (f" and breaks a bound: {why}" if why else "") + ".")
    lines.append(f"- Periodicity check: every one of the {s['n_feasible']} optima, re-found on its own orbit by "
                 f"the Floquet orbit finder (rel 1e-12), has abs(v(T) - v(0)) <= "
                 f"{_f(s['worst_orbit_residual'], '{:.1e}')} m/s "
                 f"({'all' if s['all_periodic'] else 'NOT all'} within {d.get('periodic_dv', 1e-8):g} m/s).")
    if open_loop:
        lines += ["", "Open-loop baselines at held-out speeds (abdomen undulating), each gait flown on its own periodic "
                  "orbit: the nearest sweep speed's optimum (lookup) and the optima interpolated between the two "
                  "sweep speeds around the command (gain-scheduled open loop). Mean velocity = (x(T) - x(0)) f.", "",
                  "| commanded U (m/s) | lookup: mean forward speed (m/s) | lookup: climb rate (m/s) | lookup: J | "
                  "interpolated: mean forward speed (m/s) | interpolated: climb rate (m/s) | interpolated: J |",
                  "|---|---|---|---|---|---|---|"]
        by = {}
        for r in open_loop:
            by.setdefault(r["speed"], {})[r["how"]] = r
        for U in sorted(by):
            n, i = by[U].get("nearest", {}), by[U].get("interpolate", {})
            cell = lambda r: (f"{r['mean_velocity'][0]:.4g} | {r['climb_rate']:+.3g} | {r['J']:.5g}"  # noqa: E731
                              if r.get("converged") else "no periodic orbit | - | -")
            lines.append(f"| {U:g} | {cell(n)} | {cell(i)} |")
        ok = [r for r in open_loop if r.get("converged")]
        lines.append("")
        for how, lab in (("nearest", "lookup"), ("interpolate", "interpolated")):
            e = [abs(r["speed_error"]) for r in ok if r["how"] == how]
            c = [abs(r["climb_rate"]) for r in ok if r["how"] == how]
            if e:
                lines.append(f"- {lab}: forward speed error median {np.median(e):.3g} m/s, worst {max(e):.3g} m/s; "
                             f"vertical drift median {np.median(c):.3g} m/s, worst {max(c):.3g} m/s "
                             f"({len(e)} speeds).")
    return "\n".join(lines)


def plot_envelope(d: dict[str, Any], path: str | Path) -> Path:
    """Six panels against speed: mean power, cost of transport, J, slowest Floquet multiplier,
    the abdomen's power and J saving; minimum-power and maximum-range speeds marked."""
    from flapgym.plotting import require_matplotlib, save_figure

    plt = require_matplotlib()
    s = summarise(d)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, axs = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
    style = {"undulating": dict(color="C0", marker="o", label="abdomen undulating"),
             "fixed": dict(color="C1", marker="s", label="abdomen fixed")}
    for key in ("undulating", "fixed"):
        pts = [(t["speed"], t[key]) for t in s["table"] if t[key]]
        if not pts:
            continue
        U = [p[0] for p in pts]
        axs[0, 0].plot(U, [p[1]["mean_power"] * 1e3 for p in pts], **style[key])
        cot = [(u, p["cost_of_transport"]) for u, p in pts if p.get("cost_of_transport") is not None]
        axs[0, 1].plot([c[0] for c in cot], [c[1] for c in cot], **style[key])
        axs[0, 2].plot(U, [p[1]["J"] for p in pts], **style[key])
        axs[1, 0].plot(U, [p[1]["slowest_multiplier"] for p in pts], **style[key])
        mk = s["marks"][key]
        if mk["min_power_speed"] is not None:
            axs[0, 0].plot([mk["min_power_speed"]], [mk["min_power"] * 1e3], "*", ms=16, color=style[key]["color"],
                           label=f"min power ({key}) U = {mk['min_power_speed']:g}")
        if mk["max_range_speed"] is not None:
            axs[0, 1].plot([mk["max_range_speed"]], [mk["min_cost_of_transport"]], "*", ms=16,
                           color=style[key]["color"], label=f"max range ({key}) U = {mk['max_range_speed']:g}")
    sv = [t for t in s["table"] if t["J_saving_pct"] is not None]
    axs[1, 1].plot([t["speed"] for t in sv], [t["power_saving_pct"] for t in sv], "o-", color="C2")
    axs[1, 2].plot([t["speed"] for t in sv], [t["J_saving_pct"] for t in sv], "o-", color="C3")
    for r in s["infeasible"]:
        for ax in axs.ravel():
            ax.axvline(r["speed"], color="0.6", ls=":", lw=1)
    labels = [("mean mechanical power (mW)", axs[0, 0]), ("cost of transport P / (m g U)", axs[0, 1]),
              ("J (eq 19)", axs[0, 2]), ("slowest Floquet multiplier max abs(rho)", axs[1, 0]),
              ("abdomen's power saving (%)", axs[1, 1]), ("abdomen's J saving (%)", axs[1, 2])]
    for lab, ax in labels:
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    for ax in axs[1]:
        ax.set_xlabel("forward speed U (m/s)")
    for ax in (axs[0, 0], axs[0, 1], axs[0, 2], axs[1, 0]):
        ax.legend(fontsize=7)
    axs[1, 1].axhline(0, color="k", lw=0.8)
    axs[1, 2].axhline(0, color="k", lw=0.8)
    fig.suptitle("monarch flight envelope: least-J periodic gait at each speed (dotted: no periodic gait)")
    save_figure(fig, path)
    return path


def write_docs_block(path: str | Path, block: str) -> None:
    """Replace the text between the envelope markers of ``path`` with ``block``."""
    from flapgym._files import replace_marked_block

    replace_marked_block(path, BEGIN, END, block)


def sec_envelope(ctx: dict[str, Any]) -> dict[str, Any]:
    """``flapgym reproduce``'s envelope section: the shipped sweep's power curve, with the
    periodicity of its gaits re-checked here (quick: the slowest and fastest feasible speed
    of each abdomen setting; full: every gait)."""
    import numpy as np

    from flapgym.baselines.envelope import PERIODIC_DV, shipped_envelope
    from flapgym.stability.floquet import find_orbit

    env = shipped_envelope("monarch")
    if env is None:
        return {"md": "## The flight envelope (issue 32)\n\nNo shipped sweep in this installation.\n",
                "data": {"included": False}, "figures": []}
    d = {"rows": list(env.rows), "periodic_dv": PERIODIC_DV}
    quick = not ctx.get("reopt")
    checked = []
    for ab in (True, False):
        feas = env.feasible(ab)
        pick = feas if not quick else ([feas[0], feas[-1]] if len(feas) > 1 else feas)
        for r in pick:
            g = env.gait(r)
            o = find_orbit("monarch", g, abdomen=ab)
            checked.append({"case": r["case"], "speed": r["speed"], "abdomen": ab, "orbit_residual": float(o.residual),
                            "v0_change": float(np.max(np.abs(o.v0 - np.asarray(r["v0"])))),
                            "periodic": bool(o.converged and o.residual <= PERIODIC_DV)})
    figs = []
    try:
        plot_envelope(d, ctx["out"] / "envelope.png")
        figs.append("envelope.png")
    except Exception as e:  # noqa: BLE001 - matplotlib is optional (flapgym[plot])
        if "matplotlib" not in str(e):
            raise
    worst = max(c["orbit_residual"] for c in checked) if checked else float("nan")
    label = ("quick run: the shipped sweep's numbers, with the periodicity of its slowest and fastest gaits "
             "re-checked now" if quick else "full run: the shipped sweep's numbers, with every gait's "
             "periodicity re-checked now")
    md = ["## The flight envelope: power against forward speed (issue 32)", "",
          f"Not in the paper: the optimizer's task (eqs 19-21, Table 1 bounds) at forward speeds U with "
          f"x(T) - x(0) = (U, 0, 0) T, abdomen undulating and fixed, each optimised "
          f"(`flapgym envelope`, shipped in flapgym/data/envelope/monarch). {label}: "
          f"{len(checked)} gaits, worst abs(v(T) - v(0)) on the re-found orbit {worst:.1e} m/s.", "",
          results_block(d, "envelope.png" if figs else None), ""]
    return {"md": "\n".join(md), "data": {"included": True, "summary": summarise(d), "rechecked": checked,
                                          "quick": quick}, "figures": figs}
