"""Is the abdomen passive? Fly the paper's gaits with the abdomen pitch free.

The paper fits a torsional spring-damper to the torque that the prescribed undulation
needs (section 3.2) and concludes the undulation "can potentially" be passive. Here the
abdomen pitch theta_A is a degree of freedom driven only by that spring-damper and by
its inertial coupling with body and wings (``flapgym.physics.passive``; the simulator's
``model="passive"``, the same integrator and objective as every other simulation).

- :func:`simulate_passive`: N wingbeats from given (or the prescribed undulation's)
  initial theta_A, theta_A'.
- :func:`passive_orbit`: the periodic orbit of (xdot, theta_A, theta_A') by Newton
  shooting, and its monodromy (central differences through the integrator at rel 1e-11):
  three translation multipliers (exactly 1) and the velocity-and-abdomen block.
- :func:`passive_study`: the paper's question for hover or climb: the settled passive
  motion (amplitude, mean, phase) against the prescribed undulation, J and power against
  the prescribed and fixed-abdomen flights, and the multipliers.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from flapgym import paper
from flapgym.errors import FlapgymValueError
from flapgym.physics import layout as L
from flapgym.physics.kinematics import abdomen_angle, angles_of
from flapgym.sim.simulate import REFERENCE_SAMPLES, STATUS_MESSAGES, ModelOptions, Simulator, resolve, with_spring

__all__ = ["SpringDamperLaw", "PassiveFlight", "simulate_passive", "passive_orbit", "passive_study", "FITTED",
           "passive_report"]

#: The paper's spring-damper fits (section 3.2): k (N m/rad), c (N m s/rad), tau_0 (N m) (:data:`flapgym.paper.SPRING_DAMPER`).
FITTED = paper.SPRING_DAMPER


@dataclass(frozen=True)
class SpringDamperLaw:
    """tau_A2 = -k theta_A - c theta_A' + tau_0 (SI).

    A negative k or c (a joint that injects energy) is refused unless ``allow_negative=True``:
    the paper's climb fit has c < 0, so :meth:`paper` passes it.
    """

    k: float
    c: float
    tau_0: float
    allow_negative: bool = field(default=False, compare=False, repr=False)

    def __post_init__(self):
        for n in ("k", "c", "tau_0"):
            v = getattr(self, n)
            if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise FlapgymValueError(f"spring-damper {n} must be a finite number, got {v!r}")
        for n in ("k", "c"):
            if getattr(self, n) < 0 and not self.allow_negative:
                raise FlapgymValueError(
                    f"spring-damper {n} must be >= 0, got {getattr(self, n):g} (an energy-injecting joint); "
                    "pass allow_negative=True to fly it anyway")

    @classmethod
    def paper(cls, case: str) -> "SpringDamperLaw":
        """The paper's fit for ``"hover"`` or ``"climb"`` (the climb's damping is negative)."""
        if case not in FITTED:
            raise FlapgymValueError(f"case must be one of {sorted(FITTED)}, got {case!r}")
        return cls(*FITTED[case], allow_negative=True)


@dataclass(frozen=True, eq=False)
class PassiveFlight:
    """N wingbeats with the passive abdomen; arrays sampled ``n_samples`` per wingbeat."""

    t: np.ndarray
    y: np.ndarray  # (m, 8): x, xdot, theta_A, theta_A'
    outputs: np.ndarray | None
    J: float  # first wingbeat
    energy_integral: float
    torque_integral: float
    mean_power: float  # over all wingbeats
    mean_energy: float
    status: int
    message: str
    nfev: int
    periods: int
    law: SpringDamperLaw

    @property
    def theta_A(self) -> np.ndarray:
        return self.y[:, 6]

    @property
    def theta_A_dot(self) -> np.ndarray:
        return self.y[:, 7]

    def boundaries(self) -> np.ndarray:
        """States at the wingbeat boundaries, (periods + 1, 8)."""
        n = (len(self.t) - 1) // self.periods
        return self.y[::n]


def _kin_with_law(gait, law: SpringDamperLaw) -> np.ndarray:
    return with_spring(gait.kin(), law)


def prescribed_abdomen_start(gait) -> tuple[float, float]:
    """theta_A(0), theta_A'(0) of the gait's prescribed undulation (eq 8)."""
    a = angles_of(gait.kin(), 0.0)
    return float(a[12]), float(a[13])


def simulate_passive(insect: Any, gait: Any, law: SpringDamperLaw, *, periods: int = 10,
                     theta_A0: float | None = None, theta_A_dot0: float | None = None,
                     v0: Sequence[float] | None = None, n_samples: int = 201, outputs: bool = True,
                     options: ModelOptions = ModelOptions()) -> PassiveFlight:
    """Fly ``periods`` wingbeats of ``gait`` with the abdomen pitch free under ``law``.

    Initial theta_A, theta_A' default to the prescribed undulation's values at t = 0;
    v0 to the gait's. J, energy and torque integrals are those of the first wingbeat;
    the abdomen's joint power is the spring-damper's (tau_A2 theta_A').
    """
    ins_obj, g = resolve(insect, gait)
    if periods < 1:
        raise FlapgymValueError(f"wingbeats must be >= 1, got {periods}")
    kin = _kin_with_law(g, law)
    a0, a1 = prescribed_abdomen_start(g)
    y0 = np.r_[0.0, 0.0, 0.0, np.asarray(g.v0 if v0 is None else v0, float),
               a0 if theta_A0 is None else theta_A0, a1 if theta_A_dot0 is None else theta_A_dot0]
    r = Simulator(ins_obj, options).run(kin, y0, periods=int(periods), n_samples=int(n_samples),
                                        objective=bool(outputs), outputs=True, model="passive")
    st = int(r.status[0])
    return PassiveFlight(t=r.t[0], y=r.y[0], outputs=r.outputs[0] if outputs and st == 0 else None,
                         J=float(r.J[0]), energy_integral=float(r.energy_integral[0]),
                         torque_integral=float(r.torque_integral[0]), mean_power=float(r.mean_power[0]),
                         mean_energy=float(r.mean_energy[0]), status=st, message=STATUS_MESSAGES[st],
                         nfev=int(r.nfev[0]), periods=int(periods), law=law)


#: theta_A beyond this (rad) from the prescribed mean counts as a diverged (folded-over) abdomen
DIVERGED = math.pi / 2


def fly_until_diverged(insect: Any, g, law: SpringDamperLaw, periods: int, *, theta_A0=None, theta_A_dot0=None,
                       n_samples: int = 201, chunk: int = 5) -> tuple[PassiveFlight, int | None]:
    """:func:`simulate_passive` in chunks of ``chunk`` wingbeats, stopping at the first chunk in
    which theta_A leaves theta_A0 +- pi/2 (the abdomen folds over: diverged). Returns the
    flight (concatenated) and the wingbeat at which it diverged (None if it did not)."""
    a0, a1 = prescribed_abdomen_start(g)
    z = [*g.v0, a0 if theta_A0 is None else theta_A0, a1 if theta_A_dot0 is None else theta_A_dot0]
    parts, done, div = [], 0, None
    while done < periods:
        k = min(chunk, periods - done)
        f = simulate_passive(insect, g, law, periods=k, v0=z[:3], theta_A0=z[3], theta_A_dot0=z[4],
                             n_samples=n_samples, outputs=False)
        if f.status != 0 or np.max(np.abs(f.theta_A - g.theta_A0)) > DIVERGED:
            bad = np.nonzero(np.abs(f.theta_A - g.theta_A0) > DIVERGED)[0]
            div = done + (int(bad[0]) // (n_samples - 1) + 1 if bad.size else 1)
            parts.append(f)
            done += k
            break
        parts.append(f)
        done += k
        z = [*f.y[-1, 3:6], f.y[-1, 6], f.y[-1, 7]]
    # times: each chunk restarts at 0; shift by the wingbeats flown before it
    T = 1.0 / g.f
    ts, ys, off = [parts[0].t], [parts[0].y], parts[0].periods
    for p in parts[1:]:
        ts.append(p.t[1:] + off * T)
        ys.append(p.y[1:])
        off += p.periods
    f0 = parts[0]
    flight = dataclasses.replace(f0, t=np.concatenate(ts), y=np.concatenate(ys), periods=off)
    return flight, div


def _map(insect, g, law, z, options):
    """One wingbeat: z = (v1, v2, v3, theta_A, theta_A') -> the same at T (and dx)."""
    f = simulate_passive(insect, g, law, periods=1, v0=z[:3], theta_A0=z[3], theta_A_dot0=z[4], n_samples=3,
                         outputs=False, options=options)
    if f.status != 0:
        return None, None
    yT = f.y[-1]
    return np.r_[yT[3:6], yT[6], yT[7]], yT[:3] - f.y[0, :3]


def passive_orbit(insect: Any, gait: Any, law: SpringDamperLaw, z0: Sequence[float] | None = None, *,
                  tol: float = 1e-10, max_iter: int = 12, rtol: float = 1e-11) -> dict[str, Any]:
    """Periodic orbit of the passive flight and its Floquet multipliers.

    Newton shooting on z = (v1, v3, theta_A, theta_A') (v2 = 0 by symmetry) with a
    central-difference Jacobian, then the 8x8 monodromy by central differences (steps
    1e-5 m/s, 1e-5 rad, 1e-3 rad/s) at rel ``rtol``. Returns status/message rather than
    raising when the orbit does not converge or the flight diverges.
    """
    ins_obj, g = resolve(insect, gait)
    opts = ModelOptions().tight(rtol)
    if z0 is None:
        a0, a1 = prescribed_abdomen_start(g)
        z0 = [*g.v0, a0, a1]
    z = np.asarray(z0, float).copy()
    idx = [0, 2, 3, 4]
    steps = np.array([1e-5, 1e-5, 1e-5, 1e-5, 1e-3])

    def monodromy(z):
        """5x5 derivative of the wingbeat map in (v1, v2, v3, theta_A, theta_A'), central differences."""
        M = np.empty((5, 5))
        for i in range(5):
            zp, zm = z.copy(), z.copy()
            zp[i] += steps[i]
            zm[i] -= steps[i]
            fp, _ = _map(ins_obj, g, law, zp, opts)
            fm, _ = _map(ins_obj, g, law, zm, opts)
            if fp is None or fm is None:
                return None
            M[:, i] = (fp - fm) / (2 * steps[i])
        return M

    hist = []
    status, msg = 1, "did not converge"
    for it in range(max_iter):
        zT, _ = _map(ins_obj, g, law, z, opts)
        if zT is None:
            return {"status": -2, "message": "the passive flight diverged during Newton shooting", "iterations": it}
        r = (zT - z)[idx]
        hist.append(float(np.max(np.abs(r))))
        if hist[-1] < tol:
            status, msg = 0, f"converged in {it} iterations"
            break
        M = monodromy(z)
        if M is None:
            return {"status": -2, "message": "the passive flight diverged while differencing", "iterations": it}
        z[idx] += np.linalg.solve(M[np.ix_(idx, idx)] - np.eye(4), -r)
    # monodromy of the velocity-and-abdomen block (5x5: v1, v2, v3, theta_A, theta_A')
    M = monodromy(z)
    if M is None:
        return {"status": -2, "message": "the passive flight diverged while differencing", "z": z.tolist()}
    w = np.linalg.eigvals(M)
    w = w[np.argsort(-np.abs(w))]
    T = 1.0 / g.f
    _, dx = _map(ins_obj, g, law, z, opts)
    rho = np.abs(w)
    return {
        "status": status, "message": msg, "iterations": len(hist) - 1, "residual_history": hist,
        "z": z.tolist(), "v0": z[:3].tolist(), "theta_A0": float(z[3]), "theta_A_dot0": float(z[4]),
        "dx_per_wingbeat": dx.tolist() if dx is not None else None,
        "translation_multipliers": [[1.0, 0.0]] * 3,
        "velocity_abdomen_multipliers": [[float(x.real), float(x.imag)] for x in w],
        "moduli": rho.tolist(), "exponents": (np.log(rho) / T).tolist(),
        "stable": bool(np.all(rho < 1.0)), "spectral_radius": float(rho.max()),
    }


def _first_harmonic(t: np.ndarray, y: np.ndarray, f: float) -> tuple[float, float, float]:
    """(amplitude, mean, phase) with y ~ mean + amplitude cos(2 pi f t + phase), least squares."""
    w = 2 * np.pi * f
    A = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)])
    c, *_ = np.linalg.lstsq(A, y, rcond=None)
    amp = float(np.hypot(c[1], c[2]))
    phase = float(np.arctan2(-c[2], c[1]))
    return amp, float(c[0]), phase


