"""The paper's question with a free body: is the thorax's pitch stable with a passive abdomen?

The paper prescribes the thorax's attitude and asks, as future work, how abdomen undulation
affects the attitude's stability; ``flapgym passive`` (docs/passive.md) showed that with the
thorax prescribed the fitted spring-damper (section 3.2) reproduces the hover undulation. Here
both are free: the thorax unactuated (docs/model.md, Free thorax) and the abdomen's relative
pitch driven by the spring-damper alone (``abdomen="passive"``, ``model="free-passive"``).

- :func:`fly_free_passive`: the published gait flown so, from its v0, thorax law and abdomen law
  at t = 0: thorax pitch after 1, 2 and 5 wingbeats (unwrapped, as
  :func:`flapgym.stability.free_flight.thorax_pitch`) and the abdomen's pitch.
- :func:`free_passive_case`: for one gait and spring, that flight, the first wingbeat's multipliers
  (14 tangent coordinates, like-for-like with the undulating and fixed rows of the first-wingbeat
  Floquet table) and the periodic free orbit (Newton shooting with theta_A, theta_A' periodic too,
  :func:`flapgym.stability.free_floquet.free_orbit`) with its multipliers and modes.
- the springs: the fitted law as the paper prints it, and for the sweep the dissipative law
  (k, |c|, tau_0) (a passive joint cannot have c < 0: docs/passive.md, the climb's fit) scaled by
  a stiffness factor s (k, |c| and tau_0 all times s: the same rest angle tau_0/k and the same
  ratio c/k; s -> infinity holds the abdomen at its rest angle, the fixed abdomen's limit).
  :func:`best_spring` picks, from a sweep of s, the law whose free orbit has the smallest largest
  pitch multiplier: the best spring for the body's pitch. :func:`free_passive_rows` runs it all.
- :func:`passive_table` and :func:`passive_verdict`: the markdown rows and the answer, side by side
  with the undulating and fixed abdomen's orbits.

Every row states the eq 14 body-rate frame and the thorax row it used.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.sim.simulate import ModelOptions, fitted_spring, simulate

__all__ = ["STIFFNESS_SWEEP", "PASSIVE_CASES", "scaled_spring", "fly_free_passive", "free_passive_case",
           "best_spring", "free_passive_rows", "longitudinal_multiplier", "lateral_multiplier", "passive_table",
           "passive_verdict", "passive_markdown", "LONGITUDINAL_LABELS"]

#: stiffness factors s of the sweep (the law (k, c, tau_0) times s; 1 is the paper's fit)
STIFFNESS_SWEEP: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0)
#: (gait, stiffness factor, dissipative) of the published cases flown with the fitted law as printed
PASSIVE_CASES: tuple[tuple[str, float, bool], ...] = (("monarch-hover", 1.0, False), ("monarch-climb", 1.0, False))
_WINGBEATS = (1, 2, 5)


def scaled_spring(gait: str, s: float = 1.0, dissipative: bool = True) -> tuple[float, float, float]:
    """The paper's fitted (k, c, tau_0) of ``gait`` times the stiffness factor ``s`` > 0, with
    ``dissipative`` the damping's magnitude |c| (the climb's fit has c < 0)."""
    if not (isinstance(s, (int, float)) and math.isfinite(s) and s > 0):
        raise FlapgymValueError(f"stiffness factor must be a finite number > 0, got {s!r}")
    k, c, t0 = fitted_spring(gait)
    return float(s * k), float(s * (abs(c) if dissipative else c)), float(s * t0)


def fly_free_passive(gait: str = "monarch-hover", spring: Sequence[float] | None = None, *, periods: int = 5,
                     options: ModelOptions = ModelOptions()) -> dict[str, Any]:
    """``gait`` flown ``periods`` wingbeats with the thorax free and the abdomen passive under
    ``spring`` (default the paper's fit), from the gait's v0 and laws at t = 0. Returns a
    JSON-ready dict: ``pitch_0``, ``pitch_after`` (wingbeats -> rad, unwrapped), ``theta_A_0`` and
    ``theta_A_after`` (rad), ``status``, ``message``, the options used."""
    from flapgym.sim.free import initial_free_state, state_parts
    from flapgym.sim.simulate import STATUS_MESSAGES, Simulator, resolve, with_spring
    from flapgym.stability.free_flight import thorax_pitch

    ins, k = resolve(None, gait)
    spring = fitted_spring(gait) if spring is None else tuple(float(x) for x in spring)
    kin = with_spring(k.kin(), spring)
    n = 201
    r = Simulator(ins, dataclasses.replace(options, body="free")).run(
        kin, initial_free_state(kin, v0=k.v0, passive=True), periods=periods, n_samples=n, objective=False,
        outputs=True, model="free-passive")
    st = int(r.status[0])
    p = state_parts(r.y[0])
    pitch = thorax_pitch(p["R"])
    thA = p["theta_A"]
    m = n - 1
    done = [w for w in _WINGBEATS if w <= periods and st == 0]
    return {"gait": gait, "abdomen": "passive", "spring": dict(zip(("k", "c", "tau_0"), spring)),
            "body": "free", "body_rate_frame": options.body_rate_frame, "thorax_row": options.thorax_row,
            "status": st, "message": STATUS_MESSAGES[st], "pitch_0": float(pitch[0]),
            "pitch_after": {str(w): float(pitch[w * m]) for w in done},
            "theta_A_0": float(thA[0]), "theta_A_after": {str(w): float(thA[w * m]) for w in done}}


#: the modes of the symmetric (pitch-plane) block: a mirror-symmetric orbit's monodromy decouples
#: into it and the lateral block (sideslip, roll, yaw), so each eigenvector lies in one of them
LONGITUDINAL_LABELS = ("surge", "heave", "pitch", "abdomen")


def _largest(floquet: dict[str, Any] | None, lon: bool) -> float | None:
    if not floquet:
        return None
    m = [mod for mod, lab in zip(floquet["moduli"], floquet["labels"]) if (lab in LONGITUDINAL_LABELS) == lon]
    return float(max(m)) if m else None


def longitudinal_multiplier(floquet: dict[str, Any] | None) -> float | None:
    """The largest |rho| of the longitudinal (pitch-plane) modes of a JSON-ready Floquet result
    (labels :data:`LONGITUDINAL_LABELS`: the body's pitch, surge, heave and the abdomen's pitch,
    which a passive abdomen couples), or None. The answer to "is the pitch stable?": an unstable
    pitch-abdomen mode can carry the ``abdomen`` label when the abdomen's share is the larger."""
    return _largest(floquet, True)


def lateral_multiplier(floquet: dict[str, Any] | None) -> float | None:
    """The largest |rho| of the lateral modes (sideslip, roll, yaw), or None."""
    return _largest(floquet, False)


def _lon(r: dict[str, Any]) -> float | None:
    return longitudinal_multiplier(r["orbit"].get("floquet"))


def free_passive_case(gait: str, s: float = 1.0, dissipative: bool = True, *, options: ModelOptions = ModelOptions(),
                      fly: bool = True) -> dict[str, Any]:
    """One row: ``gait`` with the fitted law times ``s`` (:func:`scaled_spring`, ``dissipative``
    its damping's magnitude): the free flight
    (``flight``, with ``fly``), the first wingbeat's Floquet analysis from the gait's state
    (``first_wingbeat``, 14 coordinates, without the monodromy) and the periodic free orbit
    (``orbit``, with its ``floquet`` when converged), ``longitudinal_multiplier`` the orbit's
    largest longitudinal |rho| (:func:`longitudinal_multiplier`)."""
    from flapgym.stability.free_floquet import free_floquet, free_orbit

    spring = scaled_spring(gait, s, dissipative)
    row: dict[str, Any] = {"gait": gait, "stiffness_factor": float(s), "dissipative": bool(dissipative),
                           "spring": dict(zip(("k", "c", "tau_0"), spring)),
                           "body_rate_frame": options.body_rate_frame, "thorax_row": options.thorax_row}
    if fly:
        row["flight"] = fly_free_passive(gait, spring, options=options)
    f = free_floquet(None, gait, abdomen="passive", spring=spring, options=options).to_dict()
    f.pop("monodromy")
    row["first_wingbeat"] = f
    o = free_orbit(None, gait, abdomen="passive", spring=spring, options=options, max_iter=15)
    if not o["converged"]:
        # Newton from the gait's state can lose the orbit (the climb's abdomen folds over in its
        # first wingbeats): again from the fixed abdomen's free orbit, the abdomen on its law at t = 0
        y0 = _fixed_orbit_start(gait, options)
        if y0 is not None:
            o2 = free_orbit(None, gait, abdomen="passive", spring=spring, options=options, y0=y0)
            o2["start"] = "the fixed abdomen's free orbit"
            if o2["converged"] or o2["residual"] < o["residual"]:
                o = o2
    o.setdefault("start", "the gait's state at t = 0")
    if o["converged"]:
        fo = free_floquet(None, gait, abdomen="passive", spring=spring, options=options, v0=o["v0"], R0=o["R0"],
                          omega0=o["omega0"], abdomen0=o["abdomen0"]).to_dict()
        fo.pop("monodromy")
        o["floquet"] = fo
    row["orbit"] = o
    row["longitudinal_multiplier"] = longitudinal_multiplier(o.get("floquet"))
    return row


_FIXED_STARTS: dict[tuple[str, ModelOptions], Any] = {}


def _fixed_orbit_start(gait: str, options: ModelOptions) -> np.ndarray | None:
    """The 23-number start: the fixed abdomen's periodic free orbit (thorax state) with the
    abdomen on the gait's law at t = 0, or None if that orbit is not found (cached per gait)."""
    from flapgym.sim.free import free_state
    from flapgym.sim.simulate import resolve
    from flapgym.physics.kinematics import angles_of
    from flapgym.stability.free_floquet import free_orbit

    key = (gait, options)
    if key not in _FIXED_STARTS:
        o = free_orbit(None, gait, abdomen=False, options=options)
        y = None
        if o["converged"]:
            a = angles_of(resolve(None, gait)[1].kin(), 0.0)
            y = free_state((0.0, 0.0, 0.0), o["R0"], o["v0"], o["omega0"], (float(a[12]), float(a[13])))
        _FIXED_STARTS[key] = y
    return _FIXED_STARTS[key]


def best_spring(rows: Sequence[dict[str, Any]]) -> dict[str, Any] | None:
    """The sweep's row (:func:`free_passive_case`) whose converged orbit has the smallest largest
    longitudinal multiplier (None if no orbit converged)."""
    ok = [r for r in rows if _lon(r) is not None]
    return min(ok, key=_lon) if ok else None


def free_passive_rows(options: ModelOptions = ModelOptions(), factors: Sequence[float] = STIFFNESS_SWEEP,
                      parts: Sequence[str] = ("fitted", "hover", "climb"), done: dict[str, Any] | None = None,
                      on_row=None) -> dict[str, Any]:
    """The passive rows of the free-flight study, JSON-ready (:func:`passive_markdown` renders them):
    ``fitted`` the published cases with the paper's fit as printed (:data:`PASSIVE_CASES`);
    ``sweep_hover``/``sweep_climb`` a row per stiffness factor of the dissipative law (no flight)
    and ``best_hover``/``best_climb`` the best spring (:func:`best_spring`) flown as well. ``done``
    (an earlier result) is resumed: the rows it has are kept; ``on_row(result)`` is called after
    each row (to store it: an interrupted run loses nothing finished)."""
    out: dict[str, Any] = dict(done or {})
    out.update(body_rate_frame=options.body_rate_frame, thorax_row=options.thorax_row)
    kept = [r for k in ("fitted", "sweep_hover", "sweep_climb", "best_hover", "best_climb")
            for r in (out.get(k) or [] if k in ("fitted", "sweep_hover", "sweep_climb") else [out.get(k)]) if r]
    old = [r for r in kept if "longitudinal_multiplier" not in r]
    for r in old:  # rows of an earlier version without the figure: it follows from their multipliers
        r["longitudinal_multiplier"] = _lon(r)
    if old and on_row:
        on_row(out)
    for part in parts:
        if part == "fitted":
            if "fitted" not in out:
                out["fitted"] = [free_passive_case(g, s, d, options=options) for g, s, d in PASSIVE_CASES]
                if on_row:
                    on_row(out)
            continue
        gait = f"monarch-{part}"
        rows = out.setdefault(f"sweep_{part}", [])
        for s in factors:
            if any(r["stiffness_factor"] == s for r in rows):
                continue
            rows.append(free_passive_case(gait, s, options=options, fly=False))
            rows.sort(key=lambda r: r["stiffness_factor"])
            if on_row:
                on_row(out)
        if f"best_{part}" not in out:
            b = best_spring(rows)
            out[f"best_{part}"] = None if b is None else free_passive_case(gait, b["stiffness_factor"], options=options)
            if on_row:
                on_row(out)
    return out


def _deg(x: float | None) -> str:
    return "n/a" if x is None else f"{math.degrees(x):.1f}"


def _lonlat(f: dict[str, Any] | None) -> str:
    if f is None:
        return "n/a"
    a, b = longitudinal_multiplier(f), lateral_multiplier(f)
    return f"{'n/a' if a is None else f'{a:.3g}'} / {'n/a' if b is None else f'{b:.3g}'}"


def passive_table(rows: Sequence[dict[str, Any]], reference_orbits: Sequence[dict[str, Any]] = ()) -> str:
    """Markdown: one line per passive row (:func:`free_passive_case`), then the undulating and
    fixed abdomen's orbits of the same gaits and thorax row (``reference_orbits``, rows of
    :func:`flapgym.stability.free_floquet.published_free_orbits`) for comparison."""
    out = ["| gait | abdomen | spring (k, c, tau_0) | pitch after 1, 2, 5 wingbeats (deg) | first wingbeat: largest "
           "multiplier moduli (label) | orbit converged (residual) | orbit multiplier moduli (label) | largest "
           "longitudinal / lateral multiplier | stable |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r is None:
            continue
        sp = r["spring"]
        fl = r.get("flight")
        pa = ("n/a" if fl is None else ", ".join(_deg(fl["pitch_after"].get(str(w))) for w in _WINGBEATS))
        fw = r["first_wingbeat"]
        fwm = ", ".join(f"{m:.3g} ({lab})" for m, lab in zip(fw["moduli"][:3], fw["labels"][:3]))
        o = r["orbit"]
        f = o.get("floquet")
        om = "n/a" if f is None else ", ".join(f"{m:.3g} ({lab})" for m, lab in zip(f["moduli"], f["labels"]))
        st = "n/a" if f is None else ("yes" if f["stable"] else "no")
        law = f"{r['stiffness_factor']:g} x fit" + (", |c|" if r.get("dissipative") and r["spring"]["c"] >= 0
                                                    and fitted_spring(r["gait"])[1] < 0 else "")
        out.append(f"| {r['gait']} | passive, {law} | ({sp['k']:.4g}, {sp['c']:.4g}, "
                   f"{sp['tau_0']:.4g}) | {pa} | {fwm} | {'yes' if o['converged'] else 'no'} ({o['residual']:.1e}) | "
                   f"{om} | {_lonlat(f)} | {st} |")
    for o in reference_orbits:
        f = o.get("floquet")
        om = "n/a" if f is None else ", ".join(f"{m:.3g} ({lab})" for m, lab in zip(f["moduli"], f["labels"]))
        st = "n/a" if f is None else ("yes" if f["stable"] else "no")
        out.append(f"| {o['gait']} | {o['abdomen']} | - | - | - | {'yes' if o['converged'] else 'no'} "
                   f"({o['residual']:.1e}) | {om} | {_lonlat(f)} | {st} |")
    return "\n".join(out)


def passive_verdict(result: dict[str, Any], reference_orbits: Sequence[dict[str, Any]] = ()) -> str:
    """The paper's question answered in words: for each gait, whether a passive abdomen (the fitted
    law, the best spring of the sweep) leaves the free body's pitch stable: its largest longitudinal
    multiplier (:func:`longitudinal_multiplier`) against the undulating and fixed abdomen's orbits
    (same thorax row), and the lateral modes' beside it."""
    row = result.get("thorax_row", "paper")
    ref = {(o["gait"], o["abdomen"]): longitudinal_multiplier(o.get("floquet")) for o in reference_orbits
           if o.get("thorax_row", "paper") == row}
    lines = []
    for gait in ("monarch-hover", "monarch-climb"):
        key = gait.split("-")[1]
        fit = next((r for r in result.get("fitted", []) if r["gait"] == gait), None)
        best = result.get(f"best_{key}")
        sweep = result.get(f"sweep_{key}", [])
        parts = []
        for name, r in (("the fitted law", fit), ("the best spring of the sweep", best)):
            if r is None:
                parts.append(f"{name}: no periodic free orbit found")
                continue
            pm = _lon(r)
            if pm is None:
                parts.append(f"{name} ({r['stiffness_factor']:g} x fit): no periodic free orbit "
                             f"(residual {r['orbit']['residual']:.1e})")
            else:
                lat = lateral_multiplier(r["orbit"]["floquet"])
                parts.append(f"{name} ({r['stiffness_factor']:g} x fit): largest longitudinal (pitch-plane) "
                             f"multiplier {pm:.3g}, pitch {'stable' if pm < 1 else 'unstable'}"
                             + ("" if lat is None else f" (lateral {lat:.3g}: the orbit "
                                f"{'stable' if max(pm, lat) < 1 else 'unstable'})"))
        conv = [r for r in sweep if _lon(r) is not None]
        rng = ""
        if conv:
            fs = ", ".join(f"{r['stiffness_factor']:g}" for r in sweep)
            lo = min(_lon(r) for r in conv)
            hi = max(_lon(r) for r in conv)
            rng = (f"; over the sweep s = {fs} it ranges {lo:.3g} to {hi:.3g} "
                   f"({len(conv)} of {len(sweep)} orbits converged)")
        cmp = ", ".join(f"{ab} {v:.3g}" for ab in ("undulating", "fixed") if (v := ref.get((gait, ab))) is not None)
        lines.append(f"**{gait}** (eq 14 {result.get('body_rate_frame', 'paper')}, thorax row {row}): "
                     + "; ".join(parts) + rng + (f". The same wing motion's orbits: {cmp}." if cmp else "."))
    return "\n\n".join(lines)


def passive_markdown(result: dict[str, Any], reference_orbits: Sequence[dict[str, Any]] = ()) -> str:
    """The passive rows for docs/free_flight.md and the report: the table of the fitted and best
    springs (with the undulating and fixed abdomen's orbits of ``reference_orbits``), the sweep's
    longitudinal multipliers, and :func:`passive_verdict`."""
    rows = list(result.get("fitted", []))
    for key in ("hover", "climb"):
        b = result.get(f"best_{key}")
        if b is not None:
            rows.append(b)
    ref = [o for o in reference_orbits if o.get("thorax_row", "paper") == result.get("thorax_row", "paper")]
    sweep = ["| gait | " + " | ".join(f"s = {s:g}" for s in STIFFNESS_SWEEP) + " |",
             "|---|" + "---|" * len(STIFFNESS_SWEEP)]
    for key in ("hover", "climb"):
        by = {r["stiffness_factor"]: r for r in result.get(f"sweep_{key}", [])}
        if not by:
            continue
        cells = []
        for s in STIFFNESS_SWEEP:
            r = by.get(s)
            pm = None if r is None else _lon(r)
            cells.append("-" if r is None else ("no orbit" if pm is None else f"{pm:.3g}"))
        sweep.append(f"| monarch-{key} | " + " | ".join(cells) + " |")
    return "\n".join([
        f"**Passive abdomen, free body** (eq 14 {result.get('body_rate_frame', 'paper')}, thorax row "
        f"{result.get('thorax_row', 'paper')}; the abdomen's pitch under tau_A2 = -k theta_A - c theta_A' + tau_0; "
        "pitch from the gait's state at t = 0; multipliers in 14 tangent coordinates less the three position ones; "
        "longitudinal: the pitch-plane modes (surge, heave, pitch, abdomen), which a symmetric orbit decouples from "
        "the lateral ones (sideslip, roll, yaw)):",
        "", passive_table(rows, ref), "",
        "Largest longitudinal (pitch-plane) multiplier of the free orbit against the stiffness factor s (the fitted law, its damping's "
        "magnitude |c|, times s):", "",
        *sweep, "", passive_verdict(result, ref)])
