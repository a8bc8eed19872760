"""From marker trajectories to the model's kinematics (paper section 2.4).

Procedure (each step is a function below, batched over frames):

1. :func:`capture_to_ned`: translate so T1 starts at the origin, rotate about the vertical
   so the line from the first to the last T1 lies along x, flip y and z (NED).
2. :func:`body_attitude`: body position x = midpoint of T1 and T2 (also the wing root);
   first body axis along T1 - T2, second axis horizontal (no roll). theta_B is the pitch
   of R (positive nose up).
3. :func:`abdomen_attitude`: first axis from the midpoint of A1, A2 toward T2, second axis
   horizontal; Q_A = R^T R_A; theta_A the pitch of Q_A's first axis in the body frame.
4. :func:`wing_attitude`: least-squares plane through the wing root (exactly) and the
   wing's markers; its normal is the third wing axis, the root-to-tip marker vector
   projected on the plane the second (negated for the left wing, whose span runs along
   -e2, docs/model.md, Frames), the first is their cross product (chosen to point forward, e1 . b1 > 0).
   Q = R^T [e1 e2 e3].
5. :func:`stroke_plane`: the plane through the origin closest (least squares) to the
   wingtip directions Q_R e2 and Q_L e2 of all frames. Its normal is
   exp(beta ê2) exp(yaw ê3)^T e1: the elevation gives the stroke-plane angle beta, the
   azimuth the yaw offset that makes the two wings symmetric (paper: 7.77 deg), removed
   by left-multiplying both wing attitudes by exp(yaw ê3).
6. :func:`wing_euler`: phi, theta, psi of paper eqs 2-3 for each wing; the kinematics is
   the right/left average.
7. :func:`estimate_frequency` (flapping frequency from phi) and :func:`fit_fourier`:
   5 harmonics for phi and theta, 1 at 2f for psi, 1 for theta_B and theta_A.

Frequencies: by default (``frequency_mode="per-angle"``) each angle's series is fitted
at its own least-squares fundamental (near f, or 2f for psi), the way a curve-fitting
tool with a free frequency does, and the kinematics then runs every series at the
flapping frequency f of phi. This is what reproduces the paper's published coefficients
(theta and psi within 1-3%; a common frequency leaves theta's first harmonic 8% off).
``frequency_mode="common"`` fits every angle at f.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.experiment.kinematics import ANGLE_NAMES, ExperimentalKinematics, FourierSeries, PUBLISHED_V0
from flapgym.experiment.mocap import WING_MARKERS, MocapRecord, load_mocap

__all__ = [
    "Reconstruction",
    "reconstruct",
    "capture_to_ned",
    "no_roll_frame",
    "body_attitude",
    "abdomen_attitude",
    "wing_attitude",
    "stroke_plane",
    "wing_euler",
    "estimate_frequency",
    "fit_fourier",
    "DEFAULT_HARMONICS",
    "MIN_WINGBEATS",
]

#: name -> (number of harmonics, frequency multiple) of paper section 2.4.
DEFAULT_HARMONICS: dict[str, tuple[int, int]] = {
    "phi": (5, 1),
    "theta": (5, 1),
    "psi": (1, 2),
    "theta_B": (1, 1),
    "theta_A": (1, 1),
}
MIN_WINGBEATS = 2.0
#: NED from the capture frame (z up): flip y and z.
_FLIP = np.diag([1.0, -1.0, -1.0])
_E3 = np.array([0.0, 0.0, 1.0])
#: per-angle frequency search, relative half-width around m f
_PER_ANGLE_BAND = 0.05


# ---- small helpers -------------------------------------------------------------------
def _unit(v: np.ndarray, what: str = "vector") -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    if np.any(n < 1e-12):
        raise FlapgymValueError(f"degenerate {what}: zero length in some frame")
    return v / n


def _rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rel(R: np.ndarray, B: np.ndarray) -> np.ndarray:
    """R^T B for stacks of matrices (n, 3, 3)."""
    return np.einsum("nji,njk->nik", R, B)


_MIRROR = np.diag([1.0, -1.0, 1.0])


# ---- 1. NED -------------------------------------------------------------------------
def capture_to_ned(markers: Mapping[str, np.ndarray]) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Marker positions (capture frame, z up, m) to the NED frame of docs/model.md.

    Returns the transformed markers and ``{"origin": T1(0) in the capture frame,
    "heading": angle of T1(end) - T1(0) from the capture x axis about z (rad), "rotation":
    the 3x3 matrix C with p_NED = C (p - origin)}``.
    """
    T1 = markers["T1"]
    origin = T1[0].copy()
    d = T1[-1] - T1[0]
    if math.hypot(d[0], d[1]) < 1e-9:
        raise FlapgymValueError("T1 ends where it starts (in plan view): the flight direction is undefined")
    heading = math.atan2(d[1], d[0])
    C = _FLIP @ _rot_z(-heading)
    out = {k: (p - origin) @ C.T for k, p in markers.items()}
    return out, {"origin": origin, "heading": heading, "rotation": C}


