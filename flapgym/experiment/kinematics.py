"""Fourier-series kinematics for the live-monarch flight (paper sections 2.4 and 4.5).

:class:`ExperimentalKinematics` plugs into :func:`flapgym.simulate` in place of the
parametric :class:`~flapgym.model.gait.Gait`: every angle (flapping phi, pitch theta,
deviation psi, body pitch theta_B, abdomen pitch theta_A) is a truncated Fourier series

``a(t) = A0 + sum_q (AN_q cos(2 pi q m f t) + BN_q sin(2 pi q m f t))``

with ``m`` the series' frequency multiple (1, or 2 for psi). Inside, everything is SI
(radians, Hz, m/s); degrees appear only in :meth:`FourierSeries.from_degrees`,
:meth:`FourierSeries.to_dict` and :meth:`ExperimentalKinematics.to_dict`.

Two builders: :meth:`ExperimentalKinematics.published` (the paper's published coefficients, as the
paper simulated them) and :meth:`ExperimentalKinematics.from_fit` (a reconstruction of a
motion capture, :func:`flapgym.experiment.reconstruct.reconstruct`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.physics import layout as L

__all__ = [
    "ANGLE_NAMES",
    "FourierSeries",
    "ExperimentalKinematics",
    "PUBLISHED_F",
    "PUBLISHED_BETA_DEG",
    "PUBLISHED_V0",
    "PUBLISHED_DEG",
    "PAPER_THETA_B_OFFSET_DEG",
    "PAPER_THETA_B_SCALE",
]

#: The five angles in the order of the ``kin`` layout (``physics.layout``).
ANGLE_NAMES: tuple[str, ...] = ("phi", "theta", "psi", "theta_B", "theta_A")

# ---- the paper's published fit (docs/experiment.md), degrees ------------------------------------------------
PUBLISHED_F = 10.2247  # Hz
PUBLISHED_BETA_DEG = 25.4292
PUBLISHED_V0 = (1.0, 0.0, -0.3)  # m/s
#: name -> (A0, AN, BN, frequency multiple), degrees. The theta_B row already carries the
#: paper's simulation adjustment (see PAPER_THETA_B_*).
PUBLISHED_DEG: dict[str, tuple[float, tuple[float, ...], tuple[float, ...], int]] = {
    "phi": (
        -0.83724,
        (59.7558746, -0.1374670, 0.1379782, 0.4337462, -0.0748309),
        (-6.5544108, 6.4355440, -2.0507291, 0.2212397, 0.0575790),
        1,
    ),
    "theta": (
        -5.9583,
        (24.0863054, -4.4686093, 8.0421845, -0.6019261, -0.6421719),
        (30.5848624, 4.6414233, -3.8350440, 2.0157085, -1.7093043),
        1,
    ),
    "psi": (-1.9753, (-2.0631607,), (-2.6015894,), 2),
    "theta_B": (15.6094, (1.5537765,), (10.6770929,), 1),
    "theta_A": (17.3417, (-13.2134053,), (-3.9135101,), 1),
}
#: For its simulations the paper lowered the fitted theta_B mean by 3 deg and
#: scaled its harmonic by 1.3. :meth:`ExperimentalKinematics.from_fit` can do the same.
PAPER_THETA_B_OFFSET_DEG = -3.0
PAPER_THETA_B_SCALE = 1.3


def _floats(name: str, v: Any) -> tuple[float, ...]:
    try:
        a = np.asarray(v, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise FlapgymValueError(f"{name} must be a list of numbers, got {v!r}") from None
    if not np.all(np.isfinite(a)):
        raise FlapgymValueError(f"{name} must be finite, got {v!r}")
    return tuple(float(x) for x in a)


@dataclass(frozen=True)
class FourierSeries:
    """``a(t) = A0 + sum_q AN_q cos(2 pi q m f t) + BN_q sin(2 pi q m f t)``, radians.

    ``AN`` and ``BN`` have the same length (the number of harmonics, at most 5, the
    compiled layout's limit); ``multiple`` is m, the ratio of the series' fundamental to
    the flapping frequency f (1 for phi, theta, theta_B, theta_A; 2 for psi). ``rms`` is
    the fit's root-mean-square residual (rad) when the series came from data, else NaN;
    ``f_fit`` the fundamental frequency (Hz, of the fundamental itself, i.e. m f) the
    series was fitted at, else NaN.
    """

    A0: float
    AN: tuple[float, ...]
    BN: tuple[float, ...]
    multiple: int = 1
    rms: float = float("nan")
    f_fit: float = float("nan")

    def __post_init__(self) -> None:
        a0 = _floats("A0", self.A0)
        if len(a0) != 1:
            raise FlapgymValueError(f"A0 must be one number, got {self.A0!r}")
        object.__setattr__(self, "A0", a0[0])
        an, bn = _floats("AN", self.AN), _floats("BN", self.BN)
        if len(an) != len(bn):
            raise FlapgymValueError(f"AN and BN must have the same length, got {len(an)} and {len(bn)}")
        if len(an) > L.FOURIER_MAXH:
            raise FlapgymValueError(f"at most {L.FOURIER_MAXH} harmonics are supported, got {len(an)}")
        object.__setattr__(self, "AN", an)
        object.__setattr__(self, "BN", bn)
        if isinstance(self.multiple, bool) or int(self.multiple) != self.multiple or self.multiple < 1:
            raise FlapgymValueError(
                f"multiple must be a positive integer (the kinematics must repeat every wingbeat), got {self.multiple!r}"
            )
        object.__setattr__(self, "multiple", int(self.multiple))
        object.__setattr__(self, "rms", float(self.rms))
        object.__setattr__(self, "f_fit", float(self.f_fit))

    @property
    def n_harmonics(self) -> int:
        return len(self.AN)

    def __call__(self, t: Any, f: float, derivative: int = 0) -> np.ndarray:
        """The series (or its first or second time derivative) at times t (s), flapping frequency f (Hz)."""
        t = np.asarray(t, dtype=float)
        w = 2.0 * math.pi * self.multiple * f
        out = np.full(t.shape, self.A0 if derivative == 0 else 0.0)
        for q, (a, b) in enumerate(zip(self.AN, self.BN), start=1):
            wq = q * w
            c, s = np.cos(wq * t), np.sin(wq * t)
            if derivative == 0:
                out = out + a * c + b * s
            elif derivative == 1:
                out = out + wq * (-a * s + b * c)
            elif derivative == 2:
                out = out - wq * wq * (a * c + b * s)
            else:
                raise FlapgymValueError(f"derivative must be 0, 1 or 2, got {derivative!r}")
        return out

    def amplitude_phase(self, q: int = 1) -> tuple[float, float]:
        """Amplitude and phase (rad) of harmonic q: ``AN cos + BN sin = amp cos(w t - phase)``."""
        a, b = self.AN[q - 1], self.BN[q - 1]
        return math.hypot(a, b), math.atan2(b, a)

    def constant(self) -> "FourierSeries":
        """The series held at its mean A0 (all harmonics zero)."""
        z = (0.0,) * self.n_harmonics
        return dataclasses.replace(self, AN=z, BN=z)

    def adjusted(self, offset: float = 0.0, scale: float = 1.0) -> "FourierSeries":
        """Mean shifted by ``offset`` (rad), harmonics scaled by ``scale``."""
        return dataclasses.replace(
            self, A0=self.A0 + offset, AN=tuple(scale * a for a in self.AN), BN=tuple(scale * b for b in self.BN)
        )

    @classmethod
    def from_degrees(cls, A0: float, AN: Sequence[float], BN: Sequence[float], multiple: int = 1, **kw: Any) -> "FourierSeries":
        d = math.pi / 180.0
        return cls(A0 * d, tuple(a * d for a in AN), tuple(b * d for b in BN), multiple, **kw)

    def to_dict(self) -> dict[str, Any]:
        """Coefficients in degrees (``A0``, ``AN``, ``BN``), the multiple, and the fit's figures."""
        g = 180.0 / math.pi
        d: dict[str, Any] = {
            "A0": self.A0 * g,
            "AN": [a * g for a in self.AN],
            "BN": [b * g for b in self.BN],
            "multiple": self.multiple,
        }
        if math.isfinite(self.rms):
            d["rms_deg"] = self.rms * g
        if math.isfinite(self.f_fit):
            d["f_fit_hz"] = self.f_fit
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], name: str = "series") -> "FourierSeries":
        """Inverse of :meth:`to_dict` (degrees)."""
        try:
            return cls.from_degrees(float(d["A0"]), d["AN"], d["BN"], int(d.get("multiple", 1)))
        except KeyError as e:
            raise FlapgymValueError(f"{name}: missing key {e.args[0]!r} (need A0, AN, BN in degrees)") from None
        except (TypeError, ValueError) as e:
            raise FlapgymValueError(f"{name}: {e}") from None


