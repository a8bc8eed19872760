"""Floquet analysis of a free-thorax wingbeat in the 12 tangent coordinates (issue 28, item 3).

The free thorax's state lives on R^3 x SO(3) x R^3 x R^3; shooting and Floquet see it through
the 12 tangent coordinates of :mod:`flapgym.sim.free` (position dx 3, attitude dR 3 in the Lie
algebra, thorax frame, velocity dv 3, angular velocity dW 3): ``retract(y, d)`` moves a state,
``difference(y0, y1)`` measures the step. The wingbeat map's linearisation about the flight
from ``y0`` (periodic or not) is

    M[:, j] = d/dh difference(y_T, flow(retract(y0, h e_j)))  at h = 0,

a map from the tangent space at y0 to the one at y_T (the same space when the orbit is periodic).

How it is built (plainly: not by variational equations). :func:`free_monodromy` takes central
differences of the flow (the one integrator, every lift switch located, at rel 1e-12) over
``segments`` pieces of the wingbeat and multiplies the pieces' Jacobians, each about the
nominal state at the piece's start (the chain rule on the group through retract/difference):
the short pieces keep the perturbed flights close to the nominal one while a tumbling body's
perturbations grow by orders of magnitude over a wingbeat. The check (tests) compares it with
whole-wingbeat central differences (``segments=1``) at 1e-4: a real check of the chain rule
on the group (a wrong chart or transport at the junctions, e.g. left for right perturbations,
breaks it by O(1)), and of the integrator's smoothness of the flow across the lift switches.
No saltation is added by hand: finite differences of the located-switch flow contain it.

Modes are named from the eigenvectors of the 9x9 block of (dR, dv, dW) (the three position
multipliers are exactly 1: free flight is translation invariant): scaled by wing length l and
flapping frequency f (v / (l f), W / f, dR in rad), each eigenvector is labelled by the group
holding most of its norm: longitudinal ``surge`` (v1), ``heave`` (v3), ``pitch`` (dR2, W2);
lateral ``sideslip`` (v2), ``roll`` (dR1, W1), ``yaw`` (dR3, W3).

With the passive abdomen (``abdomen="passive"``: its relative pitch under the spring-damper,
``model="free-passive"``) the state has theta_A, theta_A' appended and the tangent coordinates
are 14 (dtheta_A, dtheta_A' after the thorax's 12; theta_A' scaled by 1/f): everything here
takes its sizes from the state, and an eigenvector whose largest share is the abdomen's is
labelled ``abdomen``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.physics import layout as L
from flapgym.sim.free import TANGENT_SIZE, difference, initial_free_state, retract, tangent_size
from flapgym.sim.simulate import STATUS_MESSAGES, ModelOptions, Simulator, fitted_spring, resolve, with_spring

__all__ = ["FD_RTOL", "FD_STEP", "MODE_GROUPS", "ABDOMEN_GROUP", "FreeFloquetResult", "free_monodromy", "label_modes", "free_floquet",
           "published_free_floquet", "floquet_table",
           "LONGITUDINAL_TANGENT", "ORBIT_CASES", "free_orbit", "published_free_orbits", "orbit_table"]

FD_RTOL = 1e-12
FD_STEP = 1e-5
#: mode name -> tangent indices (dx 0:3, dR 3:6, dv 6:9, dW 9:12), positions left out
MODE_GROUPS: dict[str, tuple[int, ...]] = {
    "surge": (6,), "heave": (8,), "pitch": (4, 10), "sideslip": (7,), "roll": (3, 9), "yaw": (5, 11)}
#: the passive abdomen's tangent indices (dtheta_A, dtheta_A'), with 14 coordinates
ABDOMEN_GROUP: tuple[int, ...] = (12, 13)
LONGITUDINAL = ("surge", "heave", "pitch")


@dataclass(frozen=True, eq=False)
class FreeFloquetResult:
    """Floquet analysis of one free-thorax wingbeat [t0, t0 + T] in the 12 tangent coordinates
    (n = 14 with the passive abdomen, ``abdomen == "passive"``; its ``spring`` (k, c, tau_0)).

    ``monodromy`` (n, n); ``multipliers`` (n - 3,) complex of the (dR, dv, dW[, dtheta_A, dtheta_A'])
    block by decreasing modulus (the three position multipliers are exactly 1 and left out), their
    ``exponents`` ln(rho)/T (1/s), ``eigenvectors`` (n, n - 3) (unit, scaled coordinates, position
    rows zero), ``labels`` (:data:`MODE_GROUPS` names, ``abdomen``), ``shares`` the share of the
    named group in the scaled eigenvector's norm squared; ``stable`` all |rho| < 1 but the
    neutral yaw about gravity of a periodic orbit; ``periodicity_residual`` |difference(y0, y_T)|
    over the non-position coordinates (0 for a periodic orbit: the map's linearisation is then a
    monodromy in the strict sense). ``body``, ``body_rate_frame``, ``thorax_row``, ``method``
    state what was computed; ``y0``/``y_T`` (21,) the free states.
    """

    T: float
    t0: float
    monodromy: np.ndarray
    multipliers: np.ndarray
    exponents: np.ndarray
    eigenvectors: np.ndarray
    labels: tuple[str, ...]
    shares: np.ndarray
    periodicity_residual: float
    y0: np.ndarray
    y_T: np.ndarray
    status: int
    message: str
    nfev: int
    body_rate_frame: str
    thorax_row: str
    method: str
    body: str = "free"
    abdomen: str = "undulating"
    spring: tuple[float, float, float] | None = None

    @property
    def stable(self) -> bool:
        return bool(np.all(np.abs(self.multipliers) < 1.0))

    def to_dict(self) -> dict[str, Any]:
        return {
            "body": self.body, "abdomen": self.abdomen,
            "spring": None if self.spring is None else dict(zip(("k", "c", "tau_0"), self.spring)),
            "body_rate_frame": self.body_rate_frame, "thorax_row": self.thorax_row,
            "method": self.method, "T": self.T, "t0": self.t0, "status": self.status, "message": self.message,
            "nfev": self.nfev, "periodicity_residual": self.periodicity_residual,
            "multipliers": [[float(z.real), float(z.imag)] for z in self.multipliers],
            "moduli": [float(abs(z)) for z in self.multipliers],
            "exponents": [float(z.real) for z in self.exponents],
            "labels": list(self.labels), "shares": [float(s) for s in self.shares],
            "stable": self.stable, "monodromy": self.monodromy.tolist(),
        }


def _model(y: np.ndarray) -> str:
    """The simulator model that flies free state ``y``: 21 numbers the free thorax, 23 with the passive abdomen."""
    return "free" if tangent_size(y) == TANGENT_SIZE else "free-passive"


def free_monodromy(sim: Simulator, kin: np.ndarray, y0: np.ndarray, t0: float = 0.0, *, segments: int = 4,
                   step: float = FD_STEP) -> tuple[np.ndarray, np.ndarray, int, int]:
    """(M (n, n), y_T, status, nfev): the wingbeat map's linearisation from (t0, y0) in the n
    tangent coordinates (12 for a 21-number state; 14 for the passive abdomen's 23, ``kin``
    carrying its spring-damper), by central differences over ``segments`` equal pieces of the
    wingbeat (module docstring) with ``sim``'s options (use rel 1e-12: :data:`FD_RTOL`)."""
    if not (isinstance(segments, (int, np.integer)) and 1 <= segments <= 64):
        raise FlapgymValueError(f"segments must be an integer in [1, 64], got {segments!r}")
    T = 1.0 / float(kin[L.K_F])
    h = T / segments
    y = np.asarray(y0, dtype=float).copy()
    nt = tangent_size(y)
    model = _model(y)
    M = np.eye(nt)
    nfev = 0
    worst = 0
    for k in range(segments):
        ta = t0 + k * h
        st, yb, _, n = sim.flow(kin, y, ta, h, model=model)
        nfev += n
        worst = max(worst, st)
        D = np.empty((nt, nt))
        for j in range(nt):
            e = np.zeros(nt)
            e[j] = step
            sp, yp, _, n1 = sim.flow(kin, retract(y, e), ta, h, model=model)
            sm, ym, _, n2 = sim.flow(kin, retract(y, -e), ta, h, model=model)
            nfev += n1 + n2
            worst = max(worst, sp, sm)
            D[:, j] = (difference(yb, yp) - difference(yb, ym)) / (2.0 * step)
        M = D @ M
        y = retract(yb, np.zeros(nt))  # folded onto the group
    return M, y, int(worst), nfev


def _scales(l: float, f: float, n: int = TANGENT_SIZE) -> np.ndarray:
    s = np.r_[np.full(3, 1.0 / l), np.ones(3), np.full(3, 1.0 / (l * f)), np.full(3, 1.0 / f)]
    return s if n == TANGENT_SIZE else np.r_[s, 1.0, 1.0 / f]  # theta_A (rad), theta_A' (rad/s)


def label_modes(M: np.ndarray, l: float, f: float) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray]:
    """(multipliers (n - 3,), eigenvectors (n, n - 3) in scaled coordinates, labels, shares) of the
    (dR, dv, dW[, dtheta_A, dtheta_A']) block of a free monodromy ``M`` (n, n), n = 12 or 14 (the
    passive abdomen); wing length ``l`` (m), frequency ``f`` (Hz)."""
    n = M.shape[0]
    s = _scales(l, f, n)
    Ms = (s[:, None] * M) / s[None, :]
    A = Ms[3:, 3:]
    w, Q = np.linalg.eig(A)
    order = np.argsort(-np.abs(w), kind="stable")
    w, Q = w[order], Q[:, order]
    vec = np.zeros((n, n - 3), dtype=complex)
    vec[3:] = Q / np.linalg.norm(Q, axis=0)
    groups = dict(MODE_GROUPS, abdomen=ABDOMEN_GROUP) if n > TANGENT_SIZE else MODE_GROUPS
    labels, shares = [], []
    for i in range(n - 3):
        e = np.abs(vec[:, i]) ** 2
        sh = {name: float(sum(e[j] for j in idx)) for name, idx in groups.items()}
        name = max(sh, key=sh.get)
        labels.append(name)
        shares.append(sh[name] / max(float(e.sum()), 1e-300))
    return w.astype(complex), vec, tuple(labels), np.asarray(shares)


def _abdomen_setup(insect: Any, gait: Any, abdomen: bool | str, spring: Any) -> tuple[Any, Any, np.ndarray, str, Any]:
    """(insect, kinematics, kin, abdomen name, spring) of a free flight: ``abdomen`` True
    (``"undulating"``, the gait's law), False (``"fixed"``) or ``"passive"`` (the spring-damper
    ``spring`` = (k, c, tau_0) in ``kin``; default the paper's fit of the gait)."""
    ins, k = resolve(insect, gait)
    name = abdomen if isinstance(abdomen, str) else ("undulating" if abdomen else "fixed")
    if name not in ("undulating", "fixed", "passive"):
        raise FlapgymValueError(f"abdomen must be True, False, 'undulating', 'fixed' or 'passive', got {abdomen!r}")
    if name != "passive" and spring is not None:
        raise FlapgymValueError("spring sets the passive abdomen: it needs abdomen='passive'")
    if name == "fixed":
        k = k.without_abdomen()
    kin = k.kin()
    if name == "passive":
        kin = with_spring(kin, fitted_spring(gait if isinstance(gait, str) else k) if spring is None else spring)
        spring = tuple(float(kin[i]) for i in (L.K_SPRING_K, L.K_SPRING_C, L.K_SPRING_T0))
    return ins, k, kin, name, spring


def free_floquet(insect: Any = None, gait: Any = "monarch-hover", *, abdomen: bool | str = True,
                 options: ModelOptions = ModelOptions(), v0: Sequence[float] | None = None, R0: Any = None,
                 omega0: Sequence[float] | None = None, segments: int = 4, step: float = FD_STEP,
                 rtol: float = FD_RTOL, spring: Any = None,
                 abdomen0: Sequence[float] | None = None) -> FreeFloquetResult:
    """Floquet analysis of the first free-thorax wingbeat of ``gait`` from its v0 (or ``v0``) and
    its thorax law at t = 0 (or ``R0``, ``omega0``): :func:`free_monodromy` at ``rtol``, modes
    by :func:`label_modes`. The options' eq 14 frame and thorax row are used and stated.
    ``abdomen="passive"``: the abdomen's pitch free under ``spring`` (default the paper's fit),
    from ``abdomen0`` = (theta_A, theta_A') or the gait's abdomen law at t = 0; 14 coordinates."""
    ins, k, kin, ab, spring = _abdomen_setup(insect, gait, abdomen, spring)
    v = np.asarray(k.v0 if v0 is None else v0, dtype=float)
    y0 = initial_free_state(kin, (0.0, 0.0, 0.0), v, R0, omega0, passive=ab == "passive", abdomen0=abdomen0)
    opts = dataclasses.replace(options, body="free", rtol=rtol)
    sim = Simulator(ins, opts)
    M, yT, status, nfev = free_monodromy(sim, kin, y0, 0.0, segments=segments, step=step)
    T = 1.0 / float(kin[L.K_F])
    w, vec, labels, shares = label_modes(M, ins.l, 1.0 / T)
    with np.errstate(divide="ignore"):
        mu = np.log(w.astype(complex)) / T
    res = float(np.linalg.norm(difference(y0, yT)[3:]))
    return FreeFloquetResult(T=T, t0=0.0, monodromy=M, multipliers=w, exponents=mu, eigenvectors=vec, labels=labels,
                             shares=shares, periodicity_residual=res, y0=y0, y_T=yT, status=status,
                             message=STATUS_MESSAGES[status], nfev=nfev, body_rate_frame=opts.body_rate_frame,
                             thorax_row=opts.thorax_row, abdomen=ab, spring=spring,
                             method=f"central differences of the flow in tangent coordinates, {segments} segments, "
                                    f"step {step:g}, rtol {rtol:g}")


def published_free_floquet(cases: Sequence[tuple[str, bool]] | None = None) -> list[dict[str, Any]]:
    """:func:`free_floquet` of the published monarch cases (first free wingbeat), JSON-ready."""
    from flapgym.stability.free_flight import PUBLISHED_CASES

    out = []
    for g, ab in (cases or PUBLISHED_CASES):
        r = free_floquet(None, g, abdomen=ab)
        d = r.to_dict()
        d.pop("monodromy")
        d.update(gait=g, abdomen="undulating" if ab else "fixed")
        out.append(d)
    return out


def floquet_table(rows: Sequence[dict[str, Any]]) -> str:
    """Markdown table of :func:`published_free_floquet` rows: |rho| and label per mode."""
    out = ["| gait | abdomen | periodicity residual | largest multiplier moduli (label) | pitch-mode moduli | stable |",
           "|---|---|---|---|---|---|"]
    for r in rows:
        mods = ", ".join(f"{m:.3g} ({lab})" for m, lab in zip(r["moduli"][:4], r["labels"][:4]))
        pm = ", ".join(f"{m:.3g}" for m, lab in zip(r["moduli"], r["labels"]) if lab == "pitch") or "none"
        out.append(f"| {r['gait']} | {r['abdomen']} | {r['periodicity_residual']:.3g} | {mods} | {pm} | "
                   f"{'yes' if r['stable'] else 'no'} |")
    return "\n".join(out)


#: tangent indices of the symmetric (longitudinal) shooting unknowns: pitch dR2, v1, v3, W2
LONGITUDINAL_TANGENT = (4, 6, 8, 10)


def free_orbit(insect: Any = None, gait: Any = "monarch-hover", *, abdomen: bool | str = True,
               options: ModelOptions = ModelOptions(), rtol: float = 1e-10, tol: float = 1e-10,
               max_iter: int = 40, spring: Any = None, y0: Any = None) -> dict[str, Any]:
    """A periodic free-thorax orbit of ``gait``'s wing and abdomen motion: Newton shooting on the
    initial pitch, v1, v3 and W2 (the longitudinal tangent coordinates; a symmetric gait keeps
    the lateral ones zero) from the gait's v0 and thorax law at t = 0, so that the wingbeat map
    returns attitude, velocity and angular velocity (not position: the orbit may drift).
    Jacobians by :func:`free_monodromy` (2 segments, step 1e-6), steps halved until the
    residual falls. Returns a JSON-ready dict: ``converged``, ``residual`` (norm of the
    longitudinal tangent residual), ``iterations``, ``pitch_0`` (rad), ``v0`` (m/s), ``omega0``
    (rad/s, thorax frame), ``R0`` (rows), ``drift_per_wingbeat`` (m, x(T) - x(0)), the options used.
    ``abdomen="passive"`` (the spring-damper ``spring``, default the paper's fit): the abdomen's
    (theta_A, theta_A') are shooting unknowns too, periodic with the rest, and returned as
    ``abdomen0``. ``y0`` (a free state of the model's size) replaces the start."""
    ins, k, kin, ab, spring = _abdomen_setup(insect, gait, abdomen, spring)
    passive = ab == "passive"
    opts = dataclasses.replace(options, body="free", rtol=rtol)
    sim = Simulator(ins, opts)
    T = 1.0 / float(kin[L.K_F])
    lon = list(LONGITUDINAL_TANGENT) + (list(ABDOMEN_GROUP) if passive else [])
    y = initial_free_state(kin, (0.0, 0.0, 0.0), k.v0, passive=passive) if y0 is None else np.asarray(y0, dtype=float)
    nt = tangent_size(y)
    if (nt > TANGENT_SIZE) != passive:
        raise FlapgymValueError(f"y0 must have {23 if passive else 21} numbers for abdomen={ab!r}, got {y.shape[-1]}")
    model = _model(y)

    def resid(yy):
        st, yT, _, _ = sim.flow(kin, yy, 0.0, T, model=model)
        return difference(yy, yT)[lon], yT, st

    r, yT, st = resid(y)
    it = 0
    while it < max_iter and np.linalg.norm(r) > tol and st == 0:
        M, _, st, _ = free_monodromy(sim, kin, y, 0.0, segments=2, step=1e-6)
        d = np.linalg.solve(M[np.ix_(lon, lon)] - np.eye(len(lon)), -r)
        s = 1.0
        while True:
            e = np.zeros(nt)
            e[lon] = s * d
            yn = retract(y, e)
            rn, yTn, stn = resid(yn)
            if (stn == 0 and np.linalg.norm(rn) < np.linalg.norm(r)) or s < 1e-3:
                break
            s *= 0.5
        y, r, yT, st = yn, rn, yTn, stn
        it += 1
    R0 = y[6:15].reshape(3, 3)
    _, _, ye, _ = sim.flow(kin, y, 0.0, T, model=model, t_eval=np.linspace(0.0, T, 201))
    p = np.unwrap(np.arctan2(-ye[:, 12], ye[:, 6]))  # R_31, R_11 of the row-major R at 6:15
    extra: dict[str, Any] = {}
    if passive:
        extra = {"spring": dict(zip(("k", "c", "tau_0"), spring)), "abdomen0": y[21:23].tolist(),
                 "theta_A_mean": float(np.mean(ye[:-1, 21])), "theta_A_amplitude": float(0.5 * np.ptp(ye[:, 21]))}
    return {"gait": gait if isinstance(gait, str) else "gait", "abdomen": ab, **extra,
            "body": "free", "body_rate_frame": opts.body_rate_frame, "thorax_row": opts.thorax_row,
            "converged": bool(np.linalg.norm(r) <= tol and st == 0), "residual": float(np.linalg.norm(r)),
            "iterations": it, "status": int(st), "pitch_0": float(math.atan2(-R0[2, 0], R0[0, 0])),
            "R0": R0.tolist(), "v0": y[3:6].tolist(), "omega0": y[15:18].tolist(),
            "drift_per_wingbeat": (yT[0:3] - y[0:3]).tolist(), "T": T,
            "pitch_mean": float(np.mean(p[:-1])), "pitch_amplitude": float(0.5 * (p.max() - p.min())),
            "turns_per_wingbeat": int(round((p[-1] - p[0]) / (2.0 * math.pi)))}


#: (gait, abdomen undulating, thorax row) of :func:`published_free_orbits`: the four published
#: cases with the paper's thorax row, and the hover motions with the virtual-work row
ORBIT_CASES: tuple[tuple[str, bool, str], ...] = (
    ("monarch-hover", True, "paper"), ("monarch-hover", False, "paper"), ("monarch-climb", True, "paper"),
    ("monarch-climb", False, "paper"), ("monarch-hover", True, "virtual-work"), ("monarch-hover", False, "virtual-work"))


def published_free_orbits(cases: Sequence[tuple[str, bool, str]] = ORBIT_CASES) -> list[dict[str, Any]]:
    """:func:`free_orbit` of each (gait, abdomen, thorax row), with :func:`free_floquet` on the orbit
    found (rel 1e-12, 4 segments): ``floquet`` (JSON-ready, without the monodromy) when converged."""
    out = []
    for g, ab, row in cases:
        opts = ModelOptions(thorax_row=row)
        o = free_orbit(None, g, abdomen=ab, options=opts)
        if o["converged"]:
            f = free_floquet(None, g, abdomen=ab, v0=o["v0"], R0=o["R0"], omega0=o["omega0"], options=opts).to_dict()
            f.pop("monodromy")
            o["floquet"] = f
        out.append(o)
    return out


def orbit_table(rows: Sequence[dict[str, Any]]) -> str:
    """Markdown table of :func:`published_free_orbits` rows."""
    out = ["| gait's wing motion | abdomen | thorax row | converged (residual) | pitch at t = 0 (deg) "
           "| pitch oscillation, mean +- amplitude (deg) | v0 (m/s) | drift per wingbeat (mm) "
           "| multiplier moduli (label) | stable |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        f = r.get("floquet")
        mods = "n/a" if f is None else ", ".join(f"{m:.3g} ({lab})" for m, lab in zip(f["moduli"], f["labels"]))
        st = "n/a" if f is None else ("yes" if f["stable"] else "no")
        v = ", ".join(f"{x:+.4f}" for x in r["v0"])
        dr = ", ".join(f"{1e3 * x:+.2f}" for x in r["drift_per_wingbeat"])
        out.append(f"| {r['gait']} | {r['abdomen']} | {r['thorax_row']} | {'yes' if r['converged'] else 'no'} ({r['residual']:.1e}) | "
                   f"{math.degrees(r['pitch_0']):.2f} | "
                   + (f"tumbling, {r['turns_per_wingbeat']:+d} turn per wingbeat" if r.get("turns_per_wingbeat") else
                      f"{math.degrees(r['pitch_mean']):.1f} +- {math.degrees(r['pitch_amplitude']):.1f}")
                   + f" | ({v}) | ({dr}) | {mods} | {st} |")
    return "\n".join(out)