# ---- 2-3. body and abdomen ----------------------------------------------------------
def no_roll_frame(axis1: np.ndarray) -> np.ndarray:
    """Frames (n, 3, 3) whose first column is along ``axis1`` (n, 3) and second is horizontal.

    NED: the second axis is ``e3 x a1`` normalised (to the right of a forward axis), the
    third ``a1 x a2`` (downward for a level axis).
    """
    a1 = _unit(axis1, "body axis")
    if np.any(np.abs(a1[:, 2]) > math.cos(math.radians(1.0))):
        raise FlapgymValueError("an axis is within 1 deg of vertical: the no-roll frame is undefined")
    a2 = _unit(np.cross(_E3, a1), "horizontal axis")
    a3 = np.cross(a1, a2)
    return np.stack([a1, a2, a3], axis=2)


def _pitch(first_axis: np.ndarray) -> np.ndarray:
    """Elevation of an axis above the horizontal plane of its frame (rad; NED: -z is up)."""
    return np.arcsin(np.clip(-first_axis[:, 2], -1.0, 1.0))


def body_attitude(T1: np.ndarray, T2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Body attitude R (n, 3, 3), pitch theta_B (n,) and heading (n,) from the thorax markers (NED).

    theta_B is the pitch of R's first axis (positive nose up, ``R = exp(yaw ê3) exp(theta_B ê2)``).
    """
    R = no_roll_frame(T1 - T2)
    return R, _pitch(R[:, :, 0]), np.arctan2(R[:, 1, 0], R[:, 0, 0])


def abdomen_attitude(R: np.ndarray, A1: np.ndarray, A2: np.ndarray, T2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Relative abdomen attitude Q_A = R^T R_A (n, 3, 3) and its pitch theta_A (n,), rad.

    R_A's first axis points from the midpoint of A1 and A2 toward T2, its second is
    horizontal. theta_A is the elevation of Q_A's first axis in the body frame (its
    relative yaw, which the model does not have, is left out).
    """
    RA = no_roll_frame(T2 - 0.5 * (A1 + A2))
    QA = _rel(R, RA)
    return QA, _pitch(QA[:, :, 0])


# ---- 4. wings -----------------------------------------------------------------------
def _plane_normals(vecs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares normals (n, 3) of planes through the origin and points ``vecs`` (n, k, 3), and rms distances (n,)."""
    _, s, vt = np.linalg.svd(vecs)
    k = vecs.shape[1]
    rms = s[:, 2] / math.sqrt(k) if s.shape[1] > 2 else np.zeros(vecs.shape[0])
    return vt[:, 2, :], rms


def wing_attitude(
    root: np.ndarray, points: Sequence[np.ndarray], tip: np.ndarray, side: str, R: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Wing attitude relative to the body, Q (n, 3, 3), and the plane fit's rms distance (n,), m.

    ``points``: the wing's markers (each (n, 3), NED), ``tip`` the marker giving the span
    direction, ``side`` "R" or "L".
    """
    if side not in ("R", "L"):
        raise FlapgymValueError(f"side must be 'R' or 'L', got {side!r}")
    vecs = np.stack([p - root for p in points], axis=1)
    n, rms = _plane_normals(vecs)
    v = tip - root
    e2 = _unit(v - np.sum(v * n, axis=1, keepdims=True) * n, "wing span axis")
    if side == "L":
        e2 = -e2  # the left wing spans -e2 of its frame (mirror of the right wing, docs/model.md, Frames)
    e1 = np.cross(e2, n)
    sgn = np.where(np.sum(e1 * R[:, :, 0], axis=1) >= 0.0, 1.0, -1.0)[:, None]
    W = np.stack([e1 * sgn, e2, n * sgn], axis=2)
    return _rel(R, W), rms


# ---- 5. stroke plane ----------------------------------------------------------------
def stroke_plane(QR: np.ndarray, QL: np.ndarray) -> dict[str, Any]:
    """Stroke plane fitted to the wingtip directions Q_R e2, Q_L e2 (body frame).

    Returns ``beta`` (rad, elevation of the plane normal below the body x axis, paper's
    stroke angle), ``yaw`` (rad, the rotation about the body z axis that removes the
    normal's lateral component; left-multiply the wing attitudes by ``exp(yaw ê3)``),
    ``normal`` (3,), and ``rms`` (rms distance of the tip directions from the plane).
    """
    tips = np.concatenate([QR[:, :, 1], QL[:, :, 1]], axis=0)
    _, s, vt = np.linalg.svd(tips, full_matrices=False)
    nrm = vt[2]
    if nrm[0] < 0:
        nrm = -nrm
    yaw = -math.atan2(nrm[1], nrm[0])
    beta = math.atan2(-nrm[2], math.hypot(nrm[0], nrm[1]))
    return {"beta": beta, "yaw": yaw, "normal": nrm, "rms": float(s[2] / math.sqrt(tips.shape[0]))}


# ---- 6. Euler angles ----------------------------------------------------------------
def wing_euler(Q: np.ndarray, beta: float, side: str = "R") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """phi, theta, psi (rad, each (n,)) with Q = exp(beta ê2) exp(+-phi ê1) exp(-+psi ê3) exp(theta ê2).

    Right wing (eq 2): ``exp(beta ê2)^T Q = exp(phi ê1) exp(-psi ê3) exp(theta ê2) = M`` gives
    ``psi = asin(M_12)``, ``phi = atan2(M_32, M_22)``, ``theta = atan2(M_13, M_11)``.
    Left wing (eq 3): the same after mirroring, ``D M D`` with D = diag(1, -1, 1).
    """
    M = np.einsum("ij,njk->nik", _rot_y(-beta), Q)
    if side == "L":
        M = _MIRROR @ M @ _MIRROR
    elif side != "R":
        raise FlapgymValueError(f"side must be 'R' or 'L', got {side!r}")
    psi = np.arcsin(np.clip(M[:, 0, 1], -1.0, 1.0))
    phi = np.arctan2(M[:, 2, 1], M[:, 1, 1])
    theta = np.arctan2(M[:, 0, 2], M[:, 0, 0])
    return phi, theta, psi


# ---- 7. frequency and Fourier fits -------------------------------------------------
def _design(t: np.ndarray, w: float, nh: int) -> np.ndarray:
    cols = [np.ones_like(t)]
    cols += [np.cos(q * w * t) for q in range(1, nh + 1)]
    cols += [np.sin(q * w * t) for q in range(1, nh + 1)]
    return np.column_stack(cols)


def _lsq(t: np.ndarray, y: np.ndarray, f0: float, nh: int) -> tuple[np.ndarray, float]:
    A = _design(t, 2.0 * math.pi * f0, nh)
    c, *_ = np.linalg.lstsq(A, y, rcond=None)
    return c, float(np.sqrt(np.mean((A @ c - y) ** 2)))


def fit_fourier(
    t: np.ndarray, y: np.ndarray, f: float, n_harmonics: int, multiple: int = 1, free_frequency: bool = False
) -> FourierSeries:
    """Least-squares Fourier series of ``y`` (rad) at times ``t`` (s) with fundamental ``multiple * f``.

    ``free_frequency=True`` refines the fundamental within +-5% by minimising the residual
    (the series' ``f_fit`` records it). Returns a :class:`FourierSeries` in radians.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if n_harmonics < 0 or n_harmonics > 5:
        raise FlapgymValueError(f"n_harmonics must be in 0..5, got {n_harmonics}")
    f0 = multiple * f
    if free_frequency and n_harmonics > 0:
        from scipy.optimize import minimize_scalar

        res = minimize_scalar(
            lambda ff: _lsq(t, y, ff, n_harmonics)[1],
            bounds=(f0 * (1 - _PER_ANGLE_BAND), f0 * (1 + _PER_ANGLE_BAND)),
            method="bounded",
            options={"xatol": 1e-6 * f0},
        )
        f0 = float(res.x)
    c, rms = _lsq(t, y, f0, n_harmonics)
    nh = n_harmonics
    return FourierSeries(c[0], tuple(c[1 : nh + 1]), tuple(c[nh + 1 :]), multiple, rms=rms, f_fit=f0)


def estimate_frequency(t: np.ndarray, phi: np.ndarray, n_harmonics: int = 5) -> float:
    """Flapping frequency (Hz) from the flapping angle phi(t).

    A zero-padded periodogram gives the first guess; the frequency whose
    ``n_harmonics`` Fourier fit leaves the least residual (scan of +-20%, then a bounded
    1-D minimisation) is the estimate. Needs roughly two wingbeats or more.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(phi, dtype=float) - np.mean(phi)
    n = t.shape[0]
    dt = float(np.median(np.diff(t)))
    tu = t[0] + dt * np.arange(n)
    yu = np.interp(tu, t, y) * np.hanning(n)
    nfft = 1 << int(math.ceil(math.log2(64 * n)))
    spec = np.abs(np.fft.rfft(yu, nfft))
    freqs = np.fft.rfftfreq(nfft, dt)
    duration = t[-1] - t[0]
    valid = freqs > 1.0 / duration  # at least one cycle in the record
    if not np.any(valid) or np.max(spec[valid]) <= 0:
        raise FlapgymValueError("cannot estimate the flapping frequency: phi does not oscillate")
    f_guess = float(freqs[valid][np.argmax(spec[valid])])
    grid = np.linspace(0.8 * f_guess, 1.2 * f_guess, 161)
    r = [_lsq(t, y, ff, n_harmonics)[1] for ff in grid]
    k = int(np.argmin(r))
    from scipy.optimize import minimize_scalar

    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    res = minimize_scalar(lambda ff: _lsq(t, y, ff, n_harmonics)[1], bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-7 * f_guess})
    return float(res.x)


# ---- the pipeline ---------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Reconstruction:
    """A motion capture reduced to the model's kinematics (paper section 2.4).

    Time series, one row per frame of ``t`` (s): ``x`` body position (midpoint of T1, T2),
    NED, m; ``v`` its velocity (central differences), m/s; ``R`` body attitude, ``Q_A``
    abdomen attitude relative to the body, ``Q_R``, ``Q_L`` wing attitudes relative to the
    body after the yaw correction (n, 3, 3); ``angles`` the kinematics angles (rad,
    right/left averaged for the wings), ``right`` and ``left`` each wing's phi, theta, psi.
    Scalars: ``beta`` stroke-plane angle, ``yaw_offset`` removed yaw (rad), ``f``
    flapping frequency (Hz). ``fits`` the Fourier series (radians) per angle.
    ``info`` holds the diagnostics (heading, plane residuals, tip markers, ...).
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    R: np.ndarray
    Q_A: np.ndarray
    Q_R: np.ndarray
    Q_L: np.ndarray
    angles: dict[str, np.ndarray]
    right: dict[str, np.ndarray]
    left: dict[str, np.ndarray]
    beta: float
    yaw_offset: float
    f: float
    fits: dict[str, FourierSeries]
    frequency_mode: str
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def wingbeats(self) -> float:
        """Number of wingbeats the record covers."""
        return float((self.t[-1] - self.t[0]) * self.f)

    def fitted(self, name: str, t: Any = None) -> np.ndarray:
        """The fitted series of ``name`` (rad) at times t (default: the frames), at its fitted frequency."""
        s = self.fits[name]
        tt = self.t if t is None else np.asarray(t, dtype=float)
        return s(tt, s.f_fit / s.multiple)

    def kinematics(
        self, v0: Sequence[float] = PUBLISHED_V0, *, paper_theta_B_adjustment: bool = False, name: str = "monarch-live-fitted"
    ) -> ExperimentalKinematics:
        """:class:`ExperimentalKinematics` from the fits, flown at the flapping frequency f."""
        return ExperimentalKinematics.from_fit(self, v0=v0, paper_theta_B_adjustment=paper_theta_B_adjustment, name=name)

    def mean_velocity(self, t_end: float | None = None) -> np.ndarray:
        """Mean velocity of the measured body over [t_0, t_end] (default: the whole record), m/s."""
        t1 = self.t[-1] if t_end is None else min(float(t_end), float(self.t[-1]))
        x1 = np.array([np.interp(t1, self.t, self.x[:, i]) for i in range(3)])
        return (x1 - self.x[0]) / (t1 - self.t[0])

    def to_dict(self) -> dict[str, Any]:
        """Scalars and fitted coefficients, degrees at the edges (JSON-ready)."""
        g = 180.0 / math.pi
        return {
            "beta_deg": self.beta * g,
            "yaw_offset_deg": self.yaw_offset * g,
            "f_hz": self.f,
            "wingbeats": self.wingbeats,
            "frequency_mode": self.frequency_mode,
            "fit_frequencies_hz": {k: s.f_fit / s.multiple for k, s in self.fits.items()},
            "fourier": {k: self.fits[k].to_dict() for k in ANGLE_NAMES},
            "mean_velocity_measured": self.mean_velocity().tolist(),
            "info": self.info,
        }


#: Wingbeat frequencies (Hz) an insect can have; outside, the time base is wrong.
WINGBEAT_HZ_RANGE = (1.0, 1000.0)


def data_loss_line(info: Mapping[str, Any]) -> str:
    """One line: how many wingbeats truncation and gaps cost (from a reconstruction's ``info``)."""
    a, b = info.get("dropped_frames", (0, 0))
    return (f"data loss: {a + b} frame(s) dropped at the ends ({a} leading, {b} trailing) = "
            f"{info.get('wingbeats_dropped', 0.0):.2f} wingbeats; {info.get('gap_frames', 0)} frame(s) with a "
            f"marker interpolated across a gap = {info.get('wingbeats_interpolated', 0.0):.2f} wingbeats")


def reconstruct(
    data: MocapRecord | str | Path | None = None,
    *,
    tip_markers: Mapping[str, str] | None = None,
    frequency_mode: str = "per-angle",
    harmonics: Mapping[str, tuple[int, int]] | None = None,
    min_wingbeats: float = MIN_WINGBEATS,
) -> Reconstruction:
    """Run the section 2.4 pipeline on a capture (a :class:`MocapRecord` or a CSV path; default the shipped trial).

    ``tip_markers``: ``{"R": "RW2", "L": "LW2"}``-style choice of each wing's span marker;
    by default the wing marker farthest from the root (median over frames).
    ``frequency_mode``: ``"per-angle"`` (default, the paper's fits) or ``"common"``.
    ``harmonics``: override ``DEFAULT_HARMONICS`` (name -> (n, multiple)).
    Raises :class:`FlapgymValueError` if the record covers fewer than ``min_wingbeats``.
    """
    rec = data if isinstance(data, MocapRecord) else load_mocap(data)
    if frequency_mode not in ("per-angle", "common"):
        raise FlapgymValueError(f"frequency_mode must be 'per-angle' or 'common', got {frequency_mode!r}")
    harm = dict(DEFAULT_HARMONICS)
    if harmonics:
        unknown = sorted(set(harmonics) - set(harm))
        if unknown:
            raise FlapgymValueError(f"harmonics: unknown angle(s) {unknown}; allowed {list(ANGLE_NAMES)}")
        harm.update(harmonics)
    t = rec.t
    mk, frame = capture_to_ned(rec.markers)
    root = 0.5 * (mk["T1"] + mk["T2"])
    R, theta_B, heading = body_attitude(mk["T1"], mk["T2"])
    QA, theta_A = abdomen_attitude(R, mk["A1"], mk["A2"], mk["T2"])

    tips: dict[str, str] = {}
    Q: dict[str, np.ndarray] = {}
    plane_rms: dict[str, float] = {}
    for side, names in WING_MARKERS.items():
        if tip_markers and side in tip_markers:
            tip = tip_markers[side]
            if tip not in names:
                raise FlapgymValueError(f"tip marker {tip!r} is not a {side} wing marker {list(names)}")
        else:
            dist = [float(np.median(np.linalg.norm(mk[m] - root, axis=1))) for m in names]
            tip = names[int(np.argmax(dist))]
        tips[side] = tip
        Q[side], rms = wing_attitude(root, [mk[m] for m in names], mk[tip], side, R)
        plane_rms[side] = float(np.sqrt(np.mean(rms**2)))

    sp = stroke_plane(Q["R"], Q["L"])
    beta, yaw = sp["beta"], sp["yaw"]
    Z = _rot_z(yaw)
    QR = np.einsum("ij,njk->nik", Z, Q["R"])
    QL = np.einsum("ij,njk->nik", Z, Q["L"])
    pr = wing_euler(QR, beta, "R")
    pl = wing_euler(QL, beta, "L")
    right = dict(zip(("phi", "theta", "psi"), pr))
    left = dict(zip(("phi", "theta", "psi"), pl))
    angles = {k: 0.5 * (right[k] + left[k]) for k in right}
    angles["theta_B"] = theta_B
    angles["theta_A"] = theta_A

    f = estimate_frequency(t, angles["phi"], harm["phi"][0])
    lo, hi = WINGBEAT_HZ_RANGE
    if not lo <= f <= hi:
        raise FlapgymValueError(
            f"{rec.source or 'record'}: estimated wingbeat frequency {f:.4g} Hz is outside an insect's "
            f"{lo:g}-{hi:g} Hz: check the time column's unit (time_s = seconds, time_ms = milliseconds)"
        )
    beats = (t[-1] - t[0]) * f
    if beats < min_wingbeats:
        raise FlapgymValueError(
            f"{rec.source or 'record'}: the record covers {beats:.2f} wingbeats ({t[-1] - t[0]:.4g} s at an "
            f"estimated {f:.3g} Hz); need at least {min_wingbeats:g} wingbeats for the frequency and Fourier fits"
        )
    rate = rec.rate_hz
    top = max(nh * mult for nh, mult in harm.values()) * f
    if rate < 2.0 * top * (1 + _PER_ANGLE_BAND):
        raise FlapgymValueError(
            f"{rec.source or 'record'}: frame rate {rate:.4g} Hz is too low for the Fourier fits: the highest "
            f"harmonic is at {top:.4g} Hz, so at least {2 * top * (1 + _PER_ANGLE_BAND):.4g} Hz is needed"
        )
    fits: dict[str, FourierSeries] = {}
    for name in ANGLE_NAMES:
        nh, mult = harm[name]
        free = frequency_mode == "per-angle" and name != "phi"
        if name == "phi":
            fits[name] = fit_fourier(t, angles[name], f, nh, mult)
        else:
            fits[name] = fit_fourier(t, angles[name], f, nh, mult, free_frequency=free)

    v = np.gradient(root, t, axis=0, edge_order=2)
    g = 180.0 / math.pi
    info = {
        "source": rec.source,
        "frames": rec.n_frames,
        "duration_s": rec.duration,
        "rate_hz": rec.rate_hz,
        "heading_deg": frame["heading"] * g,
        "tip_markers": tips,
        "wing_plane_rms_mm": {k: v_ * 1e3 for k, v_ in plane_rms.items()},
        "stroke_plane_normal": sp["normal"].tolist(),
        "stroke_plane_rms": sp["rms"],
        "body_heading_deg": {"mean": float(np.mean(heading)) * g, "min": float(np.min(heading)) * g,
                             "max": float(np.max(heading)) * g},
        "right_minus_left_rms_deg": {
            k: float(np.sqrt(np.mean((right[k] - left[k]) ** 2))) * g for k in ("phi", "theta", "psi")
        },
        "filled_frames": {k: n for k, n in rec.filled.items() if n},
        "dropped_frames": list(rec.dropped),
        "gap_frames": rec.gap_frames,
        # what truncation (frames dropped at the ends) and gaps (frames interpolated) cost, in wingbeats
        "wingbeats_dropped": float(sum(rec.dropped) * f / rate),
        "wingbeats_interpolated": float(rec.gap_frames * f / rate),
    }
    return Reconstruction(
        t=t, x=root, v=v, R=R, Q_A=QA, Q_R=QR, Q_L=QL, angles=angles, right=right, left=left,
        beta=beta, yaw_offset=yaw, f=f, fits=fits, frequency_mode=frequency_mode, info=info,
    )
