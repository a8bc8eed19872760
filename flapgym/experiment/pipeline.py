"""The live-monarch pipeline (paper sections 2.4 and 4.5) as one function.

Motion capture -> reconstruction (stroke plane, frequency, Fourier fits) -> 5-wingbeat
flights with the published and the fitted coefficients against the measured thorax
(Fig 5) -> Floquet multipliers of the wingbeat after 4T (eq 31). ``flapgym experiment``
and the reproduce-the-paper report call :func:`run_experiment`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from flapgym import paper

__all__ = ["run_experiment"]


def _pairs(ms: Any) -> list[list[float]]:
    return [[float(z.real), float(z.imag)] for z in ms]


def run_experiment(data: str | Path | None = None, allow_outliers: bool = False) -> tuple[dict[str, Any], dict[str, Any]]:
    """The whole pipeline; returns (JSON-ready summary, objects for plotting). ``allow_outliers``:
    keep motion-capture glitches (listed in the summary's ``outliers``) instead of refusing the file."""
    import numpy as np

    from flapgym.experiment import floquet as fq
    from flapgym.experiment.compare import compare_flight, speed_summary
    from flapgym.experiment.kinematics import ANGLE_NAMES, PUBLISHED_V0, ExperimentalKinematics
    from flapgym.experiment.mocap import load_mocap
    from flapgym.experiment.reconstruct import reconstruct

    rec_data = load_mocap(data, allow_outliers=allow_outliers)
    rec = reconstruct(rec_data)
    published = ExperimentalKinematics.published()
    fitted = rec.kinematics(PUBLISHED_V0, paper_theta_B_adjustment=True)
    fitted_raw = rec.kinematics(PUBLISHED_V0, name="monarch-live-fitted-raw")

    flights = {
        "published": compare_flight(rec, published, name="published"),
        "fitted": compare_flight(rec, fitted, name="fitted"),
        "fitted_raw": compare_flight(rec, fitted_raw, name="fitted_raw"),
    }

    # Floquet: the evaluator of flapgym.stability, with finite differences as the cross-check
    fd = {k: fq.fd_live_multipliers(kin) for k, kin in (("published", published), ("fitted", fitted))}
    stab: dict[str, Any] = {}
    stab_msg = ""
    try:
        stab = {k: fq.live_multipliers(kin) for k, kin in (("published", published), ("fitted", fitted))}
    except fq.StabilityUnavailable as e:
        stab_msg = str(e)
    if stab:
        method = "flapgym.stability"
        note = "cross-checked by finite differences (multipliers_*_fd)"
        main = stab
    else:
        method = "finite differences"
        note = f"{stab_msg}; multipliers_published/_fitted are the finite-difference values"
        main = fd

    paper_first = {}
    from flapgym.experiment.kinematics import PUBLISHED_DEG

    fourier_fit = {k: rec.fits[k].to_dict() for k in ANGLE_NAMES}
    for k in ("phi", "theta"):
        a0, an, bn, _ = PUBLISHED_DEG[k]
        paper_first[k] = {
            "AN1": {"fit": fourier_fit[k]["AN"][0], "paper": an[0],
                    "rel_diff": fourier_fit[k]["AN"][0] / an[0] - 1.0},
            "BN1": {"fit": fourier_fit[k]["BN"][0], "paper": bn[0],
                    "rel_diff": fourier_fit[k]["BN"][0] / bn[0] - 1.0},
        }
    summary: dict[str, Any] = {
        "data": rec.info["source"],
        "outliers": list(rec_data.outliers),  # motion-capture glitches kept by allow_outliers
        "frames": rec.info["frames"],
        "duration_s": rec.info["duration_s"],
        "beta_deg": math.degrees(rec.beta),
        "beta_deg_paper": paper.LIVE_BETA_DEG,
        "yaw_offset_deg": math.degrees(rec.yaw_offset),
        "yaw_offset_deg_paper": paper.LIVE_YAW_OFFSET_DEG,
        "f_hz": rec.f,
        "f_hz_paper": paper.LIVE_F_HZ,
        "wingbeats": rec.wingbeats,
        "frequency_mode": rec.frequency_mode,
        "fit_frequencies_hz": {k: s.f_fit / s.multiple for k, s in rec.fits.items()},
        "fourier": fourier_fit,
        "fourier_paper": published.to_dict()["fourier"],
        "first_harmonics_vs_paper": paper_first,
        "fitted_theta_B_adjustment": "paper (mean -3 deg, harmonic x1.3) for the 'fitted' simulation and multipliers",
        "mean_velocity_model": flights["published"].mean_velocity_model.tolist(),
        "mean_velocity_measured": flights["published"].mean_velocity_measured.tolist(),
        "mean_velocity_model_fitted": flights["fitted"].mean_velocity_model.tolist(),
        "speeds": {k: speed_summary(c) for k, c in flights.items()},
        "flight": {k: c.to_dict() for k, c in flights.items()},
        "multipliers_published": _pairs(main["published"].multipliers),
        "multipliers_fitted": _pairs(main["fitted"].multipliers),
        "multipliers_method": method,
        "multipliers_note": note,
        "multipliers_paper": list(paper.LIVE_MULTIPLIERS),
        "multipliers_published_fd": _pairs(fd["published"].multipliers),
        "multipliers_fitted_fd": _pairs(fd["fitted"].multipliers),
        "floquet_reference": {
            "start_periods": fq.START_PERIODS,
            "v_start_published": fd["published"].v_start.tolist(),
            "v_start_fitted": fd["fitted"].v_start.tolist(),
            "fd_step_mps": fq.FD_STEP,
            "fd_rtol": fq.FD_RTOL,
        },
        "fitted_kinematics": fitted.to_dict(),
        "reconstruction_info": rec.info,
    }
    if stab:
        diff = max(
            float(np.max(np.abs(np.sort_complex(stab[k].multipliers) - np.sort_complex(fd[k].multipliers))))
            for k in stab
        )
        summary["multipliers_stability_vs_fd_max_abs_diff"] = diff
    objs = {"rec": rec, "published": published, "fitted": fitted, "flights": flights}
    return summary, objs
