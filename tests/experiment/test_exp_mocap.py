"""Marker CSV loading: units, missing markers, and clear errors for bad files (issue 7, must show 4)."""

from __future__ import annotations

import numpy as np
import pytest

from flapgym.errors import FlapgymValueError
from flapgym.experiment.mocap import REQUIRED_MARKERS, default_data_path, load_mocap
from flapgym.experiment.reconstruct import reconstruct


def test_shipped_file_loads_in_metres():
    rec = load_mocap()
    assert rec.n_frames == 99
    assert rec.rate_hz == pytest.approx(200.0)
    assert rec.duration == pytest.approx(0.49)
    assert set(REQUIRED_MARKERS) <= set(rec.markers)
    assert {"LHW1", "RHW1"} <= set(rec.markers)  # kept though unused
    # first row of the file: T1 = (590.142, 608.39, 317.233) mm
    np.testing.assert_allclose(rec["T1"][0], [0.590142, 0.60839, 0.317233])
    assert rec.units["T1"] == "mm"
    assert not any(rec.filled.values())
    assert rec.dropped == (0, 0)


def test_default_path_is_package_data():
    p = default_data_path()
    assert p.is_file()
    assert "flapgym" in p.parts and "data" in p.parts


def test_units_other_than_mm(table, tmp_path):
    t = table()
    for i, c in enumerate(t.header):
        if c.endswith("_mm"):
            t.header[i] = c[:-3] + "_m"
            for r in t.rows:
                if i < len(r) and r[i].strip():
                    r[i] = repr(float(r[i]) / 1000.0)
    rec_m = load_mocap(t.write(tmp_path / "m.csv"))
    rec_mm = load_mocap()
    for k in REQUIRED_MARKERS:
        np.testing.assert_allclose(rec_m[k], rec_mm[k], rtol=0, atol=1e-12)


def test_time_in_milliseconds(table, tmp_path):
    t = table()
    j = t.col("time_s")
    t.header[j] = "time_ms"
    for r in t.rows:
        r[j] = repr(float(r[j]) * 1000.0)
    rec = load_mocap(t.write(tmp_path / "ms.csv"))
    assert rec.duration == pytest.approx(0.49)


def test_missing_marker_column_is_named(table, tmp_path):
    t = table()
    drop = [t.col(f"RW2_{a}_mm") for a in "xyz"]
    t.header = [c for i, c in enumerate(t.header) if i not in drop]
    t.rows = [[c for i, c in enumerate(r) if i not in drop] for r in t.rows]
    with pytest.raises(FlapgymValueError, match=r"missing marker column.*RW2"):
        load_mocap(t.write(tmp_path / "no_rw2.csv"))


def test_missing_axis_is_named(table, tmp_path):
    t = table()
    j = t.col("T2_z_mm")
    t.header[j] = "T2_q_mm"
    with pytest.raises(FlapgymValueError, match=r"T2.*axis.*z"):
        load_mocap(t.write(tmp_path / "no_axis.csv"))


def test_non_numeric_cell_names_line_and_column(table, tmp_path):
    t = table()
    t.rows[10][t.col("A1_y_mm")] = "12x"
    with pytest.raises(FlapgymValueError, match=r"line \d+, column 'A1_y_mm': non-numeric cell '12x'"):
        load_mocap(t.write(tmp_path / "bad_cell.csv"))


def test_bad_unit_is_named(table, tmp_path):
    t = table()
    t.header[t.col("T1_x_mm")] = "T1_x_in"
    with pytest.raises(FlapgymValueError, match=r"T1_x_in.*unit"):
        load_mocap(t.write(tmp_path / "inch.csv"))


def test_no_time_column(table, tmp_path):
    t = table()
    t.header[t.col("time_s")] = "clock"
    with pytest.raises(FlapgymValueError, match="time column"):
        load_mocap(t.write(tmp_path / "no_time.csv"))


def test_times_must_increase(table, tmp_path):
    t = table()
    j = t.col("time_s")
    t.rows[20][j] = t.rows[19][j]
    with pytest.raises(FlapgymValueError, match="increase"):
        load_mocap(t.write(tmp_path / "time.csv"))


