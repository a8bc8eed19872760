"""flapgym reproduce's envelope section: the shipped sweep, its gaits' periodicity re-checked."""

from __future__ import annotations

from flapgym.report.reproduce import SECTIONS, reproduce


def test_quick_envelope_section_rechecks_the_shipped_gaits(tmp_path):
    assert "envelope" in dict(SECTIONS)
    r = reproduce(tmp_path / "report", only=["envelope"], progress=False)
    d = r["sections"]["envelope"]
    assert d["included"] and d["quick"]
    chk = d["rechecked"]
    assert len(chk) == 4 and {c["abdomen"] for c in chk} == {True, False}
    assert all(c["periodic"] and c["orbit_residual"] <= 1e-8 for c in chk)
    md = (tmp_path / "report" / "report.md").read_text()
    assert "## The flight envelope" in md and "quick run" in md
    assert "minimum power at U =" in md and "maximum range" in md
    if r["figures"]["envelope"]:
        assert (tmp_path / "report" / "envelope.png").stat().st_size > 10_000
