"""The published gaits flown with the thorax free (docs/free_flight.md).

The paper prescribes the thorax's attitude R(t) (section 2.2) and names its dynamics as
future work. With ``body="free"`` (docs/model.md, Free thorax) the thorax is unactuated: its
attitude starts on the gait's thorax law (R(0) = exp(theta_B(0) e2^), W(0) = theta_B'(0) e2)
and then follows from eq 16's x and W rows. This module asks what that does to the
published gaits, before any trim:

- :func:`fly_free`: one gait flown free for a few wingbeats: thorax pitch after 1, 2 and 5
  wingbeats (unwrapped), when it first passes vertical (90 deg) and when it has turned a
  quarter turn away from its start, together with the mean pitching moment that the
  prescribed model hides: the external thorax moment ``tau_B`` that the prescribed run needs
  to hold the body on its law (section 6's body-holding torque, thorax frame), averaged over
  the wingbeat.
- :func:`published_free_flight`: the four published monarch cases (hover and climb, abdomen
  undulating and fixed) in both body-rate frames of eq 14.
- :func:`published_table`: their markdown table (the report section and the docs block).
- :func:`free_flight_report`: the report section of ``flapgym reproduce``.

Pitch is the elevation of the thorax's long axis, ``atan2(-R_31, R_11)`` (rad, nose up
positive in the paper's NED frame; equal to theta_B for a pure pitch R = exp(theta e2^)),
unwrapped along the flight so that a tumbling body keeps counting turns.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.physics import layout as L
from flapgym.sim.simulate import G, ModelOptions, simulate

__all__ = ["PUBLISHED_CASES", "PITCH_WINGBEATS", "thorax_pitch", "fly_free", "hidden_moment", "VARIANTS", "published_free_flight",
           "published_table", "orbit_verdict", "free_flight_report", "TRIM_CASES", "live_monarch_pitch", "trim_rows",
           "trim_table", "trim_verdict"]

#: (gait, abdomen undulating) of the paper's monarch cases (Table 1)
PUBLISHED_CASES: tuple[tuple[str, bool], ...] = (
    ("monarch-hover", True), ("monarch-hover", False), ("monarch-climb", True), ("monarch-climb", False))
#: wingbeats after which the free thorax's pitch is reported
PITCH_WINGBEATS = (1, 2, 5)
_SAMPLES = 201  # per wingbeat


def thorax_pitch(R: np.ndarray) -> np.ndarray:
    """Unwrapped pitch (rad) of thorax attitudes ``R`` (m, 3, 3), thorax to inertial:
    ``atan2(-R_31, R_11)``, the elevation of the thorax axis e1 (theta for R = exp(theta e2^))."""
    R = np.asarray(R, dtype=float)
    return np.unwrap(np.arctan2(-R[..., 2, 0], R[..., 0, 0]))


def _first_crossing(t: np.ndarray, s: np.ndarray) -> float | None:
    """First time (linear interpolation on the grid) where ``s`` changes sign from its start, or None."""
    sign0 = np.sign(s[0]) if s[0] != 0 else -1.0
    idx = np.nonzero(np.sign(s) != sign0)[0]
    if idx.size == 0:
        return None
    k = int(idx[0])
    if k == 0:
        return float(t[0])
    a, b = s[k - 1], s[k]
    return float(t[k - 1] + (t[k] - t[k - 1]) * (a / (a - b)))


def fly_free(gait: Any = "monarch-hover", *, abdomen: bool = True, insect: Any = None, periods: int = 5,
             options: ModelOptions = ModelOptions(), n_samples: int = _SAMPLES) -> dict[str, Any]:
    """Fly ``gait`` ``periods`` wingbeats with the thorax free, from the gait's v0 and thorax law at t = 0.

    Returns a JSON-ready dict: ``pitch_0`` and ``pitch_after`` (wingbeats -> rad, unwrapped,
    for the wingbeats of :data:`PITCH_WINGBEATS` within ``periods``), ``t_vertical`` (s and
    wingbeats: first time the pitch passes 90 deg; None if it does not) and
    ``t_quarter_turn`` (first time it is 90 deg away from its start), ``x_T``/``v_T``/``omega_T``
    (the free state after the last wingbeat: m, m/s, rad/s thorax frame), ``lateral_max``
    (largest |R_21|, |R_23|, |R_12|, |R_32|: zero for a symmetric gait flown symmetrically),
    and the prescribed run's body-holding torque over one wingbeat (``tau_B_mean`` (3,) N m,
    thorax frame, trapezoid mean; ``tau_B2_min``/``tau_B2_max`` of its pitch component;
    ``tau_B2_mean_over_mgl`` the mean pitch moment over weight times wing length).
    ``series`` carries t, the free pitch and the prescribed law's theta_B for plots.
    """
    from flapgym.physics.kinematics import angle_series_of
    from flapgym.sim.simulate import resolve

    if not (isinstance(periods, (int, np.integer)) and 1 <= periods <= 100):
        raise FlapgymValueError(f"periods must be an integer in [1, 100], got {periods!r}")
    ins, k = resolve(insect, gait)
    opts = dataclasses.replace(options, body="prescribed")
    free = simulate(ins, k, abdomen=abdomen, periods=int(periods), n_samples=n_samples, options=opts, body="free",
                    outputs=False, raise_on_failure=False)
    held = simulate(ins, k, abdomen=abdomen, periods=1, options=opts, body="prescribed")
    kin = (k if abdomen else k.without_abdomen()).kin()
    T = 1.0 / float(k.f)
    t = free.t
    pitch = thorax_pitch(free.R)
    law = angle_series_of(kin, t)[:, 9]
    m_per = n_samples - 1
    after = {str(w): float(pitch[w * m_per]) for w in PITCH_WINGBEATS if w * m_per < t.shape[0]}
    tv = _first_crossing(t, pitch - math.pi / 2)
    tq = _first_crossing(t, np.abs(pitch - pitch[0]) - math.pi / 2)
    tau = hidden_moment(kin, held.t, held.outputs, options.thorax_row)
    th = held.t
    mean = np.trapezoid(tau, th, axis=0) / (th[-1] - th[0])
    Rg = free.R
    lateral = float(np.max(np.abs(np.stack([Rg[:, 1, 0], Rg[:, 1, 2], Rg[:, 0, 1], Rg[:, 2, 1]])))) if t.size else 0.0
    mgl = float(ins.m * G * ins.l)
    return {
        "gait": gait if isinstance(gait, str) else getattr(k, "name", "gait"),
        "abdomen": "undulating" if abdomen else "fixed",
        "body_rate_frame": options.body_rate_frame,
        "thorax_row": options.thorax_row,
        "body": "free",
        "periods_flown": float((t[-1] - t[0]) / T) if t.size else 0.0,
        "status": int(free.status),
        "message": free.message,
        "T": T,
        "pitch_0": float(pitch[0]),
        "pitch_after": after,
        "law_pitch_after": {w: float(law[int(w) * m_per]) for w in after},
        "t_vertical": None if tv is None else {"s": tv, "wingbeats": tv / T},
        "t_quarter_turn": None if tq is None else {"s": tq, "wingbeats": tq / T},
        "x_T": free.x[-1].tolist(),
        "v_T": free.v[-1].tolist(),
        "omega_T": free.omega[-1].tolist(),
        "lateral_max": lateral,
        "tau_B_mean": mean.tolist(),
        "tau_B2_min": float(tau[:, 1].min()),
        "tau_B2_max": float(tau[:, 1].max()),
        "tau_B2_mean_over_mgl": float(mean[1] / mgl),
        "series": {"t": t.tolist(), "pitch": pitch.tolist(), "law_pitch": law.tolist()},
    }


def hidden_moment(kin: np.ndarray, t: np.ndarray, outputs: np.ndarray, thorax_row: str = "paper") -> np.ndarray:
    """The external thorax moment (m, 3) (N m, thorax frame) that holds the free thorax on the
    gait's thorax law along a prescribed run (sample times ``t``, its ``outputs`` grid): the
    prescribed model's body-holding torque tau_B (the thorax's Newton-Euler balance), plus the
    wings' root moments ``Q_R M_R + Q_L M_L`` when the thorax row is the paper's f_a, which
    leaves them out (docs/model.md, Free thorax)."""
    from flapgym.physics.kinematics import frames

    tau = np.array(outputs[:, L.O_TAUB:L.O_TAUB + 3], dtype=float)
    if thorax_row == "virtual-work":
        return tau
    for i, ti in enumerate(t):
        fr = frames(kin, float(ti))
        QR = np.asarray(fr[3]).reshape(3, 3)
        QL = np.asarray(fr[6]).reshape(3, 3)
        tau[i] += QR @ outputs[i, L.O_MR:L.O_MR + 3] + QL @ outputs[i, L.O_ML:L.O_ML + 3]
    return tau


#: (eq 14 frame, thorax row) variants of the published table
VARIANTS: tuple[tuple[str, str], ...] = (("paper", "paper"), ("consistent", "paper"), ("paper", "virtual-work"))


def published_free_flight(*, periods: int = 5, variants: Sequence[tuple[str, str]] = VARIANTS,
                          cases: Sequence[tuple[str, bool]] = PUBLISHED_CASES) -> list[dict[str, Any]]:
    """:func:`fly_free` for each published case and (eq 14 body-rate frame, thorax row) variant."""
    return [fly_free(g, abdomen=ab, periods=periods, options=ModelOptions(body_rate_frame=fr, thorax_row=row))
            for fr, row in variants for g, ab in cases]


def _deg(x: float) -> str:
    return f"{math.degrees(x):.1f}"


def published_table(rows: Sequence[dict[str, Any]]) -> str:
    """Markdown table of :func:`published_free_flight` rows (pitch in degrees, moments in uN m)."""
    ws = [str(w) for w in PITCH_WINGBEATS]
    out = ["| gait | abdomen | eq 14 frame | thorax row | pitch at t = 0 (deg) | "
           + " | ".join(f"pitch after {w} wingbeat{'s' if w != '1' else ''} (deg)" for w in ws)
           + " | passes 90 deg at (wingbeats) | quarter turn from start at (wingbeats) | "
           "mean pitch moment hidden, tau_B2 (uN m) | tau_B2 range over the wingbeat (uN m) | mean / (m g l) |",
           "|---|---|---|---|---|" + "---|" * len(ws) + "---|---|---|---|---|"]
    for r in rows:
        pa = [(_deg(r["pitch_after"][w]) if w in r["pitch_after"] else "not reached") for w in ws]
        tv = "never" if r["t_vertical"] is None else f"{r['t_vertical']['wingbeats']:.2f}"
        tq = "never" if r["t_quarter_turn"] is None else f"{r['t_quarter_turn']['wingbeats']:.2f}"
        out.append(f"| {r['gait']} | {r['abdomen']} | {r['body_rate_frame']} | {r['thorax_row']} | {_deg(r['pitch_0'])} | "
                   + " | ".join(pa)
                   + f" | {tv} | {tq} | {r['tau_B_mean'][1] * 1e6:+.1f} | "
                   f"{r['tau_B2_min'] * 1e6:+.0f} to {r['tau_B2_max'] * 1e6:+.0f} | {r['tau_B2_mean_over_mgl']:+.4f} |")
    return "\n".join(out)


def _plot_pitch(rows: Sequence[dict[str, Any]], path: Path) -> None:
    from flapgym.plotting import legend_above, require_matplotlib, save_figure

    plt = require_matplotlib()
    fig, axs = plt.subplots(1, 2, figsize=(11, 3.6), sharey=True)
    for ax, g in zip(axs, ("monarch-hover", "monarch-climb")):
        for r in rows:
            if r["gait"] != g or r["body_rate_frame"] != "paper" or r["thorax_row"] != "paper":
                continue
            s = r["series"]
            tw = np.asarray(s["t"]) / r["T"]
            ax.plot(tw, np.degrees(s["pitch"]), label=f"free, abdomen {r['abdomen']}")
            if r["abdomen"] == "undulating":
                ax.plot(tw, np.degrees(s["law_pitch"]), "k--", lw=1, label="prescribed law (eq 7)")
        ax.axhline(90.0, color="0.5", lw=0.8)
        ax.text(0.02, 0.96, g, transform=ax.transAxes, va="top", fontsize=9)
        ax.set_xlabel("t / T (wingbeats)")
        ax.grid(alpha=0.3)
        legend_above(ax)
    axs[0].set_ylabel("thorax pitch (deg, unwrapped)")
    save_figure(fig, path)


def orbit_verdict(orbits: Sequence[dict[str, Any]]) -> str:
    """The literature's claim (paper refs 32, 33) against the hover orbits' pitch multipliers."""
    hov = {o["abdomen"]: o for o in orbits
           if o["gait"] == "monarch-hover" and o.get("floquet") and o["thorax_row"] == "paper"}
    if set(hov) != {"undulating", "fixed"}:
        return "The hover orbits were not both found: the claim of refs 32, 33 is not tested here."
    pm = {a: max(m for m, lab in zip(o["floquet"]["moduli"], o["floquet"]["labels"]) if lab == "pitch")
          for a, o in hov.items()}
    head = (f"Largest pitch multiplier of the hover orbit (the paper's thorax row): {pm['undulating']:.3f} with the "
            f"prescribed undulation, {pm['fixed']:.3f} with the abdomen fixed. The claim of the paper's refs 32, 33 "
            "(butterfly flight is pitch-unstable without active abdomen control) is ")
    tail = " Passive abdomen flown free: the passive table; the energy-optimised free trims: their own table."
    if all(v > 1.0 for v in pm.values()):
        worse = " (the undulation makes it worse)" if pm["undulating"] > pm["fixed"] else ""
        return (head + "confirmed for these orbits: an open-loop abdomen, undulating or fixed, leaves the pitch "
                f"unstable{worse}." + tail)
    if all(v < 1.0 for v in pm.values()):
        return head + "refuted for these orbits: the pitch is stable with the abdomen undulating open loop and fixed." + tail
    st = "undulating" if pm["undulating"] < 1.0 else "fixed"
    return (head + f"refuted in part for these orbits: the pitch is stable with the abdomen {st} only "
            "(open loop: no active control)." + tail)


#: (task, abdomen) of the shipped free trims (flapgym/data/gaits/optimized/monarch-<task>-free[-fixed-abdomen].yaml)
TRIM_CASES: tuple[tuple[str, str], ...] = (("hover", "undulating"), ("hover", "fixed"), ("climb", "undulating"),
                                           ("climb", "fixed"))
#: where the passive abdomen flown with a free body (the fitted spring-damper, the best spring) joins the
#: trim table: its rows carry ``abdomen="passive"`` and the same keys (no optimised passive trim)
PASSIVE_ROW = {"abdomen": "passive", "computed": False,
               "note": "no optimised trim: the passive abdomen's free orbits of the published motion (fitted spring-damper, "
                       "best spring) are in the passive table (flapgym.stability.free_passive)"}


def _first_harmonic(t: np.ndarray, y: np.ndarray, T: float) -> tuple[float, float]:
    """(mean, first-harmonic amplitude) of samples ``y`` at ``t`` over one period [t0, t0 + T)
    (equally spaced, last sample left out)."""
    w = 2.0 * math.pi / T
    tt, yy = t[:-1], y[:-1]
    a, b = 2.0 * np.mean(yy * np.cos(w * tt)), 2.0 * np.mean(yy * np.sin(w * tt))
    return float(np.mean(yy)), float(math.hypot(a, b))


def live_monarch_pitch() -> dict[str, Any]:
    """The live monarch's body pitch (paper section 2.4, motion capture of trial 196, reconstructed by
    :mod:`flapgym.experiment`): mean and first-harmonic amplitude (rad) of the theta_B fit, as
    fitted and after the paper's adjustment for its simulations (mean -3 deg, harmonic x1.3)."""
    from flapgym.experiment.kinematics import PAPER_THETA_B_OFFSET_DEG, PAPER_THETA_B_SCALE
    from flapgym.experiment.mocap import load_mocap
    from flapgym.experiment.reconstruct import reconstruct

    fit = reconstruct(load_mocap(None)).fits["theta_B"]
    amp = float(math.hypot(fit.AN[0], fit.BN[0]))
    return {"mean": float(fit.A0), "amplitude": amp, "mean_adjusted": float(fit.A0) + math.radians(PAPER_THETA_B_OFFSET_DEG),
            "amplitude_adjusted": amp * PAPER_THETA_B_SCALE, "source": "motion capture, trial 196 (paper section 2.4)"}


