"""The flight envelope: the optimizer's speed task swept over forward speeds (issue 32).

For every speed U of the sweep and both abdomen settings (undulating and fixed, each
optimised on its own), :func:`sweep` runs the multistart optimizer
(:func:`flapgym.baselines.optimize`, ``task="cruise"``: ``x(T) - x(0) = U_vec T``) in
``DIR/<case>/`` (resumable, as ``flapgym optimize``), then checks and measures the optimum
(:func:`analyse`): its periodic orbit re-found by the Floquet orbit finder (|v(T) - v(0)|
on its own orbit), its Floquet multipliers, mean mechanical power (sum of the joints'
mean |P_i|, as the paper's Figs 6-8), J and cost of transport ``P / (m g U)``.

The speeds are solved in increasing order and each speed's optimum is an extra start of
the next one (same abdomen setting), on top of the Sobol design's starts: the envelope is
continuous in U, so the neighbour's optimum is a good start, and the design's starts keep
the search global. The fixed abdomen's optimum (theta_Am = 0) is a feasible point of the
undulating problem, so where the undulating search ends infeasible or above it, the
undulating case is searched again from it (``DIR/<case>-from-fixed/``) and the better
result kept. A speed where no start is feasible (within the Table 1 bounds, which
include |v0| <= 2 m/s per component) is recorded with the smallest periodicity residual
reached, and warm-starts nothing.

Files: ``DIR/<case>/`` the optimizer's run, ``DIR/<case>/analysis.json`` the checks,
``DIR/gaits/<case>.yaml`` the optimum, ``DIR/envelope.json`` the whole sweep (written after
every speed). An interrupted sweep resumes from the cases already finished.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from flapgym.baselines.files import atomic_write, jsonable, prepare_out, write_gait_yaml
from flapgym.baselines.settings import OptimizerSettings, case_name
from flapgym.errors import FlapgymValueError
from flapgym.model.envelope import Envelope, load_envelope, shipped_envelope  # noqa: F401  (the sweep's reader lives in the model layer)
from flapgym.model.task import flight_velocity

__all__ = ["sweep", "analyse", "open_loop_check", "Envelope", "load_envelope", "shipped_envelope", "DEFAULT_SPEEDS",
           "ENVELOPE_SETTINGS", "PERIODIC_DV"]

#: The sweep's speeds (m/s): 0 to 3 in steps of 0.25 (13 speeds).
DEFAULT_SPEEDS = tuple(0.25 * i for i in range(13))
#: The envelope's optimizer settings: one design start (the best-ranked of 32 Sobol points)
#: per speed besides the neighbour's optimum, so the two starts of a speed run side by side
#: on two cores (``flapgym optimize`` runs 6 of 64).
ENVELOPE_SETTINGS = OptimizerSettings(starts=1, n_design=32)
#: |v(T) - v(0)| (m/s) an optimum must reach on its own orbit to count as periodic.
PERIODIC_DV = 1e-8


def _speeds(speeds: Sequence[float], name: str = "speeds") -> list[float]:
    try:
        out = sorted({float(flight_velocity(s, 0.0, names=(name, "climb_angle"))[0]) for s in speeds})
    except TypeError:
        raise FlapgymValueError(f"{name} must be a list of speeds >= 0 m/s, got {speeds!r}") from None
    if not out:
        raise FlapgymValueError(f"{name} must hold at least one speed >= 0 m/s")
    return out


def analyse(insect: str, gait: Any, abdomen: bool, speed: float, climb_angle: float = 0.0) -> dict[str, Any]:
    """Checks and measures of one optimum: periodic-orbit residual (tight accuracy), Floquet
    multipliers, mean mechanical power (W), cost of transport, x(T) - x(0) against U_vec T."""
    from flapgym.model.insect import G, load_insect
    from flapgym.sim.simulate import simulate
    from flapgym.stability.floquet import find_orbit, floquet

    ins = load_insect(insect)
    orb = find_orbit(ins, gait, abdomen=abdomen)
    fl = floquet(ins, gait, find_orbit=True, abdomen=abdomen, n_samples=0)
    w = simulate(ins, gait, abdomen=abdomen, v0=orb.v0)
    U_vec = np.asarray(flight_velocity(speed, climb_angle))
    drift_err = np.asarray(orb.x_drift) - U_vec / gait.f
    rho = None if fl.velocity_multipliers is None else np.asarray(fl.velocity_multipliers)
    P = float(w.mean_power)
    return {
        "speed": float(speed), "climb_angle": float(climb_angle), "abdomen": bool(abdomen),
        "f": float(gait.f), "v0": orb.v0.tolist(),
        "orbit_residual": float(orb.residual), "orbit_converged": bool(orb.converged),
        "periodic": bool(orb.converged and orb.residual <= PERIODIC_DV),
        "x_drift_error": drift_err.tolist(), "J": float(w.J), "mean_power": P,
        "cost_of_transport": (P / (ins.m * G * speed)) if speed > 0 else None,
        "multipliers_abs": None if rho is None else np.abs(rho).tolist(),
        "slowest_multiplier": None if rho is None else float(np.max(np.abs(rho))),
        "slowest_exponent": float(fl.slowest_exponent), "stable": fl.stable, "floquet_status": fl.message,
    }


def sweep(speeds: Sequence[float] = DEFAULT_SPEEDS, out: str | Path = "runs/envelope", *, insect: str = "monarch",
          climb_angle: float = 0.0, abdomen: Sequence[bool] = (True, False),
          settings: OptimizerSettings | None = None, warm_start: bool = True, progress: bool = True,
          log: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Optimise and check every speed of ``speeds`` (m/s) for each ``abdomen`` setting.

    Returns (and writes to ``out/envelope.json``) ``{"rows": [...], "settings": ...,
    "cpu_s": ..., "wall_s": ...}``, one row per (speed, abdomen) with the optimizer's
    status, the best J and residuals and :func:`analyse`'s measures. Cases already
    finished in ``out`` are read back, not redone; a half-finished case resumes."""
    from flapgym.model.gait import Gait, load_gait

    speeds = _speeds(speeds)
    flight_velocity(0.0, climb_angle)
    settings = settings or ENVELOPE_SETTINGS
    outdir = prepare_out(out)
    (outdir / "gaits").mkdir(exist_ok=True)
    say = log or ((lambda m: print(m, file=sys.stderr, flush=True)) if progress else (lambda m: None))
    t0, c0 = time.time(), time.process_time()
    rows: list[dict[str, Any]] = []
    summary_path = outdir / "envelope.json"
    old_rows = {}
    if summary_path.exists():
        try:
            old_rows = {r["case"]: r for r in json.loads(summary_path.read_text()).get("rows", [])}
        except (ValueError, KeyError, TypeError):
            old_rows = {}
    n_cases = len(speeds) * len(abdomen)
    k = 0
    prev_of: dict[bool, Gait | None] = {bool(ab): None for ab in abdomen}
    for U in speeds:  # speed-major: an interrupted sweep has both abdomen settings of its speeds
        here: dict[bool, dict[str, Any]] = {}
        for ab in abdomen:
            k += 1
            case = case_name(insect, "cruise", ab, U, climb_angle)
            prev = prev_of[bool(ab)] if warm_start else None
            row = _solve_case(case, outdir / case, insect, ab, U, climb_angle, settings, None if prev is None else [prev],
                              progress, lambda m, _k=k: say(f"[{_k}/{n_cases}] {m}"))
            here[bool(ab)] = row
        und, fix = here.get(True), here.get(False)
        if (und is not None and fix is not None and fix.get("feasible")
                and (not und.get("feasible") or und["J"] > fix["J"])):
            # the fixed abdomen's optimum is a feasible point of the undulating problem (theta_Am = 0):
            # restart from it where the undulating search ended infeasible or above it
            fixed_gait = load_gait(outdir / fix["case"] / "best_gait.yaml")
            extra = [fixed_gait] + ([prev_of[True]] if warm_start and prev_of[True] is not None else [])
            case = und["case"]
            rep = _solve_case(case, outdir / f"{case}-from-fixed", insect, True, U, climb_angle, settings, extra,
                              progress, lambda m: say(f"[{k}/{n_cases}] restart from the fixed-abdomen optimum: {m}"))
            before = {"feasible": bool(und.get("feasible")), "J": und.get("J"),
                      "closest_residual": und.get("closest_residual")}
            if rep.get("feasible") and (not und.get("feasible") or rep["J"] < und["J"]):
                here[True] = dict(rep, run=f"{case}-from-fixed", first_search=before)
            else:
                here[True] = dict(und, restart_from_fixed={"feasible": bool(rep.get("feasible")), "J": rep.get("J")})
        for ab in abdomen:
            row = here[bool(ab)]
            rows.append(row)
            if row.get("feasible"):
                g = load_gait(outdir / row.get("run", row["case"]) / "best_gait.yaml")
                write_gait_yaml(outdir / "gaits" / f"{row['case']}.yaml", _named(g, row["case"], U, climb_angle), insect)
                prev_of[bool(ab)] = load_gait(outdir / "gaits" / f"{row['case']}.yaml")
        _write_summary(summary_path, rows, settings, insect, climb_angle, t0, c0, old_rows)
    return _write_summary(summary_path, rows, settings, insect, climb_angle, t0, c0, old_rows)


