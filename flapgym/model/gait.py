"""Gaits: the 18 kinematic parameters of paper eqs 4-8 plus the initial velocity, and
optional left-right wing differences.

A :class:`Gait` is frozen and validated on construction (finite values, the open
intervals of phi_K and theta_C, psi_N in {1, 2}); :meth:`Gait.check` adds the Table 1
bounds (which depend on the insect's natural frequency) and the two nonlinear
constraints. Angles are radians, f is Hz, v0 and x_f are m/s and m.

Wing differences (:data:`DIFF_NAMES`, default 0): ``dphi_m``, ``dphi_0``, ``dtheta_0``,
``dpsi_0`` fly the right wing at value + d/2 and the left at value - d/2 of phi_m, phi_0,
theta_0, psi_0 (docs/model.md, Kinematics); the bounds then hold for each wing. They are not
among the 19 :data:`PARAM_NAMES` (the optimizer's decision variables).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from flapgym._files import load_mapping_file, looks_like_path, short
from flapgym.errors import FlapgymValueError
from flapgym.physics import layout as L

__all__ = [
    "Gait",
    "PARAM_NAMES",
    "GAIT_KEYS",
    "bounds",
    "PHI_MAX",
    "PSI_MAX",
    "load_gait",
    "gait_names",
    "gait_insect",
    "kin_rows",
    "check_gait",
    "DIFF_NAMES",
    "DIFF_OF",
    "FreeOrbit",
]

#: The 19 kinematic parameters in the order of paper Table 1 (f first, psi_N included).
PARAM_NAMES: tuple[str, ...] = (
    "f", "beta", "phi_m", "phi_K", "phi_0", "theta_m", "theta_C", "theta_0", "theta_a",
    "psi_m", "psi_N", "psi_a", "psi_0", "theta_Bm", "theta_B0", "theta_Ba",
    "theta_Am", "theta_A0", "theta_Aa",
)
GAIT_KEYS = PARAM_NAMES + ("v0",)
#: left-right wing differences (right = value + d/2, left = value - d/2), rad
DIFF_NAMES: tuple[str, ...] = ("dphi_m", "dphi_0", "dtheta_0", "dpsi_0")
#: the parameter each difference splits
DIFF_OF: dict[str, str] = {"dphi_m": "phi_m", "dphi_0": "phi_0", "dtheta_0": "theta_0", "dpsi_0": "psi_0"}
OPTIONAL_KEYS = ("x_f", "name", "notes", "orbit") + DIFF_NAMES

PHI_MAX = 5 * math.pi / 12
PSI_MAX = math.pi / 36
_BOUND_TOL = 1e-9

_PI = math.pi
#: Table 1 bounds except f (0.85 f_n .. 1.15 f_n) and psi_N (1 or 2).
TABLE1_BOUNDS: dict[str, tuple[float, float]] = {
    "beta": (-_PI / 8, _PI / 5),
    "phi_m": (0.0, _PI / 2),
    "phi_K": (0.0, 1.0),
    "phi_0": (-_PI / 3, _PI / 36),
    "theta_m": (0.0, 4 * _PI / 18),
    "theta_C": (0.0, 3.0),
    "theta_0": (-_PI / 6, _PI / 6),
    "theta_a": (-_PI / 2, _PI / 2),
    "psi_m": (0.0, _PI / 36),
    "psi_a": (-_PI, _PI),
    "psi_0": (-_PI / 36, _PI / 36),
    "theta_Bm": (0.0, _PI / 12),
    "theta_B0": (_PI / 12, _PI / 3),
    "theta_Ba": (-_PI / 2, -5 * _PI / 12),
    "theta_Am": (0.0, _PI / 12),
    "theta_A0": (-_PI / 12, _PI / 4),
    "theta_Aa": (-7 * _PI / 6, -_PI),
}
V0_BOUNDS = (-2.0, 2.0)


def bounds(f_n: float) -> dict[str, tuple[float, float]]:
    """Table 1 bounds for an insect of natural frequency ``f_n`` (Hz); psi_N excluded."""
    b = {"f": (0.85 * f_n, 1.15 * f_n)}
    b.update(TABLE1_BOUNDS)
    return b


@dataclass(frozen=True)
class Gait:
    """One wingbeat's kinematics (paper eqs 4-8), the initial velocity v0 = xdot(0) and the
    wing differences ``dphi_m``, ``dphi_0``, ``dtheta_0``, ``dpsi_0`` (rad; right wing value + d/2,
    left value - d/2; 0: the symmetric gait of the paper)."""

    f: float
    beta: float
    phi_m: float
    phi_K: float
    phi_0: float
    theta_m: float
    theta_C: float
    theta_0: float
    theta_a: float
    psi_m: float
    psi_N: int
    psi_a: float
    psi_0: float
    theta_Bm: float
    theta_B0: float
    theta_Ba: float
    theta_Am: float
    theta_A0: float
    theta_Aa: float
    v0: tuple[float, float, float] = (0.0, 0.0, 0.0)
    x_f: tuple[float, float, float] | None = None
    name: str = ""
    notes: str = ""
    dphi_m: float = 0.0
    dphi_0: float = 0.0
    dtheta_0: float = 0.0
    dpsi_0: float = 0.0
    orbit: "FreeOrbit | None" = None

    def __post_init__(self) -> None:
        for k in PARAM_NAMES + DIFF_NAMES:
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
                raise FlapgymValueError(f"gait.{k} must be a number, got {short(v)}" + _yaml11_hint(v))
            if not math.isfinite(float(v)):
                raise FlapgymValueError(f"gait.{k} must be finite, got {v!r}")
            if k == "psi_N" and float(v) != int(v):
                raise FlapgymValueError(f"gait.psi_N must be an integer, 1 or 2, got {v!r} (it is not rounded)")
            object.__setattr__(self, k, int(v) if k == "psi_N" else float(v))
        if self.psi_N not in (1, 2):
            raise FlapgymValueError(f"gait.psi_N must be 1 or 2, got {self.psi_N}")
        if not 0.0 < self.phi_K < 1.0:
            raise FlapgymValueError(
                f"gait.phi_K must lie in the open interval (0, 1), got {self.phi_K!r} "
                "(eq 4 divides by asin(phi_K); phi_K = 1 is a triangle wave with infinite joint torque)"
            )
        if not self.theta_C > 0.0:
            raise FlapgymValueError(
                f"gait.theta_C must be > 0 (open interval (0, 3] in Table 1), got {self.theta_C!r} "
                "(eq 5 divides by tanh(theta_C))"
            )
        if self.f <= 0:
            raise FlapgymValueError(f"gait.f must be > 0 Hz, got {self.f!r}")
        object.__setattr__(self, "v0", _vec3("v0", self.v0))
        if self.x_f is not None:
            object.__setattr__(self, "x_f", _vec3("x_f", self.x_f))
        if self.orbit is not None and not isinstance(self.orbit, FreeOrbit):
            object.__setattr__(self, "orbit", FreeOrbit.from_dict(self.orbit))

    # -- derived --------------------------------------------------------------------
    @property
    def T(self) -> float:
        """Wingbeat period 1/f (s)."""
        return 1.0 / self.f

    @property
    def target(self) -> np.ndarray:
        """x_f (m per wingbeat); zero (hover) when the gait does not carry one."""
        return np.zeros(3) if self.x_f is None else np.asarray(self.x_f, dtype=float)

    def replace(self, **changes: Any) -> "Gait":
        return dataclasses.replace(self, **changes)

    def without_abdomen(self) -> "Gait":
        """The same gait with the abdomen held at theta_A0 (theta_Am = 0)."""
        return self.replace(theta_Am=0.0)

    def params(self) -> np.ndarray:
        """The 18 parameters as an array in :data:`PARAM_NAMES` order."""
        return np.array([getattr(self, k) for k in PARAM_NAMES], dtype=float)

    def diffs(self) -> np.ndarray:
        """The wing differences (4,) in :data:`DIFF_NAMES` order (rad)."""
        return np.array([getattr(self, k) for k in DIFF_NAMES], dtype=float)

    @property
    def symmetric(self) -> bool:
        """Whether the gait is left-right symmetric (all wing differences zero)."""
        return not any(getattr(self, k) for k in DIFF_NAMES)

    def wing(self, side: str) -> dict[str, float]:
        """phi_m, phi_0, theta_0, psi_0 of one wing (``side`` "right": value + d/2, "left": value - d/2)."""
        if side not in ("right", "left"):
            raise FlapgymValueError(f"side must be 'right' or 'left', got {side!r}")
        sg = 0.5 if side == "right" else -0.5
        return {p: getattr(self, p) + sg * getattr(self, d) for d, p in DIFF_OF.items()}

    def kin(self) -> np.ndarray:
        """The flat kinematics array the compiled code reads (see ``physics.layout``)."""
        return kin_rows(self.params(), None if self.symmetric else self.diffs())

    def violations(self, f_n: float) -> list[str]:
        """Messages for every bound or nonlinear constraint this gait breaks."""
        out = []
        for k, (lo, hi) in bounds(f_n).items():
            v = getattr(self, k)
            if not (lo - _BOUND_TOL <= v <= hi + _BOUND_TOL):
                out.append(f"gait.{k} = {v:.6g} is outside its bounds [{lo:.6g}, {hi:.6g}]")
        for i, v in enumerate(self.v0):
            lo, hi = V0_BOUNDS
            if not (lo <= v <= hi):
                out.append(f"gait.v0[{i}] = {v:.6g} m/s is outside its bounds [{lo}, {hi}]")
        if abs(self.phi_m) + abs(self.phi_0) > PHI_MAX + _BOUND_TOL:
            out.append(
                f"|phi_m| + |phi_0| = {abs(self.phi_m) + abs(self.phi_0):.6g} exceeds phi_max = 5 pi/12 = {PHI_MAX:.6g}"
            )
        if abs(self.psi_m) + abs(self.psi_0) > PSI_MAX + _BOUND_TOL:
            out.append(
                f"|psi_m| + |psi_0| = {abs(self.psi_m) + abs(self.psi_0):.6g} exceeds psi_max = pi/36 = {PSI_MAX:.6g}"
            )
        if not self.symmetric and not out:
            out.extend(self._wing_violations())
        return out

    def _wing_excess(self, **d: float) -> float:
        """Largest amount by which either wing breaks a bound or nonlinear constraint (0 if
        none) with the differences ``d`` replacing this gait's."""
        g = {k: d.get(k, getattr(self, k)) for k in DIFF_NAMES}
        worst = 0.0
        for sg in (0.5, -0.5):
            w = {p: getattr(self, p) + sg * g[k] for k, p in DIFF_OF.items()}
            for p, v in w.items():
                lo, hi = TABLE1_BOUNDS[p]
                worst = max(worst, lo - v, v - hi)
            worst = max(worst, abs(w["phi_m"]) + abs(w["phi_0"]) - PHI_MAX, abs(self.psi_m) + abs(w["psi_0"]) - PSI_MAX)
        return worst

    def difference_range(self, name: str) -> tuple[float, float] | None:
        """The interval of wing difference ``name`` (a :data:`DIFF_NAMES` entry) that keeps both
        wings inside the bounds, the other fields as they are; None when no value does."""
        if name not in DIFF_NAMES:
            raise FlapgymValueError(f"unknown wing difference {name!r}; allowed: {', '.join(DIFF_NAMES)}")
        if self._wing_excess(**{name: 0.0}) > _BOUND_TOL:
            return None  # the excess is convex in each difference: the feasible set is an interval
        ends = []
        for sg in (-1.0, 1.0):
            a, b = 0.0, math.pi
            for _ in range(60):
                m = 0.5 * (a + b)
                a, b = (m, b) if self._wing_excess(**{name: sg * m}) <= 0.0 else (a, m)
            ends.append(sg * a)
        return ends[0], ends[1]

    def _wing_violations(self) -> list[str]:
        """Messages for each wing difference that puts a wing outside the bounds, with the
        interval that would fit given the other fields."""
        out = []
        if self._wing_excess() <= _BOUND_TOL:
            return out
        detail = _wing_detail(self)
        for k in DIFF_NAMES:
            v = getattr(self, k)
            rng = self.difference_range(k)
            if v == 0.0 or rng is None or rng[0] - _BOUND_TOL <= v <= rng[1] + _BOUND_TOL:
                continue
            out.append(f"gait.{k} = {v:.6g} puts a wing outside the Table 1 bounds ({detail}); given "
                       f"{DIFF_OF[k]} = {getattr(self, DIFF_OF[k]):.6g} and the other fields, {k} must lie in "
                       f"[{rng[0]:.6g}, {rng[1]:.6g}]")
        if not out:
            out.append(f"the wing differences {', '.join(f'{k} = {getattr(self, k):.6g}' for k in DIFF_NAMES if getattr(self, k))} "
                       f"together put a wing outside the Table 1 bounds ({detail})")
        return out

    def check(self, f_n: float) -> "Gait":
        """Raise :class:`FlapgymValueError` naming the first violated bound; return self."""
        v = self.violations(f_n)
        if v:
            raise FlapgymValueError(v[0] + ("" if len(v) == 1 else f" (and {len(v) - 1} more)"))
        return self

    def constraint_violation(self, f_n: float) -> float:
        """Largest amount by which a bound or nonlinear constraint is broken (0 if feasible)."""
        worst = 0.0
        for k, (lo, hi) in bounds(f_n).items():
            v = getattr(self, k)
            worst = max(worst, lo - v, v - hi)
        worst = max(worst, abs(self.phi_m) + abs(self.phi_0) - PHI_MAX)
        worst = max(worst, abs(self.psi_m) + abs(self.psi_0) - PSI_MAX)
        if not self.symmetric:
            worst = max(worst, self._wing_excess())
        return max(0.0, worst)

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {k: getattr(self, k) for k in PARAM_NAMES}
        d["v0"] = list(self.v0)
        if self.x_f is not None:
            d["x_f"] = list(self.x_f)
        if self.name:
            d["name"] = self.name
        if self.notes:
            d["notes"] = self.notes
        for k in DIFF_NAMES:  # only when set: a symmetric gait's file keeps the paper's keys
            if getattr(self, k):
                d[k] = getattr(self, k)
        if self.orbit is not None:
            d["orbit"] = self.orbit.to_dict()
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], source: str = "gait") -> "Gait":
        """Build a gait from a mapping with exactly the keys of the gait file format."""
        if not isinstance(d, Mapping):
            raise FlapgymValueError(f"{source}: a gait must be a mapping of parameter names to values")
        unknown = sorted(set(map(str, d)) - set(GAIT_KEYS) - set(OPTIONAL_KEYS))
        if unknown:
            more = f" and {len(unknown) - 3} more" if len(unknown) > 3 else ""
            raise FlapgymValueError(
                f"{source}: unknown key(s) {', '.join(short(k) for k in unknown[:3])}{more}; "
                f"allowed: {_ALLOWED}"
            )
        missing = [k for k in GAIT_KEYS if k not in d]
        if missing:
            more = f" and {len(missing) - 3} more" if len(missing) > 3 else ""
            raise FlapgymValueError(f"{source}: missing key(s) {', '.join(missing[:3])}{more} (a gait needs {_ALLOWED.split(';')[0]})")
        kw = {k: d[k] for k in GAIT_KEYS}
        for k in OPTIONAL_KEYS:
            if k in d:
                kw[k] = d[k]
        for k in ("name", "notes"):
            if k in kw and not isinstance(kw[k], str):
                raise FlapgymValueError(f"{source}: {k} must be a string")
        try:
            return cls(**kw)
        except FlapgymValueError as e:
            raise FlapgymValueError(f"{source}: {e}") from None

    @classmethod
    def from_params(cls, p: np.ndarray, v0: Any = (0.0, 0.0, 0.0), **kw: Any) -> "Gait":
        """Inverse of :meth:`params`."""
        p = np.asarray(p, dtype=float)
        if p.shape != (len(PARAM_NAMES),):
            raise FlapgymValueError(f"gait parameter vector must have shape ({len(PARAM_NAMES)},), got {p.shape}")
        d = dict(zip(PARAM_NAMES, p.tolist()))
        d["psi_N"] = int(round(d["psi_N"]))
        return cls(**d, v0=v0, **kw)