def trim_rows(cases: Sequence[tuple[str, str]] = TRIM_CASES, *, floquet: bool = True) -> list[dict[str, Any]]:
    """The shipped free trims against the prescribed optimum of the same task and abdomen setting.

    For each shipped ``monarch-<task>-free[-fixed-abdomen]`` gait (cases without a shipped gait
    give ``found=False``): J flown free from its orbit (rel 1e-10, 1001 samples) and the
    prescribed optimum's J (the shipped ``monarch-<task>[-fixed-abdomen]-optimized``, same grid),
    the periodicity residual of the orbit, the thorax pitch along the orbit (mean, first-harmonic
    amplitude, range; rad), the orbit's initial state, and (``floquet``) its Floquet multipliers
    and modes (:func:`flapgym.stability.free_floquet.free_floquet` from the orbit, rel 1e-12)."""
    from flapgym.model.gait import load_gait
    from flapgym.sim.free import difference, free_state

    tight = ModelOptions().tight(1e-10)
    rows = []
    for task, ab in cases:
        suffix = "" if ab == "undulating" else "-fixed-abdomen"
        row: dict[str, Any] = {"task": task, "abdomen": ab, "gait": f"monarch-{task}-free{suffix}-optimized"}
        try:
            g = load_gait(row["gait"])
        except FlapgymValueError:
            rows.append(row | {"found": False})
            continue
        o = g.orbit
        r = simulate(None, g, body="free", options=tight, n_samples=1001)
        pr = simulate(None, f"monarch-{task}{suffix}-optimized", options=tight, n_samples=1001)
        p = thorax_pitch(r.R)
        mean, amp = _first_harmonic(r.t, p, g.T)
        y0 = free_state(r.x[0], r.R[0], r.v[0], r.omega[0])
        yT = free_state(r.x[-1], r.R[-1], r.v[-1], r.omega[-1])
        d = difference(y0, yT)
        row.update(found=True, J=r.J, J_prescribed=pr.J, J_ratio=r.J / pr.J, body="free",
                   thorax_row=o.thorax_row, body_rate_frame=o.body_rate_frame,
                   periodicity_residual=float(np.max(np.abs(d[3:]))),
                   dx=(d[:3] - g.target).tolist(), pitch_0=o.pitch_0, omega0=list(o.omega0), v0=list(g.v0),
                   pitch_mean=mean, pitch_amplitude=amp, pitch_min=float(p.min()), pitch_max=float(p.max()),
                   mean_power=r.mean_power, mean_power_prescribed=pr.mean_power, f=g.f)
        if floquet:
            from flapgym.stability.free_floquet import free_floquet

            f = free_floquet(None, g, v0=g.v0, R0=o.R, omega0=o.omega0,
                             options=ModelOptions(thorax_row=o.thorax_row, body_rate_frame=o.body_rate_frame)).to_dict()
            f.pop("monodromy")
            row["floquet"] = f
        rows.append(row)
    return rows