def _solve_case(case: str, d: Path, insect: str, ab: bool, U: float, climb: float, settings: OptimizerSettings,
                extra: list | None, progress: bool, say: Callable[[str], None]) -> dict[str, Any]:
    """One optimizer run in ``d`` (resumed if begun; read back if finished) and its checks."""
    from flapgym.baselines.optimizer import optimize

    done = d / "analysis.json"
    if done.exists():
        row = json.loads(done.read_text())
        say(f"{case}: done before (J = {row.get('J')})")
        return row
    say(f"{case}: optimising ...")
    resume = (d / "config.json").exists()
    if resume:  # the extra starts it began with
        extra = json.loads((d / "config.json").read_text()).get("extra_starts")
    c1, w1 = time.process_time(), time.time()
    res = optimize(insect, "cruise", ab, settings, out=d, resume=resume, progress=progress,
                   speed=U, climb_angle=climb, extra_starts=extra)
    row = {"case": case, "speed": U, "climb_angle": float(climb), "abdomen": bool(ab),
           "status": res.status, "message": res.message, "J_optimizer": res.J,
           "dx": res.dx, "dv": res.dv, "starts_done": res.starts_done, "extra_starts": 0 if not extra else len(extra),
           "warm_started": bool(extra),
           "optimizer_wall_s": time.time() - w1, "optimizer_parent_cpu_s": time.process_time() - c1}
    if res.gait is None:
        row.update(feasible=False, **_closest(res.history))
    else:
        row["feasible"] = True
        row.update(analyse(insect, res.gait, ab, U, climb))
    atomic_write(done, json.dumps(jsonable(row), indent=2))
    say(f"{case}: " + (f"J = {row['J']:.6g}, P = {row['mean_power'] * 1e3:.4g} mW, "
                       f"|dv| = {row['orbit_residual']:.1e} m/s on its orbit"
                       if row["feasible"] else f"no periodic gait ({row['message']})"))
    return row


