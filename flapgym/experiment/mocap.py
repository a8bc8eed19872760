"""Motion-capture marker files: loading, units, missing markers.

File format (full description with marker placement in ``docs/experiment.md``):

- Comma-separated text. Lines starting with ``#`` are comments. The first other line is
  the header.
- A time column ``time_s`` (seconds) or ``time_ms`` (milliseconds), strictly increasing.
  Other columns without a marker suffix (e.g. ``frame``) are ignored.
- Marker columns ``<MARKER>_<axis>_<unit>``: axis ``x``, ``y`` or ``z`` of the capture
  volume frame (any right-handed frame with ``z`` up, the VICON convention), unit ``mm``,
  ``cm`` or ``m``. All three axes of a marker must be present and share one unit.
- Required markers (:data:`REQUIRED_MARKERS`): ``T1``, ``T2`` (thorax, T1 toward the head),
  ``A1``, ``A2`` (abdomen), ``RW1``-``RW3`` and ``LW1``-``LW3`` (right and left forewing).
  Others (``RHW1``, ``LHW1`` on the hindwings, or anything else) are loaded and kept but
  not used by the reconstruction.
- An empty cell (or ``nan``) is a marker not seen in that frame; a marker missing on any
  axis is missing in that frame. Interior gaps of at most ``max_gap`` frames are filled
  by cubic interpolation in time; frames at the start or end where a required marker is
  missing are dropped; a longer interior gap is an error naming the marker and frames.
  Any other non-numeric cell is an error naming its line and column; so is a row with
  fewer or more cells than the header (a file cut mid-line ends in one).
- Plausibility (:func:`check_plausible`): marker spread and thorax speed must be an
  insect's, which catches mislabelled length and time units; and a cell more than
  :data:`OUTLIER_MADS` median absolute deviations from its marker's track (the column's
  median; the deviation at least :data:`MIN_MAD_M`) is a glitch, refused with its line and
  column unless ``allow_outliers`` (then kept and listed in ``MocapRecord.outliers``).
- A UTF-8 byte-order mark is skipped; a file separated by ``;`` or tabs instead of commas
  is read with the separator its header uses.

Positions come out in metres, in the capture frame (:mod:`flapgym.experiment.reconstruct`
turns them into NED).
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from flapgym.errors import FlapgymValueError

__all__ = [
    "MocapRecord",
    "load_mocap",
    "default_data_path",
    "REQUIRED_MARKERS",
    "WING_MARKERS",
    "UNITS",
    "DEFAULT_MAX_GAP",
    "check_plausible",
]

#: Markers the reconstruction needs.
REQUIRED_MARKERS: tuple[str, ...] = ("T1", "T2", "A1", "A2", "RW1", "RW2", "RW3", "LW1", "LW2", "LW3")
#: Forewing markers of each side, in the order of the file format.
WING_MARKERS: dict[str, tuple[str, ...]] = {"R": ("RW1", "RW2", "RW3"), "L": ("LW1", "LW2", "LW3")}
#: Length units of marker columns, metres per unit.
UNITS: dict[str, float] = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
#: Longest interior gap (frames) filled by interpolation.
DEFAULT_MAX_GAP = 3
_MIN_FRAMES = 8
#: Plausible median distance (m) of the farthest required marker from the thorax midpoint.
SPREAD_RANGE_M = (1e-3, 0.3)
#: Fastest plausible median thorax speed (m/s).
MAX_SPEED_MPS = 20.0
#: A cell this many median absolute deviations from its column's median is a glitch.
OUTLIER_MADS = 10.0
#: Smallest deviation (m) used as a column's MAD (a marker at rest has a MAD near zero).
MIN_MAD_M = 1e-3

_COL = re.compile(r"^(?P<marker>[A-Za-z][A-Za-z0-9]*)_(?P<axis>[xyz])_(?P<unit>mm|cm|m)$")
_MISSING = {"", "nan", "NaN", "NAN", "na", "NA", "n/a", "N/A"}


def default_data_path() -> Path:
    """The shipped trial: a freely flying monarch, 12 markers at 200 Hz (paper section 2.4)."""
    return Path(__file__).resolve().parent.parent / "data" / "experiment" / "monarch_vicon_trial196.csv"


@dataclass(frozen=True, eq=False)
class MocapRecord:
    """Marker trajectories of one capture.

    ``t`` (n,) seconds from the first kept frame; ``markers`` maps a marker name to an
    (n, 3) array of positions in metres in the capture frame (z up). ``filled`` counts,
    per marker, the frames filled by interpolation; ``dropped`` the frames dropped at the
    start and end because a required marker was missing; ``gap_frames`` the kept frames in
    which some required marker was filled by interpolation; ``t0`` the original time of the
    first kept frame (s); ``source`` the file; ``units`` the unit each marker was given in.
    """

    t: np.ndarray
    markers: dict[str, np.ndarray]
    source: str = ""
    t0: float = 0.0
    filled: dict[str, int] = field(default_factory=dict)
    dropped: tuple[int, int] = (0, 0)
    units: dict[str, str] = field(default_factory=dict)
    gap_frames: int = 0
    outliers: tuple[str, ...] = ()

    @property
    def n_frames(self) -> int:
        return int(self.t.shape[0])

    @property
    def duration(self) -> float:
        """Time from the first to the last frame (s)."""
        return float(self.t[-1] - self.t[0])

    @property
    def rate_hz(self) -> float:
        """Mean frame rate (Hz)."""
        return (self.n_frames - 1) / self.duration

    def __getitem__(self, marker: str) -> np.ndarray:
        return self.markers[marker]

    def summary(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "frames": self.n_frames,
            "duration_s": self.duration,
            "rate_hz": self.rate_hz,
            "markers": sorted(self.markers),
            "filled_frames": {k: v for k, v in self.filled.items() if v},
            "dropped_frames": list(self.dropped),
            "outliers": list(self.outliers),
            "gap_frames": self.gap_frames,
        }


def _parse_float(cell: str, line: int, column: str, source: str) -> float:
    s = cell.strip()
    if s in _MISSING:
        return math.nan
    try:
        v = float(s)
    except ValueError:
        raise FlapgymValueError(
            f"{source}: line {line}, column {column!r}: non-numeric cell {cell!r} "
            "(marker positions and times must be numbers; leave the cell empty for a marker not seen)"
        ) from None
    if math.isinf(v):
        raise FlapgymValueError(f"{source}: line {line}, column {column!r}: infinite value {cell!r}")
    return v


def _read_rows(path: Path) -> tuple[list[str], list[tuple[int, list[str]]]]:
    from flapgym._files import MAX_CSV_BYTES, read_text

    text = read_text(path, "motion-capture", MAX_CSV_BYTES)
    text = text[1:] if text.startswith("\ufeff") else text  # a byte-order mark (spreadsheet exports)
    head = next((ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")), "")
    sep = "," if "," in head else next((c for c in (";", "\t") if c in head), ",")
    header: list[str] | None = None
    rows: list[tuple[int, list[str]]] = []
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=sep)
    try:
        for row in reader:
            i = reader.line_num
            if not row or (row[0].lstrip().startswith("#")) or all(not c.strip() for c in row):
                continue
            if header is None:
                header = [c.strip() for c in row]
            else:
                rows.append((i, row))
    except csv.Error as e:
        raise FlapgymValueError(f"{path}: line {reader.line_num}: not a CSV row ({e})") from None
    if header is None:
        raise FlapgymValueError(f"{path}: no header line (expected time_s and <MARKER>_<axis>_<unit> columns)")
    cut = bool(text) and not text.endswith(("\n", "\r"))
    for k, (line, row) in enumerate(rows):
        if len(row) != len(header):
            why = " (the file ends mid-line: cut short?)" if cut and k == len(rows) - 1 else ""
            raise FlapgymValueError(
                f"{path}: line {line} has {len(row)} of the header's {len(header)} cells{why}; every row needs "
                "every column (leave a cell empty for a marker not seen)"
            )
    return header, rows


def _fill_gaps(name: str, t: np.ndarray, p: np.ndarray, max_gap: int, source: str) -> tuple[np.ndarray, int]:
    """Fill interior NaN runs of at most ``max_gap`` frames by cubic interpolation in time."""
    miss = np.isnan(p).any(axis=1)
    if not miss.any():
        return p, 0
    ok = ~miss
    idx = np.flatnonzero(ok)
    if idx.size < 4:
        raise FlapgymValueError(f"{source}: marker {name} is seen in only {idx.size} frame(s); need at least 4")
    # runs of missing frames
    n = len(t)
    k = 0
    while k < n:
        if miss[k]:
            j = k
            while j < n and miss[j]:
                j += 1
            interior = k > 0 and j < n
            if interior and j - k > max_gap:
                raise FlapgymValueError(
                    f"{source}: marker {name} is missing for {j - k} consecutive frames "
                    f"(rows {k + 1}-{j} of the data, t = {t[k]:.4g}-{t[j - 1]:.4g} s); at most {max_gap} "
                    "can be filled by interpolation (raise max_gap, or trim the record)"
                )
            k = j
        else:
            k += 1
    from scipy.interpolate import CubicSpline

    out = p.copy()
    cs = CubicSpline(t[idx], p[idx], axis=0)
    lo, hi = idx[0], idx[-1]
    inner = miss.copy()
    inner[:lo] = False
    inner[hi + 1 :] = False
    out[inner] = cs(t[inner])
    return out, int(inner.sum())


def check_plausible(t: np.ndarray, markers: dict[str, np.ndarray], source: str, tcol: str = "time_s",
                    units: dict[str, str] | None = None, required: tuple[str, ...] = REQUIRED_MARKERS) -> None:
    """Refuse a capture whose length or time units cannot be an insect's.

    The markers' spread (median over frames of the largest distance of a required marker
    from the thorax midpoint, about half the wing span) must lie in
    [:data:`SPREAD_RANGE_M`], and the thorax's median speed must be at most
    :data:`MAX_SPEED_MPS`. A file in millimetres labelled ``_m`` fails the first, one in
    seconds labelled ``time_ms`` the second.
    """
    root = 0.5 * (markers["T1"] + markers["T2"]) if "T1" in markers and "T2" in markers else None
    if root is None:
        return
    u = sorted(set((units or {}).values())) or ["m"]
    d = np.nanmax(np.stack([np.linalg.norm(markers[m] - root, axis=1) for m in required if m in markers]), axis=0)
    spread = float(np.nanmedian(d))
    lo, hi = SPREAD_RANGE_M
    if not lo <= spread <= hi:
        raise FlapgymValueError(
            f"{source}: markers lie {spread:.4g} m from the thorax (median), not an insect's "
            f"{lo * 1e3:g} mm to {hi * 1e2:g} cm: are the columns labelled _{'/_'.join(u)} really in {'/'.join(u)}?"
        )
    v = np.linalg.norm(np.diff(root, axis=0), axis=1) / np.diff(t)
    speed = float(np.nanmedian(v))
    if speed > MAX_SPEED_MPS:
        raise FlapgymValueError(
            f"{source}: the thorax moves at {speed:.4g} m/s (median), faster than any insect "
            f"(at most {MAX_SPEED_MPS:g} m/s): is {tcol} really in {'seconds' if tcol == 'time_s' else 'milliseconds'}?"
        )


def load_mocap(
    path: str | Path | None = None,
    *,
    max_gap: int = DEFAULT_MAX_GAP,
    required: tuple[str, ...] = REQUIRED_MARKERS,
    allow_outliers: bool = False,
) -> MocapRecord:
    """Load a marker CSV (default: the shipped monarch trial 196). See the module docstring.

    Raises :class:`~flapgym.errors.FlapgymValueError` naming the problem for a missing
    required marker column, a non-numeric cell, a bad unit, times that do not increase,
    a marker gap longer than ``max_gap`` frames, or too few frames.
    """
    p = default_data_path() if path is None else Path(path)
    source = str(p)
    header, rows = _read_rows(p)
    if len(set(header)) != len(header):
        dup = sorted({c for c in header if header.count(c) > 1})
        raise FlapgymValueError(f"{source}: duplicate column(s) {dup}")
    col = {c: i for i, c in enumerate(header)}
    if "time_s" in col:
        tcol, tscale = "time_s", 1.0
    elif "time_ms" in col:
        tcol, tscale = "time_ms", 1e-3
    else:
        raise FlapgymValueError(f"{source}: no time column: expected 'time_s' (seconds) or 'time_ms' (milliseconds)")
    # marker columns
    found: dict[str, dict[str, tuple[int, str]]] = {}
    for c, i in col.items():
        m = _COL.match(c)
        if m:
            found.setdefault(m["marker"], {})[m["axis"]] = (i, m["unit"])
        elif re.match(r"^[A-Za-z][A-Za-z0-9]*_[xyz]_", c):
            raise FlapgymValueError(f"{source}: column {c!r}: unknown length unit (allowed: {sorted(UNITS)})")
    missing = [mk for mk in required if mk not in found]
    if missing:
        raise FlapgymValueError(
            f"{source}: missing marker column(s) for {missing}: each marker needs the columns "
            f"<MARKER>_x_<unit>, <MARKER>_y_<unit>, <MARKER>_z_<unit> (unit mm, cm or m)"
        )
    units: dict[str, str] = {}
    for mk, axes in found.items():
        lacking = [a for a in "xyz" if a not in axes]
        if lacking:
            raise FlapgymValueError(f"{source}: marker {mk} has no column for axis {lacking} (need {mk}_x_, {mk}_y_, {mk}_z_)")
        us = {axes[a][1] for a in "xyz"}
        if len(us) != 1:
            raise FlapgymValueError(f"{source}: marker {mk} mixes units {sorted(us)} across its axes")
        units[mk] = us.pop()
    if len(rows) < _MIN_FRAMES:
        raise FlapgymValueError(f"{source}: only {len(rows)} data row(s); need at least {_MIN_FRAMES} frames")
    n = len(rows)
    t = np.empty(n)
    data = {mk: np.empty((n, 3)) for mk in found}
    for r, (line, row) in enumerate(rows):
        cell = row.__getitem__
        t[r] = _parse_float(cell(col[tcol]), line, tcol, source) * tscale
        if math.isnan(t[r]):
            raise FlapgymValueError(f"{source}: line {line}: empty time cell {tcol!r}")
        for mk, axes in found.items():
            for a_i, a in enumerate("xyz"):
                i, u = axes[a]
                data[mk][r, a_i] = _parse_float(cell(i), line, header[i], source) * UNITS[u]
    outliers = find_outliers(data, found, header, rows, source)
    if outliers and not allow_outliers:
        more = f" (and {len(outliers) - 1} more)" if len(outliers) > 1 else ""
        raise FlapgymValueError(f"{source}: {outliers[0]}{more}: a glitch? fix the cell (or leave it empty), or "
                                f"allow_outliers=True (--allow-outliers) keeps it")
    dt = np.diff(t)
    if np.any(dt <= 0):
        k = int(np.flatnonzero(dt <= 0)[0])
        raise FlapgymValueError(
            f"{source}: times must increase strictly; line {rows[k + 1][0]} has {tcol} = {t[k + 1] / tscale:g} "
            f"after {t[k] / tscale:g}"
        )
    # drop leading/trailing frames where a required marker is missing
    seen = np.ones(n, dtype=bool)
    for mk in required:
        seen &= ~np.isnan(data[mk]).any(axis=1)
    if not seen.any():
        raise FlapgymValueError(f"{source}: no frame has all required markers {list(required)}")
    first, last = int(np.flatnonzero(seen)[0]), int(np.flatnonzero(seen)[-1])
    keep = slice(first, last + 1)
    t = t[keep]
    if t.shape[0] < _MIN_FRAMES:
        raise FlapgymValueError(
            f"{source}: only {t.shape[0]} frames remain with all required markers seen; need at least {_MIN_FRAMES}"
        )
    filled: dict[str, int] = {}
    markers: dict[str, np.ndarray] = {}
    gap = np.zeros(t.shape[0], dtype=bool)
    for mk in found:
        pk = data[mk][keep]
        if mk in required:
            gap |= np.isnan(pk).any(axis=1)
            pk, filled[mk] = _fill_gaps(mk, t, pk, max_gap, source)
        else:
            filled[mk] = 0
        markers[mk] = pk
    check_plausible(t, markers, source, tcol, units, required)
    t0 = float(t[0])
    return MocapRecord(
        t=t - t0,
        markers=markers,
        source=source,
        t0=t0,
        filled=filled,
        dropped=(first, n - 1 - last),
        units=units,
        gap_frames=int(gap.sum()),
        outliers=tuple(outliers),
    )


def find_outliers(data: dict[str, np.ndarray], found: dict[str, dict[str, tuple[int, str]]], header: list[str],
                  rows: list[tuple[int, list[str]]], source: str = "") -> list[str]:
    """Cells more than :data:`OUTLIER_MADS` MADs (at least :data:`MIN_MAD_M` m) from their
    column's median, as "line L, column C: value V is N MADs from the marker's track"."""
    out = []
    for mk, axes in found.items():
        for a_i, a in enumerate("xyz"):
            x = data[mk][:, a_i]
            ok = np.isfinite(x)
            if ok.sum() < 4:
                continue
            med = float(np.median(x[ok]))
            mad = max(float(np.median(np.abs(x[ok] - med))), MIN_MAD_M)
            with np.errstate(invalid="ignore", over="ignore"):
                far = np.flatnonzero(ok & (np.abs(x - med) > OUTLIER_MADS * mad))
            for r in far:
                i = axes[a][0]
                out.append(f"line {rows[r][0]}, column {header[i]!r}: {rows[r][1][i].strip()} is "
                           f"{abs(x[r] - med) / mad:.3g} MADs from the marker's track (median {med:.4g} m)")
    return out