def _pitch_moduli(f: dict[str, Any]) -> list[float]:
    return [m for m, lab in zip(f["moduli"], f["labels"]) if lab == "pitch"]


def trim_table(rows: Sequence[dict[str, Any]], live: dict[str, Any] | None = None) -> str:
    """Markdown table of :func:`trim_rows` (J, pitch in degrees, multipliers), with the live
    monarch's pitch (:func:`live_monarch_pitch`) as the last row when given, and the passive
    abdomen's place (:data:`PASSIVE_ROW`)."""
    out = ["| task | abdomen | J free (eq 19) | J prescribed optimum | free / prescribed | pitch mean +- 1st harmonic (deg) "
           "| pitch range (deg) | orbit residual | largest multiplier moduli (label) | largest pitch modulus | stable |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if not r.get("found"):
            out.append(f"| {r['task']} | {r['abdomen']} | no trim shipped: no periodic orbit found inside the paper's bounds (docs/free_flight.md, section 4) | | | | | | | | |")
            continue
        f = r.get("floquet")
        mods = "n/a" if f is None else ", ".join(f"{m:.3g} ({lab})" for m, lab in zip(f["moduli"][:4], f["labels"][:4]))
        pm = "n/a" if f is None else (f"{max(_pitch_moduli(f)):.3g}" if _pitch_moduli(f) else "none")
        st = "n/a" if f is None else ("yes" if f["stable"] else "no")
        out.append(f"| {r['task']} | {r['abdomen']} | {r['J']:.5g} | {r['J_prescribed']:.5g} | {r['J_ratio']:.4f} | "
                   f"{_deg(r['pitch_mean'])} +- {_deg(r['pitch_amplitude'])} | {_deg(r['pitch_min'])} to {_deg(r['pitch_max'])} | "
                   f"{r['periodicity_residual']:.1e} | {mods} | {pm} | {st} |")
    out.append(f"| hover | {PASSIVE_ROW['abdomen']} | no optimised trim: see the passive abdomen's free orbits | | | | | | | | |")
    if live is not None:
        out.append(f"| live monarch (section 2.4) | undulating | | | | {_deg(live['mean'])} +- {_deg(live['amplitude'])} "
                   f"({_deg(live['mean_adjusted'])} +- {_deg(live['amplitude_adjusted'])} as the paper simulated it) | | | | | |")
    return "\n".join(out)


def trim_verdict(rows: Sequence[dict[str, Any]]) -> str:
    """The paper's question on the energy-optimised free trims: undulating against fixed abdomen,
    which orbit is stable and by how much (largest multiplier modulus, largest pitch modulus)."""
    found = {(r["task"], r["abdomen"]): r for r in rows if r.get("found") and r.get("floquet")}
    lines = []
    for task in ("hover", "climb"):
        u, x = found.get((task, "undulating")), found.get((task, "fixed"))
        if u is None and x is None:
            continue
        parts = []
        for name, r in (("undulating", u), ("fixed", x)):
            if r is None:
                parts.append(f"abdomen {name}: no trim shipped")
                continue
            f = r["floquet"]
            pm = _pitch_moduli(f)
            parts.append(f"abdomen {name}: J {r['J']:.5g} ({100 * (r['J_ratio'] - 1):+.1f}% against the prescribed "
                         f"optimum), largest multiplier {max(f['moduli']):.3g}, largest pitch multiplier "
                         + (f"{max(pm):.3g}" if pm else "none") + f", {'stable' if f['stable'] else 'unstable'}")
        verdict = ""
        if u is not None and x is not None:
            a, b = max(u["floquet"]["moduli"]), max(x["floquet"]["moduli"])
            if u["floquet"]["stable"] != x["floquet"]["stable"]:
                verdict = f" Only the {'undulating' if u['floquet']['stable'] else 'fixed'}-abdomen orbit is stable."
            else:
                both = "stable" if u["floquet"]["stable"] else "unstable"
                verdict = (f" Both orbits are {both}; the {'undulating' if a < b else 'fixed'}-abdomen orbit's largest "
                           f"multiplier is smaller by {abs(a - b):.3g} ({100 * abs(a - b) / max(a, b):.0f}%).")
        lines.append(f"Free {task} trims: " + "; ".join(parts) + "." + verdict)
    return " ".join(lines) if lines else "No free trim shipped: the paper's question is not answered here."


def free_flight_report(out: Path, quick: bool = True) -> dict[str, Any]:
    """The report section "Free flight: the thorax let go" (``flapgym reproduce``, full and quick)."""
    rows = published_free_flight()
    fig = "free_flight_pitch.png"
    figs: list[str] = []
    try:
        _plot_pitch(rows, Path(out) / fig)
        figs.append(fig)
    except ImportError:
        pass
    hov = next(r for r in rows if r["gait"] == "monarch-hover" and r["abdomen"] == "undulating"
               and r["body_rate_frame"] == "paper" and r["thorax_row"] == "paper")
    md = ["## Free flight: the thorax let go (the paper's future work)", "",
          "The paper prescribes the thorax attitude R(t) (section 2.2). Here the published gaits (Table 1, "
          "four-decimal parameters, their v0) are flown with the thorax free and unactuated (eq 16's x and W rows "
          "with the wing and abdomen attitudes relative to the thorax prescribed by eqs 4-8; docs/model.md, Free "
          "thorax), starting on the gait's thorax law at t = 0. Pitch: elevation of the thorax axis, unwrapped. "
          "The moment the prescribed model hides: the body-holding torque tau_B that the prescribed run needs to "
          "keep the thorax on its law (thorax frame, e2 component), averaged over one wingbeat; m g l = weight "
          "times wing length. Both body-rate frames of eq 14 (as printed, `paper`; `consistent`) and both thorax rows "
          "(`paper`: eq 16's f_a as printed, without the wings' root moments in the thorax row, which gives the "
          "model's check value; `virtual-work`: with them; docs/model.md, Free thorax).", "",
          published_table(rows), "",
          f"With the hover gait (abdomen undulating, eq 14 as printed) the free thorax passes 90 deg after "
          f"{'never' if hov['t_vertical'] is None else '%.2f' % hov['t_vertical']['wingbeats']} wingbeats and has "
          f"pitched {_deg(hov['pitch_after']['1'] - hov['pitch_0'])} deg up after one: none of the published gaits can be flown with an unactuated thorax; their "
          "periodicity rests on the hidden moment in the last columns. Periodic free orbits need a trim "
          "(docs/free_flight.md).", "",
          *[f"![{f}]({f})" for f in figs], ""]
    from flapgym.stability.free_floquet import orbit_table, published_free_orbits

    orbits = published_free_orbits()
    md[-len(figs) - 1:-len(figs) - 1] = [
        "Periodic free orbits of the published wing and abdomen motion (Newton shooting on the initial pitch, v1, v3 "
        "and W2; periodic in attitude, velocity and angular velocity, not in position: they drift), and their Floquet "
        "multipliers (12 tangent coordinates less the three position ones, by central differences of the flow; "
        "labels from the eigenvectors; docs/free_flight.md). These are not energy-minimising trims.", "",
        orbit_table(orbits), "", orbit_verdict(orbits), ""]
    trims = trim_rows(floquet=not quick)
    live = live_monarch_pitch()
    md[-len(figs) - 1:-len(figs) - 1] = [
        "Free trims (`flapgym optimize --body free`: energy-minimising gaits whose wingbeat returns attitude, "
        "velocity and angular velocity and moves by the task's x_f; shipped with their orbits): J against the "
        "prescribed optimum of the same task and abdomen setting, the emergent thorax pitch against the live "
        "monarch's (section 2.4 motion capture)"
        + (", their Floquet multipliers (the full report)." if not quick else
           "; the multipliers are in the full report (`flapgym reproduce` without --quick)."), "",
        trim_table(trims, live), ""] + ([trim_verdict(trims), ""] if not quick else [])
    passive = None
    if quick:
        md[-len(figs) - 1:-len(figs) - 1] = [
            "The passive abdomen with a free body (the fitted spring-damper and the best spring of a stiffness sweep, "
            "their free orbits and multipliers in 14 tangent coordinates) is in the full report.", ""]
    else:
        from flapgym.stability.free_passive import free_passive_rows, passive_markdown

        passive = free_passive_rows()
        md[-len(figs) - 1:-len(figs) - 1] = [passive_markdown(passive, orbits), ""]
    data = {"cases": [{k: v for k, v in r.items() if k != "series"} for r in rows], "orbits": orbits,
            "trims": trims, "live_pitch": live, "passive": passive,
            "source": "published gaits (paper Table 1), flapgym free-thorax model"}
    return {"md": "\n".join(md), "data": data, "figures": figs}
