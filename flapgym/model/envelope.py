"""A finished envelope sweep as data: its rows and its gaits (``flapgym envelope``,
docs/envelope.md), and the sweep shipped with flapgym.

It sits in the model layer (like the gait and task loaders) so that a speed task spec
(:func:`flapgym.model.task.speed_task`) can take its reference gaits from the shipped sweep
without importing the optimizer; :mod:`flapgym.baselines.envelope` runs sweeps and re-exports
these names.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from flapgym.errors import FlapgymValueError
from flapgym.model.task import flight_velocity

__all__ = ["Envelope", "GaitSchedule", "load_envelope", "shipped_envelope"]


@dataclass(frozen=True, eq=False)
class GaitSchedule:
    """A sweep's optima as a gain schedule over the commanded speed U (m/s), vectorised.

    ``speeds`` (m,) the feasible sweep speeds in increasing order, ``params`` (m, 19) their
    optima's parameters (``PARAM_NAMES`` order), ``v0`` (m, 3) their initial velocities
    (m/s, NED), ``J`` (m,) their J (eq 19, the sweep's), ``names`` their gait names. Between
    two feasible speeds the gait is linear in U (:meth:`at`); outside the feasible range it
    is clamped to the end gaits. :meth:`Envelope.gait_at` is the one-gait form of the same
    formula."""

    speeds: np.ndarray
    params: np.ndarray
    v0: np.ndarray
    J: np.ndarray
    names: tuple[str, ...]

    def interval(self, U: Any) -> tuple[np.ndarray, np.ndarray]:
        """(i, w) for speeds U (n,): the gait at U is (1 - w) g[i - 1] + w g[i], w in [0, 1]
        (w = 0 exactly at a sweep speed, so there the sweep's optimum bit for bit)."""
        U = np.atleast_1d(np.asarray(U, dtype=float))
        sp = self.speeds
        if sp.size == 1:
            return np.zeros(U.shape, np.intp), np.zeros(U.shape)
        i = np.clip(np.searchsorted(sp, U, side="right"), 1, sp.size - 1)
        w = np.clip((U - sp[i - 1]) / (sp[i] - sp[i - 1]), 0.0, 1.0)
        return i, w

    def at(self, U: Any) -> tuple[np.ndarray, np.ndarray]:
        """The interpolated gaits at speeds U (n,): parameters (n, 19) and v0 (n, 3)."""
        i, w = self.interval(U)
        if self.speeds.size == 1:
            return self.params[i].copy(), self.v0[i].copy()
        a, b = i - 1, i
        wp = w[:, None]
        return (1 - wp) * self.params[a] + wp * self.params[b], (1 - wp) * self.v0[a] + wp * self.v0[b]

    def J_at(self, U: Any, J: np.ndarray | None = None) -> np.ndarray:
        """``J`` (default the sweep's, (m,)) linearly interpolated at speeds U (n,)."""
        J = self.J if J is None else np.asarray(J, dtype=float)
        i, w = self.interval(U)
        if self.speeds.size == 1:
            return J[i].copy()
        return (1 - w) * J[i - 1] + w * J[i]

    def nearest(self, U: Any) -> np.ndarray:
        """Index (n,) of the feasible sweep speed nearest each U (ties to the slower one)."""
        U = np.atleast_1d(np.asarray(U, dtype=float))
        d = np.abs(U[:, None] - self.speeds[None, :])
        return np.argmin(d, axis=1)  # argmin takes the first (slower) of equal distances


@dataclass(frozen=True)
class Envelope:
    """A finished sweep: its rows (see :func:`sweep`) and where its gaits are."""

    rows: tuple[dict[str, Any], ...]
    gait_dir: Any  # a Path or an importlib Traversable
    insect: str = "monarch"

    def feasible(self, abdomen: bool = True) -> list[dict[str, Any]]:
        return sorted((r for r in self.rows if r.get("feasible") and r["abdomen"] == abdomen), key=lambda r: r["speed"])

    def gait(self, row: dict[str, Any]):
        from flapgym.model.gait import Gait

        p = self.gait_dir / f"{row['case']}.yaml"
        from flapgym._files import parse_yaml

        return Gait.from_dict(parse_yaml(p.read_text(), str(p)), source=str(p))

    def gait_at(self, speed: float, abdomen: bool = True, how: str = "interpolate"):
        """The sweep's open-loop gait for a commanded ``speed`` (m/s).

        ``how="nearest"``: the optimum at the nearest feasible speed of the sweep (a lookup;
        ties go to the slower speed). ``how="interpolate"``: the 18 parameters and v0
        linearly interpolated between the optima at the two feasible speeds around ``speed``
        (a gain-scheduled open loop), clamped to the sweep's feasible range. The Table 1 box
        and both nonlinear constraints are convex, so an interpolated gait meets them when its
        two ends do; it is not itself an optimum, nor exactly periodic at ``speed``."""
        from flapgym.model.gait import Gait

        U = flight_velocity(speed, 0.0, names=("speed", "climb_angle"))[0]
        if how not in ("nearest", "interpolate"):
            raise FlapgymValueError(f"how must be 'nearest' or 'interpolate', got {how!r}")
        rows = self.feasible(abdomen)
        if not rows:
            raise FlapgymValueError(f"the sweep has no periodic gait with abdomen={abdomen}")
        sp = np.array([r["speed"] for r in rows])
        if how == "nearest" or U <= sp[0] or U >= sp[-1] or U in sp:
            r = min(rows, key=lambda r: (abs(r["speed"] - U), r["speed"]))
            return self.gait(r)
        P, V = self.schedule(abdomen).at([U])
        i = int(np.searchsorted(sp, U))
        w = (U - sp[i - 1]) / (sp[i] - sp[i - 1])
        p, v0 = P[0], V[0]
        return Gait.from_params(p, v0=tuple(v0.tolist()), x_f=(U / p[0], 0.0, 0.0),
                                name=f"{self.insect}-cruise-{U:g}ms-interpolated" + ("" if abdomen else "-fixed-abdomen"),
                                notes=f"flapgym envelope: interpolated between the optima at {sp[i - 1]:g} and "
                                      f"{sp[i]:g} m/s (weight {w:.4g})")

    def schedule(self, abdomen: bool = True) -> GaitSchedule:
        """The feasible optima of one abdomen setting as a :class:`GaitSchedule` (the gain
        schedule of :meth:`gait_at`, vectorised over commanded speeds)."""
        rows = self.feasible(abdomen)
        if not rows:
            raise FlapgymValueError(f"the sweep has no periodic gait with abdomen={abdomen}")
        gaits = [self.gait(r) for r in rows]
        return GaitSchedule(speeds=np.array([float(r["speed"]) for r in rows]),
                            params=np.stack([g.params() for g in gaits]),
                            v0=np.array([np.asarray(g.v0, dtype=float) for g in gaits]),
                            J=np.array([float(r["J"]) for r in rows]), names=tuple(r["case"] for r in rows))

    def gait_file(self, row: dict[str, Any]) -> str:
        """The path of a row's gait file."""
        return str(self.gait_dir / f"{row['case']}.yaml")

    def nearest(self, speed: float) -> tuple[str, str, float, float] | None:
        """(gait file, fixed-abdomen gait file, J, J fixed) of the sweep's feasible speed nearest ``speed``."""
        a, b = self.feasible(True), self.feasible(False)
        if not a or not b:
            return None
        ra = min(a, key=lambda r: (abs(r["speed"] - speed), r["speed"]))
        rb = min(b, key=lambda r: (abs(r["speed"] - speed), r["speed"]))
        return self.gait_file(ra), self.gait_file(rb), float(ra["J"]), float(rb["J"])


def load_envelope(path: str | Path) -> Envelope:
    """A sweep's output folder (``envelope.json`` and ``gaits/``)."""
    p = Path(path)
    f = p / "envelope.json"
    if not f.exists():
        raise FlapgymValueError(f"{str(p)!r} is not an envelope sweep folder (no envelope.json)")
    d = json.loads(f.read_text())
    return Envelope(rows=tuple(d["rows"]), gait_dir=p / "gaits", insect=d.get("insect", "monarch"))


def shipped_envelope(insect: str = "monarch") -> Envelope | None:
    """The sweep shipped with flapgym (``flapgym/data/envelope/<insect>/``), or None."""
    from importlib import resources

    base = resources.files("flapgym") / "data" / "envelope" / insect
    f = base / "envelope.json"
    if not f.is_file():
        return None
    d = json.loads(f.read_text())
    return Envelope(rows=tuple(d["rows"]), gait_dir=base / "gaits", insect=insect)
