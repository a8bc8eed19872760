"""The paper's published exponents and the four-insect comparison (Fig 14)."""

from __future__ import annotations

from typing import Any

import numpy as np

from flapgym import paper

__all__ = ["PAPER_EXPONENTS", "TABLE1_CASES", "INSECT_GAITS", "compare_insects", "paper_cases"]

#: Paper eqs 27-31 (:data:`flapgym.paper.EXPONENTS`).
PAPER_EXPONENTS = paper.EXPONENTS
#: The four Table 1 cases: (gait, abdomen undulating).
TABLE1_CASES = (
    ("monarch-hover", True),
    ("monarch-hover-fixed-abdomen", False),
    ("monarch-climb", True),
    ("monarch-climb-fixed-abdomen", False),
)
#: Table 3 gaits of the Fig 14 comparison.
INSECT_GAITS = (("monarch", "monarch-hover"), ("hawkmoth", "hawkmoth-hover"),
                ("bumblebee", "bumblebee-hover"), ("fruitfly", "fruitfly-hover"))


def _row(insect: str, gait: str, res: Any) -> dict[str, Any]:
    d = res.to_dict()
    return {
        "insect": insect,
        "gait": gait,
        "f": 1.0 / res.T,
        "status": res.status,
        "stable": res.stable,
        "velocity_multipliers": d["velocity_multipliers"],
        "multiplier_moduli": None if res.multipliers is None else np.abs(res.multipliers[3:]).tolist(),
        "exponents": None if res.exponents is None else res.exponents[3:].real.tolist(),
        "labels": list(res.labels[3:]),
        "slowest_exponent": res.slowest_exponent,
        "slowest_multiplier": None if res.multipliers is None else float(np.abs(res.multipliers[res.slowest_mode])),
        "v0": res.v0.tolist(),
        "orbit_residual": res.orbit_residual,
        "message": res.message,
    }


def paper_cases(find_orbit: bool = False, **kw: Any) -> list[dict[str, Any]]:
    """flapgym's velocity exponents for the four Table 1 cases beside the paper's (eqs 27-30)."""
    from flapgym.stability.floquet import floquet

    rows = []
    for gait, _ in TABLE1_CASES:
        r = floquet("monarch", gait, find_orbit=find_orbit, n_samples=0, **kw)
        row = _row("monarch", gait, r)
        paper = PAPER_EXPONENTS[gait]
        row["paper_exponents"] = list(paper)
        if row["exponents"] is not None:
            row["relative_difference"] = [(a - b) / abs(b) for a, b in zip(row["exponents"], paper)]
            row["paper_slowest_exponent"] = max(paper)
        rows.append(row)
    return rows


def compare_insects(find_orbit: bool = False, plot_dir: str | None = None, **kw: Any) -> dict[str, Any]:
    """Fig 14: slowest exponent and multipliers per wingbeat for the four insects' Table 3 gaits.

    Returns ``{"insects": [row, ...], "plots": [paths]}``; each row has the insect, gait,
    frequency, velocity multipliers (per wingbeat) and exponents (per second), the
    slowest exponent and the verdict. ``plot_dir``: write ``fig14_compare_insects.png`` there.
    """
    import warnings

    from flapgym.stability.floquet import floquet

    rows = []
    for insect, gait in INSECT_GAITS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            r = floquet(insect, gait, find_orbit=find_orbit, n_samples=0, **kw)
        rows.append(_row(insect, gait, r))
    out: dict[str, Any] = {"insects": rows, "find_orbit": bool(find_orbit), "plots": []}
    if plot_dir is not None:
        from flapgym.stability.plots import plot_compare_insects

        out["plots"] = plot_compare_insects(rows, plot_dir)
    return out
