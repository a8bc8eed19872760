"""Insect morphology: the frozen :class:`Insect` dataclass and its builders.

Everything here is SI (kg, m) unless a name says otherwise. The monarch is built
from the measured chord table and masses (docs/model.md, Monarch morphology); the hawkmoth, bumblebee and
fruit fly are scaled from the monarch (paper section 4.6; docs/model.md, Other insects).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from flapgym._files import looks_like_path, short
from flapgym.errors import FlapgymValueError
from flapgym.physics.aero import aero_kind

__all__ = [
    "AeroModel",
    "Insect",
    "monarch",
    "scaled_insect",
    "load_insect",
    "insect_names",
    "WING_CENTROIDS",
    "BODY_RATE_FRAMES",
]

#: ``wing_centroid`` options (docs/model.md, Monarch morphology): the paper's halved spanwise centroid, or the plate's own.
WING_CENTROIDS = ("paper", "physical")
#: ``body_rate_frame`` options (docs/model.md, Aerodynamics): eq 14 as printed (``Q_R W``) or frame-consistent (``Q_R^T W``).
BODY_RATE_FRAMES = ("paper", "consistent")

MONARCH_MASS = 3.079e-4  # kg, total
G = 9.81
RHO = 1.225


@dataclass(frozen=True)
class AeroModel:
    """Lift and drag coefficient model: one of the registered kinds
    (:data:`flapgym.physics.aero.AERO_KINDS`) and its parameters.

    ``kind="monarch"``: paper eqs 9-10 (alpha in degrees inside), no further parameters.
    ``kind="sinusoidal"``: ``C_L = C_T sin(2 alpha)``,
    ``C_D = C_D0 cos^2(alpha) + C_Dpi2 sin^2(alpha)`` (paper section 4.6).
    """

    kind: str = "monarch"
    C_T: float = 0.0
    C_D0: float = 0.0
    C_Dpi2: float = 0.0

    def __post_init__(self) -> None:
        aero_kind(self.kind)  # FlapgymValueError naming the registered kinds

    @property
    def code(self) -> int:
        """The model's code in the packed insect (``ins[I_AERO]``)."""
        return aero_kind(self.kind).code

    def coefficients(self, alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """C_L, C_D at angle of attack ``alpha`` (rad, any shape)."""
        alpha = np.asarray(alpha, dtype=float)
        return aero_kind(self.kind).coefficients(alpha, C_T=self.C_T, C_D0=self.C_D0, C_Dpi2=self.C_Dpi2)


def _polyfit(r: np.ndarray, y: np.ndarray, deg: int = 6) -> np.ndarray:
    return np.polyfit(r, y, deg)


@dataclass(frozen=True)
class Insect:
    """Morphology and aerodynamic model of a four-body flapping-wing insect.

    Attributes (SI): masses ``m_B``, ``m_R`` (= ``m_L``), ``m_A``; body and abdomen
    lengths/widths ``h_B, w_B, h_A, w_A``; the right-wing chord polynomials
    ``chord_poly``, ``le_poly``, ``te_poly`` (highest power first) in ``length_unit``
    (metres per unit: 0.01 for cm, 0.001 for mm) and wing length ``l`` (m).
    Derived quantities (``S``, ``J_R``, ``nu_R`` ...) are properties computed from these.
    ``f_n`` is the natural flapping frequency used for the frequency bounds (Hz).
    """

    name: str
    m_B: float
    m_A: float
    m_R: float
    h_B: float
    w_B: float
    h_A: float
    w_A: float
    l: float
    le_poly: tuple[float, ...]
    te_poly: tuple[float, ...]
    length_unit: float
    f_n: float
    aero: AeroModel = field(default_factory=AeroModel)
    chord_poly: tuple[float, ...] | None = None
    notes: str = ""

    def __post_init__(self) -> None:
        for key in ("m_B", "m_A", "m_R", "h_B", "w_B", "h_A", "w_A", "l", "length_unit", "f_n"):
            v = getattr(self, key)
            if not np.isfinite(v) or v <= 0:
                raise FlapgymValueError(f"insect.{key} must be a finite number > 0, got {v!r}")
        for key in ("le_poly", "te_poly"):
            p = getattr(self, key)
            if len(p) < 1 or not np.all(np.isfinite(p)):
                raise FlapgymValueError(f"insect.{key} must be a non-empty list of finite numbers")
        if self.chord_poly is None:
            cp = np.polysub(np.asarray(self.le_poly), np.asarray(self.te_poly))
            object.__setattr__(self, "chord_poly", tuple(float(x) for x in cp))
        object.__setattr__(self, "le_poly", tuple(float(x) for x in self.le_poly))
        object.__setattr__(self, "te_poly", tuple(float(x) for x in self.te_poly))

    # -- geometry -----------------------------------------------------------------
    @property
    def m_L(self) -> float:
        return self.m_R

    @property
    def m(self) -> float:
        """Total mass (kg)."""
        return self.m_B + self.m_A + 2 * self.m_R

    def _poly_si(self, p: tuple[float, ...]) -> np.poly1d:
        """Polynomial in r (m) returning metres, from one in ``length_unit``."""
        u = self.length_unit
        n = len(p) - 1
        return np.poly1d([c * u ** (1 - (n - k)) for k, c in enumerate(p)])

    def chord(self, r: np.ndarray) -> np.ndarray:
        """Whole chord c(r) (m) at span station r (m)."""
        return self._poly_si(self.chord_poly)(np.asarray(r, dtype=float))

    def _integral(self, p: np.poly1d) -> float:
        P = np.polyint(p)
        return float(P(self.l) - P(0.0))

    @property
    def S(self) -> float:
        """Wing area (m^2), the integral of the chord polynomial over [0, l]."""
        return self._integral(self._poly_si(self.chord_poly))

    @property
    def mean_chord(self) -> float:
        return self.S / self.l

    def _le_te(self) -> tuple[np.poly1d, np.poly1d]:
        return self._poly_si(self.le_poly), self._poly_si(self.te_poly)

    @property
    def J_R(self) -> np.ndarray:
        """Right-wing inertia about the root, wing frame (kg m^2), uniform thin plate."""
        le, te = self._le_te()
        r = np.poly1d([1.0, 0.0])
        rho_a = self.m_R / self.S
        Jxx = rho_a * self._integral(r * r * (le - te))
        Jxy = -rho_a * self._integral(r * (le * le - te * te) / 2)
        Jyy = rho_a * self._integral((le ** 3 - te ** 3) / 3)
        return np.array([[Jxx, Jxy, 0.0], [Jxy, Jyy, 0.0], [0.0, 0.0, Jxx + Jyy]])

    @property
    def J_L(self) -> np.ndarray:
        J = self.J_R.copy()
        J[0, 1] = J[1, 0] = -J[0, 1]
        return J

    def nu_R(self, wing_centroid: str = "paper") -> np.ndarray:
        """Right-wing centre of mass in the wing frame (m).

        ``"paper"``: the halved spanwise entry that reproduces the published figures;
        ``"physical"``: the plate's true centroid (docs/model.md, Known issues).
        """
        _check_choice("wing_centroid", wing_centroid, WING_CENTROIDS)
        le, te = self._le_te()
        r = np.poly1d([1.0, 0.0])
        x = self._integral((le * le - te * te) / 2) / self.S
        y = self._integral(r * (le - te)) / self.S
        if wing_centroid == "paper":
            y = y / 2
        return np.array([x, y, 0.0])

    def nu_L(self, wing_centroid: str = "paper") -> np.ndarray:
        n = self.nu_R(wing_centroid)
        n[1] = -n[1]
        return n

    @property
    def mu_R(self) -> np.ndarray:
        return np.array([0.0, self.w_B / 2, 0.0])

    @property
    def mu_L(self) -> np.ndarray:
        return np.array([0.0, -self.w_B / 2, 0.0])

    @property
    def mu_A(self) -> np.ndarray:
        return np.array([-self.h_B / 2, 0.0, 0.0])

    @property
    def nu_A(self) -> np.ndarray:
        return np.array([-self.h_A / 2, 0.0, 0.0])

    @property
    def J_B(self) -> np.ndarray:
        m, w, h = self.m_B, self.w_B, self.h_B
        return np.diag([m * w**2 / 8, m * (w**2 / 16 + h**2 / 12), m * (w**2 / 16 + h**2 / 12)])

    @property
    def J_A(self) -> np.ndarray:
        m, w, h = self.m_A, self.w_A, self.h_A
        return np.diag([m * w**2 / 8, m * (w**2 / 16 + h**2 / 3), m * (w**2 / 16 + h**2 / 3)])

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["le_poly"] = list(self.le_poly)
        d["te_poly"] = list(self.te_poly)
        d["chord_poly"] = list(self.chord_poly or ())
        return d


def _check_choice(name: str, value: str, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise FlapgymValueError(f"{name} must be one of {list(allowed)}, got {value!r}")


# -- builders -----------------------------------------------------------------------
MONARCH_CHORD_TABLE_CM = np.array(
    [
        [0, 0.172, 0.0329, -0.1391],
        [0.4475, 0.6961, 0.2329, -0.4632],
        [0.895, 1.326, 0.3974, -0.9286],
        [1.3425, 1.9723, 0.5329, -1.4394],
        [1.79, 2.6186, 0.6595, -1.9591],
        [2.2375, 3.2319, 0.765, -2.4669],
        [2.685, 3.6628, 0.8822, -2.7806],
        [3.1325, 3.5136, 0.9702, -2.5434],
        [3.58, 3.149, 1.0346, -2.1144],
        [4.0275, 2.6849, 1.0727, -1.6122],
        [4.475, 1.8895, 1.0815, -0.808],
        [4.9225, 1.5414, 1.0845, -0.4569],
        [5.37, 1.2762, 1.0933, -0.1829],
        [5.8175, 0.746, 0.9614, 0.2154],
        [6.0997, 0.3319, 0.7621, 0.4302],
    ]
)


def insect_from_chord_table(
    name: str,
    table: np.ndarray,
    length_unit: float,
    *,
    m_B: float,
    m_A: float,
    m_R: float,
    h_B: float,
    w_B: float,
    h_A: float,
    w_A: float,
    f_n: float,
    aero: AeroModel,
    notes: str = "",
) -> Insect:
    """Build an Insect from a chord table ``[r, c, c_LE, c_TE]`` in ``length_unit``.

    Each column is fitted by a degree-6 least-squares polynomial in r (docs/model.md, Monarch morphology).
    """
    table = np.asarray(table, dtype=float)
    check_chord_table(table, f"insect {name!r}")
    r, c, le, te = table.T
    return Insect(
        name=name,
        m_B=m_B,
        m_A=m_A,
        m_R=m_R,
        h_B=h_B,
        w_B=w_B,
        h_A=h_A,
        w_A=w_A,
        l=float(r[-1]) * length_unit,
        le_poly=tuple(_polyfit(r, le)),
        te_poly=tuple(_polyfit(r, te)),
        chord_poly=tuple(_polyfit(r, c)),
        length_unit=length_unit,
        f_n=f_n,
        aero=aero,
        notes=notes,
    )


def monarch() -> Insect:
    """The monarch butterfly of the paper, from the measured chord table (docs/model.md, Monarch morphology)."""
    return insect_from_chord_table(
        "monarch",
        MONARCH_CHORD_TABLE_CM,
        0.01,
        m_B=1.485e-4,
        m_A=1.092e-4,
        m_R=2.510e-5,
        h_B=1.463e-2,
        w_B=5.680e-3,
        h_A=1.738e-2,
        w_A=3.710e-3,
        f_n=10.2247,
        aero=AeroModel("monarch"),
        notes="Measured monarch morphology (paper supplementary data, docs/model.md, Monarch morphology).",
    )


def scaled_insect(
    name: str,
    *,
    M: float,
    M_w: float,
    R: float,
    mean_chord: float,
    C_T: float,
    C_D0: float,
    C_Dpi2: float,
    f_n: float,
    length_unit: float = 0.01,
) -> Insect:
    """An insect scaled from the monarch by the paper's recipe (docs/model.md, Other insects).

    ``s = (M / m_monarch)^(1/3)`` scales the body and abdomen lengths; the body
    takes 60% and the abdomen 40% of the non-wing mass; the wing is the ellipse
    ``c(r) = 4 c̄/pi sqrt(1 - r^2/R^2)`` sampled at 15 points and fitted in ``length_unit``.
    """
    mon = monarch()
    s = (M / MONARCH_MASS) ** (1.0 / 3.0)
    rr = np.linspace(0.0, R, 15)
    c = 4 * mean_chord / np.pi * np.sqrt(np.clip(1 - rr**2 / R**2, 0.0, None))
    table = np.column_stack([rr, c, c / 2, -c / 2]) / length_unit
    return insect_from_chord_table(
        name,
        table,
        length_unit,
        m_B=0.6 * (M - 2 * M_w),
        m_A=0.4 * (M - 2 * M_w),
        m_R=M_w,
        h_B=mon.h_B * s,
        w_B=mon.w_B * s,
        h_A=mon.h_A * s,
        w_A=mon.w_A * s,
        f_n=f_n,
        aero=AeroModel("sinusoidal", C_T=C_T, C_D0=C_D0, C_Dpi2=C_Dpi2),
        notes="Scaled from the monarch (paper section 4.6, Table 2; docs/model.md, Other insects).",
    )


# -- YAML ---------------------------------------------------------------------------
_DATA = Path(__file__).resolve().parent.parent / "data" / "insects"

_INSECT_KEYS_TABLE = {"name", "kind", "chord_table", "length_unit", "masses", "dimensions", "f_n", "aero", "notes"}
_INSECT_KEYS_SCALED = {"name", "kind", "scaling", "f_n", "aero", "length_unit", "notes"}


def insect_names() -> list[str]:
    """Names of the shipped insects."""
    return list(_insect_names())


@functools.lru_cache(maxsize=None)
def _insect_names() -> tuple[str, ...]:
    return tuple(sorted(p.stem for p in _DATA.glob("*.yaml")))


def _aero_from(d: Mapping[str, Any]) -> AeroModel:
    d = dict(d)
    kind = d.pop("kind", "monarch")
    unknown = set(d) - {"C_T", "C_D0", "C_Dpi2"}
    if unknown:
        raise FlapgymValueError(f"insect.aero: unknown keys {sorted(unknown)}; allowed: kind, C_T, C_D0, C_Dpi2")
    return AeroModel(kind, **{k: float(v) for k, v in d.items()})


#: Plausibility bounds of an insect read from a file (:func:`check_plausible_insect`), like the
#: motion-capture loader's: wide enough for a fruit fly (0.7 mg, 2 mm wings) and a large moth or
#: beetle, narrow enough to catch a unit mistake (grams as kg, mm as m) or a stray digit.
PLAUSIBLE: dict[str, tuple[float, float, str]] = {
    "mass": (1e-7, 0.1, "total mass m_B + m_A + 2 m_R (kg)"),
    "l": (5e-4, 0.3, "wing length l (m)"),
    "aspect_ratio": (1.0, 20.0, "wing aspect ratio l^2 / S"),
    "wing_mass_fraction": (1e-4, 0.3, "wing mass fraction m_R / m"),
    "body_density": (50.0, 3000.0, "body density m_B / (pi/4 w_B^2 h_B) (kg/m^3)"),
    "abdomen_density": (50.0, 3000.0, "abdomen density m_A / (pi/4 w_A^2 h_A) (kg/m^3)"),
    "f_n": (1.0, 1000.0, "natural flapping frequency f_n (Hz)"),
}


def plausibility_figures(ins: Insect) -> dict[str, float]:
    """The figures :data:`PLAUSIBLE` bounds, for ``ins``."""
    return {"mass": ins.m, "l": ins.l, "aspect_ratio": ins.l ** 2 / ins.S, "wing_mass_fraction": ins.m_R / ins.m,
            "body_density": ins.m_B / (math.pi / 4 * ins.w_B ** 2 * ins.h_B),
            "abdomen_density": ins.m_A / (math.pi / 4 * ins.w_A ** 2 * ins.h_A), "f_n": ins.f_n}


def check_plausible_insect(ins: Insect, source: str = "insect") -> Insect:
    """Refuse an insect whose mass, wing, densities or frequency cannot be an insect's
    (:data:`PLAUSIBLE`), naming the figure, its value and the range. Returns ``ins``."""
    for k, v in plausibility_figures(ins).items():
        lo, hi, what = PLAUSIBLE[k]
        if not (math.isfinite(v) and lo <= v <= hi):
            raise FlapgymValueError(f"{source}: {what} = {v:.4g} is not an insect's (plausible: {lo:g} to {hi:g}); "
                                    f"a unit mistake?")
    return ins


def insect_from_dict(d: Mapping[str, Any], source: str = "<dict>", plausible: bool = True) -> Insect:
    """Build an Insect from the shipped YAML schema (see ``flapgym/data/insects``), checked
    for plausibility (:func:`check_plausible_insect`) unless ``plausible=False``."""
    ins = _insect_from_dict(d, source)
    return check_plausible_insect(ins, source) if plausible else ins


def _insect_from_dict(d: Mapping[str, Any], source: str) -> Insect:
    if not isinstance(d, Mapping):
        raise FlapgymValueError(f"{source}: an insect file must be a mapping")
    kind = d.get("kind", "chord_table")
    if "length_unit" in d:  # named as written (a bad one would be reported as the derived insect.l)
        lu = _num(d, "length_unit", source)
        if not (math.isfinite(lu) and lu > 0):
            raise FlapgymValueError(f"{source}: length_unit must be > 0 (metres per table unit: 0.01 for cm), got {lu!r}")
    try:
        if kind == "chord_table":
            unknown = set(d) - _INSECT_KEYS_TABLE
            if unknown:
                raise FlapgymValueError(f"{source}: unknown keys {sorted(unknown)}; allowed: {sorted(_INSECT_KEYS_TABLE)}")
            m, dim = _section(d, "masses", source), _section(d, "dimensions", source)
            return insect_from_chord_table(
                d["name"],
                _chord_table(d["chord_table"], source),
                _num(d, "length_unit", source, 0.01),
                m_B=float(m["m_B"]),
                m_A=float(m["m_A"]),
                m_R=float(m["m_R"]),
                h_B=float(dim["h_B"]),
                w_B=float(dim["w_B"]),
                h_A=float(dim["h_A"]),
                w_A=float(dim["w_A"]),
                f_n=_num(d, "f_n", source),
                aero=_aero_from(_section(d, "aero", source) if "aero" in d else {"kind": "monarch"}),
                notes=str(d.get("notes", "")),
            )
        if kind == "scaled":
            unknown = set(d) - _INSECT_KEYS_SCALED
            if unknown:
                raise FlapgymValueError(f"{source}: unknown keys {sorted(unknown)}; allowed: {sorted(_INSECT_KEYS_SCALED)}")
            sc = _section(d, "scaling", source)
            aero = _aero_from(_section(d, "aero", source))
            return scaled_insect(
                d["name"],
                M=float(sc["M"]),
                M_w=float(sc["M_w"]),
                R=float(sc["R"]),
                mean_chord=float(sc["mean_chord"]),
                C_T=aero.C_T,
                C_D0=aero.C_D0,
                C_Dpi2=aero.C_Dpi2,
                f_n=_num(d, "f_n", source),
                length_unit=_num(d, "length_unit", source, 0.01),
            )
    except KeyError as e:
        raise FlapgymValueError(f"{source}: missing key {e.args[0]!r}") from None
    except (TypeError, ValueError) as e:
        if isinstance(e, FlapgymValueError):
            if str(e).startswith(source):
                raise
            raise FlapgymValueError(f"{source}: {e}") from None
        raise FlapgymValueError(f"{source}: {str(e)[:160]}") from None
    raise FlapgymValueError(f"{source}: insect kind must be 'chord_table' or 'scaled', got {short(kind)}")


_SECTION_KEYS = {
    "masses": "m_B, m_A, m_R (kg)",
    "dimensions": "h_B, w_B, h_A, w_A (m)",
    "scaling": "M, M_w, R, mean_chord",
    "aero": "kind, C_T, C_D0, C_Dpi2",
}


def _num(d: Mapping[str, Any], key: str, source: str, default: float | None = None) -> float:
    v = d.get(key, default) if default is not None else d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        hint = " (YAML 1.1 reads 1e6 without a dot as a string: write 1.0e6)" if isinstance(v, str) else ""
        raise FlapgymValueError(f"{source}: {key} must be a number, got {short(v)}{hint}")
    return float(v)


def _section(d: Mapping[str, Any], key: str, source: str) -> Mapping[str, Any]:
    """``d[key]`` if it is a mapping of numbers (or the aero kind), else a named error."""
    v = d[key]
    if not isinstance(v, Mapping):
        raise FlapgymValueError(f"{source}: {key} must be a mapping with keys {_SECTION_KEYS[key]}, got {short(v)}")
    for k, x in v.items():
        if key == "aero" and k == "kind":
            continue
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise FlapgymValueError(f"{source}: {key}.{k} must be a number, got {short(x)}")
    return v


def _chord_table(v: Any, source: str) -> np.ndarray:
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise FlapgymValueError(f"{source}: chord_table must be rows of 4 numbers [r, c, c_LE, c_TE], got {short(v)}") from None
    check_chord_table(a, source)
    return a


def check_chord_table(table: np.ndarray, source: str = "chord table") -> None:
    """Refuse a chord table ``[r, c, c_LE, c_TE]`` no wing can have, naming the row.

    Stations r start at 0 or above and increase strictly (so the wing length, the last r,
    is > 0); chords are positive (zero allowed at the tip); the leading edge c_LE lies
    ahead of the trailing edge c_TE (c_LE > c_TE, equal allowed where c = 0); and
    c = c_LE - c_TE within 1% of the largest chord.
    """
    t = np.asarray(table, dtype=float)
    if t.ndim != 2 or t.shape[1] != 4 or t.shape[0] < 7:
        raise FlapgymValueError(f"{source}: chord_table must have n >= 7 rows of 4 columns r, c, c_LE, c_TE; got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise FlapgymValueError(f"{source}: chord_table must hold finite numbers")
    r, c, le, te = t.T
    if r[0] < 0 or np.any(np.diff(r) <= 0):
        i = 0 if r[0] < 0 else int(np.flatnonzero(np.diff(r) <= 0)[0]) + 1
        raise FlapgymValueError(f"{source}: chord_table r must start at >= 0 and increase strictly (row {i + 1}: r = {r[i]:g}); "
                                "the last r is the wing length, > 0")
    bad = np.flatnonzero(c < 0) if np.any(c < 0) else np.flatnonzero(c[:-1] <= 0)
    if bad.size:
        i = int(bad[0])
        raise FlapgymValueError(f"{source}: chord_table row {i + 1}: chord c = {c[i]:g} must be > 0 (zero only at the tip)")
    bad = np.flatnonzero((le < te) | ((le == te) & (c > 0)))
    if bad.size:
        i = int(bad[0])
        raise FlapgymValueError(f"{source}: chord_table row {i + 1}: leading edge c_LE = {le[i]:g} must lie ahead of "
                                f"the trailing edge c_TE = {te[i]:g} (c_LE > c_TE)")
    err = np.abs(c - (le - te))
    if np.any(err > 0.01 * np.max(c)):
        i = int(np.argmax(err))
        raise FlapgymValueError(f"{source}: chord_table row {i + 1}: c = {c[i]:g} but c_LE - c_TE = {le[i] - te[i]:g}; "
                                "the chord must equal c_LE - c_TE")


def load_insect(name_or_path: str | Path | Insect) -> Insect:
    """An Insect by shipped name (``monarch``, ``hawkmoth``, ``bumblebee``, ``fruitfly``) or YAML path."""
    if isinstance(name_or_path, Insect):
        return name_or_path
    s = str(name_or_path)
    if s in insect_names():
        return _load_shipped(s)
    return _load_file(s)


@functools.lru_cache(maxsize=None)
def _load_shipped(s: str) -> Insect:
    return _load_file(str(_DATA / f"{s}.yaml"))


def _load_file(s: str) -> Insect:
    from flapgym._files import load_mapping_file

    p = Path(s)
    if looks_like_path(s) and not p.exists():
        raise FlapgymValueError(f"cannot read insect file {s[-100:]!r}: no such file")
    if not (p.suffix in (".yaml", ".yml", ".json") and p.exists()):
        raise FlapgymValueError(
            f"unknown insect {s[-100:]!r}: valid names are {insect_names()}, or give a path to an insect YAML file"
        )
    d = load_mapping_file(p, "insect")
    return insect_from_dict(d, source=str(p))