_ALLOWED = ("f, beta, phi_m/K/0, theta_m/C/0/a, psi_m/N/a/0, theta_Bm/B0/Ba, theta_Am/A0/Aa, v0; "
            "optional x_f, name, notes, orbit, dphi_m, dphi_0, dtheta_0, dpsi_0")


def _wing_detail(g: "Gait") -> str:
    """Each wing's split parameters where they break a bound, for an error message."""
    parts = []
    for side in ("right", "left"):
        w = g.wing(side)
        for p, v in w.items():
            lo, hi = TABLE1_BOUNDS[p]
            if not lo - _BOUND_TOL <= v <= hi + _BOUND_TOL:
                parts.append(f"{side} {p} = {v:.6g} outside [{lo:.6g}, {hi:.6g}]")
        if abs(w["phi_m"]) + abs(w["phi_0"]) > PHI_MAX + _BOUND_TOL:
            parts.append(f"{side} |phi_m| + |phi_0| = {abs(w['phi_m']) + abs(w['phi_0']):.6g} > phi_max = {PHI_MAX:.6g}")
        if abs(g.psi_m) + abs(w["psi_0"]) > PSI_MAX + _BOUND_TOL:
            parts.append(f"{side} |psi_m| + |psi_0| = {abs(g.psi_m) + abs(w['psi_0']):.6g} > psi_max = {PSI_MAX:.6g}")
    return "; ".join(parts)

