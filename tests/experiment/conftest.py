"""Shared fixtures for the live-monarch reconstruction tests (issue 7)."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import pytest

from flapgym.experiment.mocap import default_data_path


class CsvTable:
    """The shipped capture as comment lines, header cells and data rows, for making bad variants."""

    def __init__(self, text: str):
        lines = text.splitlines()
        self.comments = [ln for ln in lines if ln.startswith("#")]
        body = [ln for ln in lines if ln and not ln.startswith("#")]
        self.header = body[0].split(",")
        self.rows = [ln.split(",") for ln in body[1:]]

    def col(self, name: str) -> int:
        return self.header.index(name)

    def text(self) -> str:
        return "\n".join(self.comments + [",".join(self.header)] + [",".join(r) for r in self.rows]) + "\n"

    def write(self, path: Path) -> Path:
        path.write_text(self.text())
        return path


@pytest.fixture(scope="session")
def shipped_text() -> str:
    return default_data_path().read_text()


@pytest.fixture
def table(shipped_text: str) -> Callable[[], CsvTable]:
    """A fresh editable copy of the shipped capture."""
    return lambda: CsvTable(shipped_text)


@pytest.fixture(scope="session")
def shipped_reconstruction():
    from flapgym.experiment.reconstruct import reconstruct

    return reconstruct()
