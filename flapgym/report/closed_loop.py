"""The free hover's controller table, two regimes (docs/closed_loop.md and the report's closed-loop section).

One source for both: :func:`free_hover_table_markdown` renders the pooled robustness summaries
(:meth:`flapgym.evaluation.robustness.RobustnessResult.summary`) of every (regime, controller)
row that ``benchmarks/free_hover.py --table`` measured. ``--write-docs`` puts the table into
docs/closed_loop.md and ships the rows as ``flapgym/data/closed_loop/free_hover_table.json``
(:func:`shipped_free_hover_table`), which the report reads (quick and full alike: the table
is a measurement, not re-flown by the report).
"""

from __future__ import annotations

import json
import math
from typing import Any, Sequence

__all__ = ["REGIMES", "free_hover_table_markdown", "shipped_free_hover_table", "controller_label", "TABLE_KEYS"]

#: regime -> (env id, what it is)
REGIMES = {
    "default": ("flapgym/MonarchFreeHoverGust-v0",
                "1-3 velocity kicks of 0.02-0.1 m/s and 1-3 angular-velocity kicks of 0.2-1.0 rad/s at "
                "boundaries 5-60, AR(1) gusts sigma = 0.5 mm/s"),
    "hard": ("flapgym/MonarchFreeHoverHard-v0",
             "the kicks doubled (0.04-0.2 m/s, 0.4-2.0 rad/s), sensor noise (1 mm, 1 cm/s, 1 deg, 0.5 rad/s), "
             "masses and wing length each x U(0.9, 1.1) per episode"),
}
#: the summary keys a shipped row keeps (the per-trial kick magnitudes are left out)
TABLE_KEYS = ("env", "controller", "seeds", "trials", "success_rate", "success_ci", "terminated",
              "settle_wingbeats_median", "settle_wingbeats_median_ci", "position_error_rms", "position_error_rms_ci",
              "attitude_error_rms_deg", "attitude_error_rms_deg_ci", "rate_settle_wingbeats_median",
              "rate_settle_wingbeats_median_ci", "rate_settled", "J_ratio", "J_ratio_ci", "failures", "criterion",
              "env_kwargs")

_LABELS = {"open-loop": "open loop (the trim)", "lqr": "LQR (12-state map)", "mpc": "MPC (two-wingbeat horizon)"}


def controller_label(name: str) -> str:
    """The table's name for a controller (a model is named by its run folder and file)."""
    return _LABELS.get(name, name)


def _num(v: Any, fmt: str, scale: float = 1.0) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return fmt.format(v * scale)


def _cell(s: dict[str, Any], key: str, fmt: str, scale: float = 1.0) -> str:
    v = s.get(key)
    ci = s.get(key + "_ci")
    txt = _num(v, fmt, scale)
    if txt != "-" and ci and all(c is not None and math.isfinite(c) for c in ci):
        txt += " [" + ", ".join(fmt.format(c * scale) for c in ci) + "]"
    return txt


def free_hover_table_markdown(rows: Sequence[dict[str, Any]], notes: Sequence[str] = ()) -> str:
    """The table of ``rows`` (pooled summaries with ``regime`` added), regimes in :data:`REGIMES` order."""
    order = {k: i for i, k in enumerate(REGIMES)}
    first = {k: i for i, k in enumerate(_LABELS)}  # open loop, LQR, MPC, then the learned ones by name
    rows = sorted(rows, key=lambda r: (order.get(r["regime"], len(order)), first.get(r["controller"], len(first)),
                                       r["controller"]))
    crit = rows[0]["criterion"] if rows else {}
    head = [f"**Free hover (`flapgym/MonarchFreeHoverGust-v0` default, `flapgym/MonarchFreeHoverHard-v0` hard), "
            f"the robustness protocol on {', '.join(sorted({str(r['trials']) for r in rows}))} trials per row "
            f"(protocol seeds {', '.join(sorted({', '.join(map(str, r['seeds'])) for r in rows}))}).**",
            "Default: " + REGIMES["default"][1] + ". Hard: " + REGIMES["hard"][1] + ".",
            f"Success: no termination, and within {crit.get('settle_within_wingbeats', 30)} wingbeats of the last kick "
            f"at and staying within {100 * crit.get('position_tol_m', 0.01):g} cm of the target with |dv| <= "
            f"{crit.get('dv_tol_m_per_s', 1e-3):g} m/s per wingbeat, the attitude within "
            f"{crit.get('attitude_tol_deg', 5.0):g} deg of the trim's from then on. Rate settle: wingbeats after the "
            f"last kick until |W - omega0| stays <= {crit.get('rate_tol_rad_per_s', 0.1):g} rad/s. Settle medians over "
            "the successful trials (rate settle: those whose rate settles); RMS over every wingbeat flown; J per "
            "wingbeat over the trim's, flown from its orbit. Brackets: 95 % intervals (Wilson for the success rate, "
            "bootstrap over trials otherwise).", "",
            "| regime | controller | trials | success rate | terminated | settle (wingbeats) | position error RMS (mm) "
            "| attitude error RMS (deg) | rate settle (wingbeats) | J / J_trim |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    body = []
    for r in rows:
        lo, hi = r["success_ci"]
        body.append(f"| {r['regime']} | {controller_label(r['controller'])} | {r['trials']} | "
                    f"{100 * r['success_rate']:.3g} % [{100 * lo:.1f}, {100 * hi:.1f}] | {r['terminated']} | "
                    f"{_cell(r, 'settle_wingbeats_median', '{:.0f}')} | {_cell(r, 'position_error_rms', '{:.3g}', 1e3)} | "
                    f"{_cell(r, 'attitude_error_rms_deg', '{:.3g}')} | {_cell(r, 'rate_settle_wingbeats_median', '{:.0f}')} | "
                    f"{_cell(r, 'J_ratio', '{:.4f}')} |")
    why = [f"{controller_label(r['controller'])} ({r['regime']}): " + ", ".join(
        f"{v} {k.replace('_', ' ')}" for k, v in r["failures"].items()) for r in rows if r.get("failures")]
    if why:
        body += ["", "Failed trials by cause (terminated; never settled; settled later than the deadline; settled in "
                 "time, then the attitude left its band): " + "; ".join(why) + "."]
    return "\n".join(head + body + ([""] + [f"- {n}" for n in notes] if notes else []))


def shipped_free_hover_table() -> dict[str, Any] | None:
    """The rows shipped with flapgym (``flapgym/data/closed_loop/free_hover_table.json``), or None."""
    from importlib import resources

    f = resources.files("flapgym") / "data" / "closed_loop" / "free_hover_table.json"
    if not f.is_file():
        return None
    return json.loads(f.read_text())