#: thorax rows and eq 14 frames an orbit may name (flapgym.sim.simulate.ModelOptions)
_ORBIT_CHOICES = {"thorax_row": ("paper", "virtual-work"), "body_rate_frame": ("paper", "consistent")}
_ORBIT_KEYS = ("R0", "omega0", "thorax_row", "body_rate_frame", "pitch_0")


@dataclass(frozen=True)
class FreeOrbit:
    """The free-thorax initial state that makes a gait's wingbeat periodic (``flapgym optimize
    --body free``): ``R0`` thorax to inertial (9 numbers, row-major), ``omega0`` (rad/s, thorax
    frame), and the model options it was found with (``thorax_row``, ``body_rate_frame``). The
    gait's v0 is the orbit's initial velocity. In a gait file: the mapping ``orbit:`` with
    ``R0`` (3 rows of 3), ``omega0``, ``thorax_row``, ``body_rate_frame`` and, for the reader,
    ``pitch_0`` (rad, ``atan2(-R_31, R_11)``; derived from R0, not read)."""

    R0: tuple[float, ...]
    omega0: tuple[float, float, float]
    thorax_row: str = "paper"
    body_rate_frame: str = "paper"

    def __post_init__(self) -> None:
        try:
            M = np.asarray(self.R0, dtype=float).reshape(3, 3)
        except (TypeError, ValueError):
            raise FlapgymValueError(f"gait.orbit.R0 must be 3 rows of 3 numbers (a rotation matrix), got {short(self.R0)}") from None
        if not np.all(np.isfinite(M)):
            raise FlapgymValueError("gait.orbit.R0 must be finite")
        err = float(np.abs(M.T @ M - np.eye(3)).max())
        if err > 1e-9 or np.linalg.det(M) < 0:
            raise FlapgymValueError(f"gait.orbit.R0 must be a rotation matrix (|R^T R - I| <= 1e-9, det R = +1), "
                                    f"got |R^T R - I| = {err:.3g}")
        object.__setattr__(self, "R0", tuple(float(a) for a in M.ravel()))
        object.__setattr__(self, "omega0", _vec3("orbit.omega0", self.omega0))
        for k, allowed in _ORBIT_CHOICES.items():
            if getattr(self, k) not in allowed:
                raise FlapgymValueError(f"gait.orbit.{k} must be one of {', '.join(allowed)}, got {short(getattr(self, k))}")

    @property
    def R(self) -> np.ndarray:
        """R0 as a (3, 3) array."""
        return np.asarray(self.R0, dtype=float).reshape(3, 3)

    @property
    def pitch_0(self) -> float:
        """Initial thorax pitch (rad): the elevation of the thorax axis, ``atan2(-R_31, R_11)``."""
        return math.atan2(-self.R0[6], self.R0[0])

    def to_dict(self) -> dict[str, Any]:
        return {"R0": self.R.tolist(), "omega0": list(self.omega0), "thorax_row": self.thorax_row,
                "body_rate_frame": self.body_rate_frame, "pitch_0": self.pitch_0}

    @classmethod
    def from_dict(cls, d: Any) -> "FreeOrbit":
        if not isinstance(d, Mapping):
            raise FlapgymValueError(f"gait.orbit must be a mapping with keys {', '.join(_ORBIT_KEYS)}, got {short(d)}")
        unknown = sorted(set(map(str, d)) - set(_ORBIT_KEYS))
        if unknown or "R0" not in d or "omega0" not in d:
            raise FlapgymValueError(f"gait.orbit needs R0 and omega0 (optional thorax_row, body_rate_frame, pitch_0); "
                                    f"got keys {', '.join(map(str, d))}")
        R0 = d["R0"]
        if isinstance(R0, (list, tuple)) and len(R0) not in (3, 9):
            raise FlapgymValueError(f"gait.orbit.R0 must be 3 rows of 3 numbers, got a list of {len(R0)}")
        return cls(R0=R0, omega0=d["omega0"], thorax_row=d.get("thorax_row", "paper"),
                   body_rate_frame=d.get("body_rate_frame", "paper"))


