"""``flapgym experiment``: the live-monarch reconstruction (paper sections 2.4 and 4.5).

Runs the motion-capture pipeline, prints the fitted stroke plane, frequency and Fourier
coefficients beside the paper's (the published fit, docs/experiment.md), simulates 5 wingbeats from v0 = [1.0, 0, -0.3]
with the published coefficients and with the fit, compares them with the measured
thorax (Fig 5), and computes the Floquet multipliers of the wingbeat after 4T (eq 31).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

from flapgym.errors import FlapgymValueError
from flapgym.experiment.pipeline import run_experiment

__all__ = ["register", "run", "run_experiment"]

_HELP = "reconstruct the live monarch from motion capture, simulate it and compare (paper 2.4, 4.5)"


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "experiment",
        help=_HELP,
        description=(
            "Reconstruct a freely flying monarch from marker data (paper section 2.4): stroke plane, "
            "flapping frequency, Fourier fits; simulate 5 wingbeats with the published and the fitted "
            "coefficients and compare with the measured flight (Fig 5); Floquet multipliers of the "
            "wingbeat after 4T (eq 31). CSV schema: docs/experiment.md."
        ),
    )
    p.add_argument("--data", metavar="FILE", default=None,
                   help="marker CSV (default: the shipped monarch trial 196)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write figures (Fig 4, Fig 5), the JSON summary and the fitted kinematics into DIR")
    p.add_argument("--allow-outliers", action="store_true",
                   help="keep cells more than 10 MADs from their marker's track (refused by default as glitches)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.set_defaults(func=run)


def _text(s: dict[str, Any]) -> str:
    from flapgym.experiment.kinematics import ANGLE_NAMES

    L: list[str] = []
    L.append(f"data: {s['data']} ({s['frames']} frames, {s['duration_s']:.3f} s, {s['wingbeats']:.2f} wingbeats)")
    from flapgym.experiment.reconstruct import data_loss_line

    L.append(data_loss_line(s["reconstruction_info"]))
    L.append(f"stroke plane beta = {s['beta_deg']:.2f} deg   (paper 25.42)")
    L.append(f"yaw offset        = {s['yaw_offset_deg']:.2f} deg    (paper 7.77)")
    L.append(f"flapping f        = {s['f_hz']:.4f} Hz (paper 10.2; the published fit uses 10.2247)")
    fr = s["fit_frequencies_hz"]
    L.append("fit frequencies (Hz): " + ", ".join(f"{k} {fr[k]:.3f}" for k in ANGLE_NAMES))
    L.append("")
    L.append("Fourier coefficients, degrees (fit / published)")
    for k in ANGLE_NAMES:
        a, p = s["fourier"][k], s["fourier_paper"][k]
        L.append(f"  {k:8s} A0 {a['A0']:9.4f} / {p['A0']:9.4f}")
        L.append("           AN " + "  ".join(f"{x:8.3f}/{y:8.3f}" for x, y in zip(a["AN"], p["AN"])))
        L.append("           BN " + "  ".join(f"{x:8.3f}/{y:8.3f}" for x, y in zip(a["BN"], p["BN"])))
    L.append("  (the published theta_B row is the fit with mean -3 deg and harmonic x1.3)")
    L.append("first harmonics vs the published fit: " + ", ".join(
        f"{k} {c} {100 * v['rel_diff']:+.1f}%" for k, d in s["first_harmonics_vs_paper"].items() for c, v in d.items()))
    L.append("")
    L.append("mean velocity over the common window (m/s, NED: x forward, z down)")
    for k, f in s["flight"].items():
        v = f["mean_velocity_model"]
        L.append(f"  model ({k:10s}) [{v[0]:7.4f} {v[1]:7.4f} {v[2]:7.4f}]")
    v = s["mean_velocity_measured"]
    L.append(f"  measured            [{v[0]:7.4f} {v[1]:7.4f} {v[2]:7.4f}]   window {s['flight']['published']['window_s']:.4f} s")
    sp = s["speeds"]["published"]
    L.append(f"  published model: forward {sp['forward_model']:.3f} vs {sp['forward_measured']:.3f} m/s, "
             f"climb {sp['climb_model']:.3f} vs {sp['climb_measured']:.3f} m/s")
    L.append("")
    L.append(f"Floquet multipliers of the wingbeat after 4T, velocity block ({s['multipliers_method']})")
    fmt = lambda ms: "  ".join(f"{a:.4f}" + (f"{b:+.4f}j" if abs(b) > 1e-12 else "") for a, b in ms)  # noqa: E731
    L.append(f"  published kinematics: {fmt(s['multipliers_published'])}   (paper 0.2117 0.1421 0.2991)")
    L.append(f"  fitted kinematics:    {fmt(s['multipliers_fitted'])}")
    L.append(f"  finite-difference check, published: {fmt(s['multipliers_published_fd'])}")
    if "multipliers_stability_vs_fd_max_abs_diff" in s:
        L.append(f"  max |stability - fd| = {s['multipliers_stability_vs_fd_max_abs_diff']:.2e}")
    if s.get("files"):
        L.append("")
        L.append("wrote: " + ", ".join(s["files"]))
    return "\n".join(L)


def _write_json(path: Path, obj: Any) -> None:
    from flapgym.cli import _clean

    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(_clean(obj), fh, indent=2)
    os.replace(tmp, path)


def run(args: argparse.Namespace) -> int:
    from flapgym.cli import print_json

    from flapgym.cli._checks import check_out_dir

    out = check_out_dir("--out", args.out) if args.out else None
    if out is not None:
        from flapgym.report.plots import require_matplotlib

        require_matplotlib()  # fail before the work, not after
    summary, objs = run_experiment(args.data, allow_outliers=args.allow_outliers)
    if summary["multipliers_method"] != "flapgym.stability":
        print(f"flapgym experiment: note: {summary['multipliers_note']}", file=sys.stderr)
    if out is not None:
        from flapgym.experiment.plots import plot_fig4, plot_fig5

        out.mkdir(parents=True, exist_ok=True)
        files = [plot_fig4(objs["rec"], objs["published"], out / "fig4_wing_kinematics.png"),
                 plot_fig5(objs["flights"], out / "fig5_model_vs_experiment.png")]
        _write_json(out / "fitted_kinematics.json", objs["fitted"].to_dict())
        files.append(str(out / "fitted_kinematics.json"))
        summary["files"] = [str(f) for f in files] + [str(out / "experiment.json")]
        _write_json(out / "experiment.json", summary)
    if args.json:
        print_json(summary)
    else:
        print(_text(summary))
    return 0