def test_short_interior_gap_is_interpolated(table, tmp_path):
    t = table()
    cols = [t.col(f"RW2_{a}_mm") for a in "xyz"]
    for r in (40, 41):
        for j in cols:
            t.rows[r][j] = ""
    rec = load_mocap(t.write(tmp_path / "gap.csv"))
    ref = load_mocap()
    assert rec.filled["RW2"] == 2
    # a wing marker moves ~1 m/s: the cubic fill stays within a few millimetres
    assert np.max(np.abs(rec["RW2"][40:42] - ref["RW2"][40:42])) < 5e-3
    np.testing.assert_array_equal(rec["RW2"][:40], ref["RW2"][:40])


def test_long_gap_is_an_error(table, tmp_path):
    t = table()
    for r in range(30, 36):
        t.rows[r][t.col("LW1_x_mm")] = ""
    with pytest.raises(FlapgymValueError, match=r"marker LW1 is missing for 6 consecutive frames"):
        load_mocap(t.write(tmp_path / "long_gap.csv"))


def test_leading_missing_frames_are_dropped(table, tmp_path):
    t = table()
    for r in range(3):
        for a in "xyz":
            t.rows[r][t.col(f"T1_{a}_mm")] = ""
    rec = load_mocap(t.write(tmp_path / "lead.csv"))
    assert rec.dropped == (3, 0)
    assert rec.n_frames == 96
    assert rec.t[0] == 0.0 and rec.t0 == pytest.approx(0.015)


def test_unused_marker_may_be_missing(table, tmp_path):
    t = table()
    for r in range(30, 60):
        t.rows[r][t.col("LHW1_x_mm")] = ""
    rec = load_mocap(t.write(tmp_path / "hw.csv"))
    assert np.isnan(rec["LHW1"][30:60, 0]).all()


def test_fewer_than_two_wingbeats(table, tmp_path):
    t = table()
    t.rows = t.rows[:30]  # 0.145 s, about 1.5 wingbeats at 10.2 Hz
    with pytest.raises(FlapgymValueError, match=r"covers 1\.\d+ wingbeats.*at least 2"):
        reconstruct(t.write(tmp_path / "short.csv"))


def test_too_few_frames(table, tmp_path):
    t = table()
    t.rows = t.rows[:5]
    with pytest.raises(FlapgymValueError, match="at least 8 frames"):
        load_mocap(t.write(tmp_path / "tiny.csv"))


def test_unreadable_file(tmp_path):
    with pytest.raises(FlapgymValueError, match="cannot read"):
        load_mocap(tmp_path / "nope.csv")


def test_frame_rate_too_low_for_five_harmonics(table, tmp_path):
    t = table()
    t.rows = t.rows[::3]  # 66.7 Hz: cannot resolve the 5th harmonic of 10.2 Hz
    with pytest.raises(FlapgymValueError, match="frame rate .* too low"):
        reconstruct(t.write(tmp_path / "slow.csv"))


def test_data_loss_line_counts_wingbeats(tmp_path):
    """3 leading frames without T1 are dropped, 2 interior frames of RW2 interpolated: said in wingbeats."""
    from flapgym.experiment.mocap import default_data_path
    from flapgym.experiment.reconstruct import data_loss_line, reconstruct

    lines = default_data_path().read_text().splitlines()
    h = next(i for i, ln in enumerate(lines) if ln.startswith("frame,"))
    cols = lines[h].split(",")
    t1 = [cols.index(f"T1_{a}_mm") for a in "xyz"]
    rw2 = [cols.index(f"RW2_{a}_mm") for a in "xyz"]
    for k, idx in ((1, t1), (2, t1), (3, t1), (40, rw2), (41, rw2)):
        cells = lines[h + k].split(",")
        for i in idx:
            cells[i] = ""
        lines[h + k] = ",".join(cells)
    p = tmp_path / "gappy.csv"
    p.write_text("\n".join(lines) + "\n")
    rec = reconstruct(p)
    info = rec.info
    assert info["dropped_frames"] == [3, 0] and info["gap_frames"] == 2
    assert info["wingbeats_dropped"] == pytest.approx(3 * rec.f / 200.0)
    assert info["wingbeats_interpolated"] == pytest.approx(2 * rec.f / 200.0)
    line = data_loss_line(info)
    assert line.startswith("data loss: 3 frame(s) dropped at the ends (3 leading, 0 trailing) = 0.15 wingbeats; "
                           "2 frame(s) with a marker interpolated across a gap = 0.10 wingbeats"), line