def _yaml11_hint(v: Any) -> str:
    """Why a number-looking string reached us: YAML 1.1 needs a dot in a float (1.0e6, not 1e6)."""
    if isinstance(v, str):
        try:
            float(v)
        except ValueError:
            return ""
        return " (YAML 1.1 reads exponent numbers without a dot as strings: write 1.0e6, not 1e6)"
    return ""


def _vec3(name: str, v: Any) -> tuple[float, float, float]:
    if isinstance(v, (list, tuple)) and len(v) != 3:  # before converting: a huge list stays cheap
        raise FlapgymValueError(f"gait.{name} must be a list of 3 numbers, got a list of {len(v)}")
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise FlapgymValueError(f"gait.{name} must be a list of 3 numbers, got {short(v)}") from None
    if a.shape != (3,):
        raise FlapgymValueError(f"gait.{name} must be a list of 3 numbers, got {short(v)}")
    if not np.all(np.isfinite(a)):
        raise FlapgymValueError(f"gait.{name} must be finite, got {short(v)}")
    return (float(a[0]), float(a[1]), float(a[2]))


# -- shipped gaits --------------------------------------------------------------------
_DATA = Path(__file__).resolve().parent.parent / "data" / "gaits"
#: the optimizer gaits of ``data/gaits/optimized/<case>.yaml`` load by their name ``<case>-optimized``
_OPT_SUFFIX = "-optimized"