def passive_study(case: str = "hover", law: SpringDamperLaw | None = None, *, wingbeats: int = 30,
                  perturbations: Sequence[tuple[float, float]] = ((0.05, 0.0), (-0.05, 1.0))) -> dict[str, Any]:
    """The paper's question for ``case`` (hover or climb), answered by simulation."""
    import flapgym

    if case not in FITTED:
        raise FlapgymValueError(f"case must be 'hover' or 'climb', got {case!r}")
    law = law or SpringDamperLaw.paper(case)
    name = f"monarch-{case}"
    g = flapgym.load_gait(name)
    fl, div = fly_until_diverged("monarch", g, law, wingbeats, n_samples=201)
    res: dict[str, Any] = {"case": case, "gait": name, "law": {"k": law.k, "c": law.c, "tau_0": law.tau_0}, "wingbeats": fl.periods,
                           "status": fl.status, "message": fl.message, "diverged_at_wingbeat": div}
    res["c_sign"] = "negative (the damper injects energy)" if law.c < 0 else "positive (the damper dissipates)"
    b = fl.boundaries()
    res["boundary_theta_A_deg"] = np.degrees(b[:, 6]).tolist()
    res["boundary_v"] = b[:, 3:6].tolist()
    if div is not None or fl.status != 0:
        res["settled"] = False
        res["max_abs_theta_A_deg"] = float(np.degrees(np.max(np.abs(fl.theta_A))))
        orbit = passive_orbit("monarch", g, law, max_iter=8)
        res["orbit"] = orbit
        res["verdict"] = (f"the passive abdomen does not settle: theta_A leaves theta_A0 +- 90 deg within "
                          f"{div} wingbeats (the abdomen folds over)")
        return res
    drift = np.abs(np.diff(b[:, [3, 5, 6, 7]], axis=0)).max(axis=1)
    res["boundary_change_per_wingbeat"] = drift.tolist()
    n = (len(fl.t) - 1) // wingbeats
    tl, yl = fl.t[-n - 1:] - fl.t[-n - 1], fl.theta_A[-n - 1:]
    amp, mean, phase = _first_harmonic(tl, yl, g.f)
    res["passive_theta_A"] = {"amplitude_deg": math.degrees(amp), "mean_deg": math.degrees(mean),
                              "phase_rad": phase, "peak_to_peak_deg": math.degrees(float(np.ptp(yl)))}
    res["prescribed_theta_A"] = {"amplitude_deg": math.degrees(g.theta_Am), "mean_deg": math.degrees(g.theta_A0),
                                 "phase_rad": g.theta_Aa, "phase_wrapped_rad": float(np.angle(np.exp(1j * g.theta_Aa)))}
    dphi = float(np.angle(np.exp(1j * (phase - g.theta_Aa))))
    res["phase_difference_rad"] = dphi
    # energy and power of the settled passive wingbeat vs prescribed and fixed
    orbit = passive_orbit("monarch", g, law, z0=[*b[-1, 3:6], b[-1, 6], b[-1, 7]])
    res["orbit"] = orbit
    if orbit["status"] == 0:
        z = orbit["z"]
        one = simulate_passive("monarch", g, law, periods=3, v0=z[:3], theta_A0=z[3], theta_A_dot0=z[4],
                               n_samples=REFERENCE_SAMPLES)
        pres = flapgym.simulate(None, name, periods=3)
        fixed = flapgym.simulate(None, f"{name}-fixed-abdomen", periods=3, abdomen=False)
        res["comparison"] = {
            "passive": {"J": one.J, "mean_power": one.mean_power, "mean_energy": one.mean_energy,
                        "dx_per_wingbeat": orbit["dx_per_wingbeat"]},
            "prescribed_undulation": {"J": pres.J, "mean_power": pres.mean_power, "mean_energy": pres.mean_energy,
                                      "dx_per_wingbeat": pres.dx.tolist()},
            "fixed_abdomen": {"J": fixed.J, "mean_power": fixed.mean_power, "mean_energy": fixed.mean_energy,
                              "dx_per_wingbeat": fixed.dx.tolist()},
        }
        sd = one.outputs[:, L.O_PA]
        res["abdomen_joint_work_per_wingbeat"] = float(np.trapezoid(sd[: REFERENCE_SAMPLES], one.t[: REFERENCE_SAMPLES]))
    # perturbed starts
    pert = []
    for dth, dthd in perturbations:
        a0, a1 = prescribed_abdomen_start(g)
        f2, d2 = fly_until_diverged("monarch", g, law, wingbeats, theta_A0=a0 + dth, theta_A_dot0=a1 + dthd,
                                    n_samples=21)
        if f2.status != 0 or d2 is not None:
            pert.append({"d_theta_A": dth, "d_theta_A_dot": dthd, "status": f2.status, "message": f2.message})
            continue
        bb = f2.boundaries()
        pert.append({"d_theta_A": dth, "d_theta_A_dot": dthd, "status": 0,
                     "final_boundary_difference": float(np.max(np.abs(bb[-1, [3, 5, 6, 7]] - b[-1, [3, 5, 6, 7]])))})
    res["perturbed_starts"] = pert
    res["settled"] = bool(orbit["status"] == 0 and orbit["stable"] and all(
        p.get("status") == 0 and p["final_boundary_difference"] < 1e-3 for p in pert))
    return res