@dataclass(frozen=True)
class ExperimentalKinematics:
    """Wing, body and abdomen kinematics as Fourier series (the live monarch, section 2.4).

    ``f`` flapping frequency (Hz), ``beta`` stroke-plane angle (rad), ``v0`` initial
    velocity (m/s, NED), and one :class:`FourierSeries` (radians) per angle of
    :data:`ANGLE_NAMES`. The wing angles enter paper eqs 2-3 (left wing symmetric to the
    right), theta_B and theta_A eqs 7-8's attitudes ``exp(theta_B ê2)``, ``exp(theta_A ê2)``.
    Every series must repeat each wingbeat (integer multiples of f), so the motion is
    T-periodic and a wingbeat starting at kT is the first wingbeat flown from v(kT).
    """

    f: float
    beta: float
    phi: FourierSeries
    theta: FourierSeries
    psi: FourierSeries
    theta_B: FourierSeries
    theta_A: FourierSeries
    v0: tuple[float, float, float] = PUBLISHED_V0
    name: str = ""
    notes: str = ""

    def __post_init__(self) -> None:
        for k in ("f", "beta"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v):
                raise FlapgymValueError(f"kinematics.{k} must be a finite number, got {v!r}")
            object.__setattr__(self, k, float(v))
        if self.f <= 0:
            raise FlapgymValueError(f"kinematics.f must be > 0 Hz, got {self.f!r}")
        for k in ANGLE_NAMES:
            if not isinstance(getattr(self, k), FourierSeries):
                raise FlapgymValueError(f"kinematics.{k} must be a FourierSeries, got {type(getattr(self, k)).__name__}")
        v0 = _floats("kinematics.v0", self.v0)
        if len(v0) != 3:
            raise FlapgymValueError(f"kinematics.v0 must be 3 numbers (m/s), got {self.v0!r}")
        object.__setattr__(self, "v0", v0)

    # -- the simulator's interface ---------------------------------------------------
    @property
    def T(self) -> float:
        """Wingbeat period 1/f (s)."""
        return 1.0 / self.f

    @property
    def target(self) -> np.ndarray:
        """No periodicity target: the live flight is not a periodic orbit (zeros)."""
        return np.zeros(3)

    def series(self) -> dict[str, FourierSeries]:
        return {k: getattr(self, k) for k in ANGLE_NAMES}

    def kin(self) -> np.ndarray:
        """The flat kinematics array of the compiled code (Fourier layout, ``physics.layout``)."""
        k = L.empty_kin()
        k[L.K_KIND] = L.KIND_FOURIER
        k[L.K_F] = self.f
        k[L.K_BETA] = self.beta
        for j, name in enumerate(ANGLE_NAMES):
            s = getattr(self, name)
            b = L.FOURIER_BASE + L.FOURIER_STRIDE * j
            k[b] = s.multiple
            k[b + 1] = s.n_harmonics
            k[b + 2] = s.A0
            k[b + 3 : b + 3 + s.n_harmonics] = s.AN
            k[b + 8 : b + 8 + s.n_harmonics] = s.BN
        return k

    def without_abdomen(self) -> "ExperimentalKinematics":
        """The abdomen held at its mean angle A0 (docs/model.md, Frames: theta_A(t) = theta_A0)."""
        return self.replace(theta_A=self.theta_A.constant())

    def replace(self, **changes: Any) -> "ExperimentalKinematics":
        return dataclasses.replace(self, **changes)

    def angles(self, t: Any, derivative: int = 0) -> dict[str, np.ndarray]:
        """Each angle (rad) or its time derivative at times t (s)."""
        return {k: getattr(self, k)(t, self.f, derivative) for k in ANGLE_NAMES}

    # -- builders ----------------------------------------------------------------------
    @classmethod
    def published(cls, v0: Sequence[float] = PUBLISHED_V0) -> "ExperimentalKinematics":
        """The paper's live-monarch fit (the published fit, docs/experiment.md), with its adjusted theta_B row."""
        s = {k: FourierSeries.from_degrees(a0, an, bn, m) for k, (a0, an, bn, m) in PUBLISHED_DEG.items()}
        return cls(
            f=PUBLISHED_F,
            beta=math.radians(PUBLISHED_BETA_DEG),
            v0=tuple(v0),
            name="monarch-live-published",
            notes=(
                "Paper section 2.4 Fourier fit of trial 196; theta_B is the fitted series with its "
                "mean lowered by 3 deg and its harmonic scaled by 1.3, as the paper simulated it."
            ),
            **s,
        )

    @classmethod
    def from_fit(
        cls,
        fit: Any,
        *,
        v0: Sequence[float] = PUBLISHED_V0,
        f: float | None = None,
        beta: float | None = None,
        paper_theta_B_adjustment: bool = False,
        name: str = "monarch-live-fitted",
    ) -> "ExperimentalKinematics":
        """Kinematics from a reconstruction (or any object with ``.fits``, ``.f``, ``.beta``).

        ``fit.fits`` maps each name of :data:`ANGLE_NAMES` to a :class:`FourierSeries`;
        ``fit.f`` (Hz) and ``fit.beta`` (rad) are used unless ``f`` / ``beta`` are given.
        A mapping with the keys ``fits``, ``f``, ``beta`` works too.
        ``paper_theta_B_adjustment=True`` lowers theta_B's mean by 3 deg and scales its
        harmonics by 1.3, as the paper did for its simulations.
        """
        get = (lambda k: fit[k]) if isinstance(fit, Mapping) else (lambda k: getattr(fit, k))
        try:
            fits = get("fits")
            f = float(get("f")) if f is None else float(f)
            beta = float(get("beta")) if beta is None else float(beta)
        except (KeyError, AttributeError) as e:
            raise FlapgymValueError(f"from_fit needs fits, f and beta: {e}") from None
        missing = [k for k in ANGLE_NAMES if k not in fits]
        if missing:
            raise FlapgymValueError(f"from_fit: no fitted series for {missing}")
        s = {k: fits[k] for k in ANGLE_NAMES}
        notes = "Fourier fit of a motion capture (flapgym.experiment.reconstruct)."
        if paper_theta_B_adjustment:
            s["theta_B"] = s["theta_B"].adjusted(math.radians(PAPER_THETA_B_OFFSET_DEG), PAPER_THETA_B_SCALE)
            notes += " theta_B adjusted as in the paper (mean -3 deg, harmonic x1.3)."
        return cls(f=f, beta=beta, v0=tuple(v0), name=name, notes=notes, **s)

    # -- serialisation -------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``f_hz``, ``beta_deg``, ``v0``, and per angle ``A0``/``AN``/``BN`` in degrees."""
        d: dict[str, Any] = {
            "f_hz": self.f,
            "beta_deg": math.degrees(self.beta),
            "v0": list(self.v0),
            "fourier": {k: getattr(self, k).to_dict() for k in ANGLE_NAMES},
        }
        if self.name:
            d["name"] = self.name
        if self.notes:
            d["notes"] = self.notes
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], source: str = "kinematics") -> "ExperimentalKinematics":
        """Inverse of :meth:`to_dict`."""
        try:
            four = d["fourier"]
            s = {k: FourierSeries.from_dict(four[k], f"{source}.fourier.{k}") for k in ANGLE_NAMES}
            return cls(
                f=float(d["f_hz"]),
                beta=math.radians(float(d["beta_deg"])),
                v0=tuple(d.get("v0", PUBLISHED_V0)),
                name=str(d.get("name", "")),
                notes=str(d.get("notes", "")),
                **s,
            )
        except KeyError as e:
            raise FlapgymValueError(f"{source}: missing key {e.args[0]!r}") from None
        except (TypeError, ValueError) as e:
            if isinstance(e, FlapgymValueError):
                raise
            raise FlapgymValueError(f"{source}: {e}") from None