@functools.lru_cache(maxsize=None)
def _gait_names() -> tuple[str, ...]:
    return tuple(sorted(p.stem for p in _DATA.glob("*.yaml")))


def gait_names() -> list[str]:
    """Names of the shipped gaits (paper Table 1 and Table 3)."""
    return list(_gait_names())


def gait_insect(name: str) -> str | None:
    """The insect a shipped gait belongs to (the name's prefix), or None for a file."""
    if name in gait_names():
        return name.split("-", 1)[0]
    return None


def load_gait(name_or_path: str | Path | Gait) -> Gait:
    """A gait by shipped name (e.g. ``monarch-hover``) or from a YAML/JSON file."""
    if isinstance(name_or_path, Gait):
        return name_or_path
    s = str(name_or_path)
    p = Path(s)
    if s in gait_names():
        p = _DATA / f"{s}.yaml"
    elif s.endswith(_OPT_SUFFIX) and (_DATA / "optimized" / f"{s[:-len(_OPT_SUFFIX)]}.yaml").exists():
        p = _DATA / "optimized" / f"{s[:-len(_OPT_SUFFIX)]}.yaml"  # an optimizer gait by its name
    elif not p.exists():
        if looks_like_path(s):
            raise FlapgymValueError(f"cannot read gait file {s!r}: no such file")
        raise FlapgymValueError(f"unknown gait {s!r}: valid names are {gait_names()}, or give a path to a gait YAML/JSON file")
    d = load_mapping_file(p, "gait")
    g = Gait.from_dict(d, source=str(p))
    if not g.name:
        g = g.replace(name=p.stem)
    return g