def _named(gait, case: str, U: float, climb: float):
    from flapgym.model.gait import Gait

    d = gait.to_dict()
    d["name"] = case
    d["notes"] = (f"flapgym envelope: least-J periodic gait at U = {U:g} m/s, climb angle {climb:g} deg "
                  f"(x(T) - x(0) = U_vec T); " + str(d.get("notes", "")))
    return Gait.from_dict(d, source="envelope")


def _closest(history: list[dict[str, Any]]) -> dict[str, Any]:
    """Of an infeasible speed: the smallest periodicity residual any start reached, and why each stopped."""
    best = None
    for r in history:
        if r.get("dx") is None:
            continue
        res = max(max(map(abs, r["dx"])), max(map(abs, r["dv"])))
        if best is None or res < best[0]:
            best = (res, r)
    out: dict[str, Any] = {"reasons": sorted({str(r.get("reason")) for r in history})}
    if best is not None:
        out.update(closest_residual=best[0], closest_violations=best[1].get("violations", []),
                   closest_v0=best[1]["gait"]["v0"] if best[1].get("gait") else None)
    return out


def _write_summary(path: Path, rows, settings, insect, climb, t0, c0, old_rows) -> dict[str, Any]:
    prev_cpu = sum(float(r.get("_cpu_s", 0.0)) for r in old_rows.values() if r["case"] in {x["case"] for x in rows})
    d = {"insect": insect, "climb_angle": float(climb), "settings": settings.to_dict(),
         "periodic_dv": PERIODIC_DV, "rows": rows,
         "wall_s_this_run": time.time() - t0, "parent_cpu_s_this_run": time.process_time() - c0,
         "earlier_runs_cpu_s": prev_cpu}
    atomic_write(path, json.dumps(jsonable(d), indent=2))
    return d


def open_loop_check(env: Envelope, speeds: Sequence[float], abdomen: bool = True) -> list[dict[str, Any]]:
    """The two open-loop baselines at commanded ``speeds``: the nearest sweep gait (a lookup)
    and the interpolated gait (gain-scheduled open loop), each flown on its own periodic
    orbit (Floquet orbit finder, rel 1e-12). Per speed and baseline: the orbit's mean
    velocity ``(x(T) - x(0)) f`` (m/s, x and z), the speed error against the command, J."""
    from flapgym.sim.simulate import simulate
    from flapgym.stability.floquet import find_orbit

    out = []
    for U in _speeds(speeds):
        for how in ("nearest", "interpolate"):
            g = env.gait_at(U, abdomen, how)
            o = find_orbit(env.insect, g, abdomen=abdomen)
            w = simulate(env.insect, g, abdomen=abdomen, v0=o.v0)
            vm = np.asarray(o.x_drift) * g.f
            out.append({"speed": U, "how": how, "abdomen": bool(abdomen), "orbit_residual": float(o.residual),
                        "converged": bool(o.converged), "mean_velocity": vm.tolist(),
                        "speed_error": float(vm[0] - U), "climb_rate": float(-vm[2]), "J": float(w.J),
                        "mean_power": float(w.mean_power)})
    return out


def _finite(x) -> bool:
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)