def passive_report(out: Path) -> dict[str, Any]:
    """The report section "Is the abdomen passive?" (used by ``flapgym reproduce``)."""
    from flapgym.plotting import legend_above, plot_passive, require_matplotlib, save_figure

    import flapgym

    plt = require_matplotlib()
    data, figs, rows = {}, [], []
    for case in ("hover", "climb"):
        s = passive_study(case)
        data[case] = s
        g = flapgym.load_gait(f"monarch-{case}")
        law = SpringDamperLaw.paper(case)
        fl, _ = fly_until_diverged("monarch", g, law, s["wingbeats"], n_samples=201)
        n = 200
        fig, axs = plt.subplots(1, 2, figsize=(11, 3.4))
        pa = abdomen_angle(g.kin(), fl.t)[0]
        k = plot_passive(axs[0], fl.t, np.degrees(fl.theta_A), np.degrees(pa))
        axs[0].set_xlabel("t (s)")
        axs[0].set_ylabel("theta_A (deg)")
        legend_above(axs[0])
        axs[0].grid(alpha=0.3)
        # the last wingbeat if the abdomen stays near the prescribed motion, else the first
        sl = slice(-n - 1, None) if k is None else slice(0, n + 1)
        tl = fl.t[sl] - fl.t[sl][0]
        plot_passive(axs[1], tl * g.f, np.degrees(fl.theta_A[sl]), np.degrees(pa[:n + 1]),
                     passive_label=f"passive, {'last' if k is None else 'first'} wingbeat", prescribed_label="prescribed")
        axs[1].set_xlabel("t / T")
        axs[1].set_ylabel("theta_A (deg)")
        legend_above(axs[1])
        axs[1].grid(alpha=0.3)
        fig.suptitle(f"{case}: abdomen pitch with the fitted spring-damper (k, c, tau_0 = {law.k:.4g}, {law.c:.4g}, {law.tau_0:.4g})")
        fn = f"passive_{case}.png"
        save_figure(fig, out / fn)
        figs.append(fn)
        rows.append((case, s, s.get("comparison"), s.get("passive_theta_A"), s["prescribed_theta_A"]
                     if "prescribed_theta_A" in s else None))
    md = ["## Is the abdomen passive?", "",
          "The paper fits a spring-damper to the torque the prescribed undulation needs and concludes the "
          "undulation could be passive. flapgym lets the abdomen pitch move freely under that fitted spring-damper "
          "(wings and body prescribed, same integrator; `flapgym passive`), starting from the prescribed undulation's "
          "theta_A(0), theta_A'(0).", "",
          "| case | settled? | passive amplitude / mean / phase | prescribed amplitude / mean / phase | passive orbit multipliers abs(rho) | stable |",
          "|---|---|---|---|---|---|"]
    for case, s, c, pt, pr in rows:
        o = s["orbit"]
        mods = ", ".join(f"{m:.4g}" for m in o.get("moduli", [])) or "n/a"
        orbit_note = "" if o.get("status") == 0 else f" (orbit search: {o.get('message')})"
        if pt is None:
            md.append(f"| {case} | no: diverged at wingbeat {s['diverged_at_wingbeat']} | max abs(theta_A) "
                      f"{s['max_abs_theta_A_deg']:.0f} deg | amplitude {math.degrees(g_amp(case)):.2f} deg | {mods}{orbit_note} | "
                      f"{'yes' if o.get('stable') else 'no'} |")
            continue
        md.append(f"| {case} | {'yes' if s['settled'] else 'no'} | {pt['amplitude_deg']:.2f} deg / {pt['mean_deg']:.2f} deg / "
                  f"{pt['phase_rad']:.3f} rad | {pr['amplitude_deg']:.2f} deg / {pr['mean_deg']:.2f} deg / {pr['phase_wrapped_rad']:.3f} rad | "
                  f"{mods} | {'yes' if o.get('stable') else 'no'} |")
    md += ["", "| case | flight | J | mean power (W) | mean energy (J) | dx per wingbeat (m) |", "|---|---|---|---|---|---|"]
    for case, s, c, pt, pr in rows:
        if c is None:
            md.append(f"| {case} | passive | diverged | - | - | - |")
            continue
        for k in ("passive", "prescribed_undulation", "fixed_abdomen"):
            d = c[k]
            md.append(f"| {case} | {k.replace('_', ' ')} | {d['J']:.5g} | {d['mean_power']:.5g} | {d['mean_energy']:.5g} | "
                      f"{_vec(d['dx_per_wingbeat'])} |")
    md += ["", _verdict(data), "", *[f"![{f}]({f})" for f in figs], ""]
    return {"md": "\n".join(md), "data": data, "figures": figs}