def check_gait(gait: Gait, insect: Any) -> Gait:
    """Refuse a gait outside the Table 1 bounds for ``insect`` (an :class:`~flapgym.model.insect.Insect`),
    naming the first violated bound; when the frequency is out, also the shipped insects whose
    frequency range holds it (a gait paired with the wrong insect). Returns the gait."""
    v = gait.violations(insect.f_n)
    if not v:
        return gait
    msg = v[0] + ("" if len(v) == 1 else f" (and {len(v) - 1} more)")
    lo, hi = bounds(insect.f_n)["f"]
    if not lo <= gait.f <= hi:
        from flapgym.model.insect import insect_names, load_insect

        fits = [n for n in insect_names() if abs(gait.f / load_insect(n).f_n - 1.0) <= 0.15 + _BOUND_TOL]
        msg += f" for the {getattr(insect, 'name', 'insect')}" + (f"; f fits the {' or the '.join(fits)}: "
                                                                   f"a gait of another insect?" if fits else "")
    raise FlapgymValueError(msg + "; --allow-out-of-bounds (allow_out_of_bounds=True) flies it as an experiment")


def kin_rows(params: np.ndarray, diffs: np.ndarray | None = None) -> np.ndarray:
    """Kinematics arrays of parametric gaits: rows (N, 19) of :data:`PARAM_NAMES` values give
    (N, KIN_LEN); one row (19,) gives (KIN_LEN,). ``diffs`` (N, 4) or (4,): the wing differences
    in :data:`DIFF_NAMES` order (None: zero, a symmetric gait). The one packing of gait parameters."""
    p = np.asarray(params, dtype=float)
    k = np.zeros(p.shape[:-1] + (L.KIN_LEN,))
    k[..., L.K_KIND] = L.KIND_PARAMETRIC
    k[..., L.K_F : L.K_THA_A + 1] = p
    if diffs is not None:
        k[..., L.K_DPHI_M : L.K_DPSI_0 + 1] = diffs
    return k