def g_amp(case: str) -> float:
    import flapgym

    return flapgym.load_gait(f"monarch-{case}").theta_Am


def _vec(v):
    return "[" + ", ".join(f"{x:.2e}" for x in v) + "]" if v is not None else "n/a"


def _verdict(data: dict[str, Any]) -> str:
    out = []
    for case, s in data.items():
        if "passive_theta_A" not in s:
            o = s.get("orbit", {})
            line = f"**{case}**: {s.get('verdict', s.get('message'))}."
            if s["law"]["c"] < 0:
                line += (" The fitted damping is negative: the 'damper' feeds energy into the abdomen every wingbeat, "
                         "which only a muscle can supply, so the fitted law is not a passive element. Flown as a "
                         "free degree of freedom it destabilises the abdomen")
                if o.get("moduli"):
                    line += f" (largest multiplier of the nearest orbit the Newton search reached: {o['moduli'][0]:.3g})"
                line += "; the climb's undulation cannot be purely passive with this law."
            out.append(line)
            continue
        pt, pr = s["passive_theta_A"], s["prescribed_theta_A"]
        w = s.get("abdomen_joint_work_per_wingbeat")
        line = (f"**{case}**: the passive abdomen {'settles onto a periodic motion' if s['settled'] else 'does not settle'} "
                f"with amplitude {pt['amplitude_deg']:.2f} deg (prescribed {pr['amplitude_deg']:.2f}), mean "
                f"{pt['mean_deg']:.2f} deg (prescribed {pr['mean_deg']:.2f}), phase difference "
                f"{s['phase_difference_rad']:.2f} rad. The fitted damping is {s['c_sign']}")
        if w is not None:
            line += f"; the spring-damper does {w:.3g} J of work on the abdomen per wingbeat"
            if s["law"]["c"] < 0:
                line += (" (a negative damper must be supplied with power by the muscles: a 'purely passive' abdomen "
                         "would need c >= 0)")
        out.append(line + ".")
    return "\n\n".join(out)
