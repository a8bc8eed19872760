"""Argument checks shared by the subcommands, run before any work starts.

Output paths are checked before a simulation or optimisation begins, so a typo in
``--out`` or ``--plot`` costs nothing: the command exits 2 with one line and writes
nothing. Counts have documented maxima so that a stray zero or extra digits give an
error instead of a MemoryError or a run that never ends.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

from flapgym.errors import FlapgymValueError

__all__ = ["FolderLock", "check_int", "check_float", "check_out_file", "check_out_dir", "MAX_PERIODS", "MAX_SAMPLES",
           "MAX_SAMPLE_POINTS"]

# the simulator's own limits (flapgym.sim.simulate), which the CLI checks before any work
from flapgym.sim.limits import MAX_PERIODS, MAX_SAMPLE_POINTS, MAX_SAMPLES  # noqa: E402


def check_int(flag: str, value: int | None, lo: int, hi: int) -> None:
    """Refuse an integer flag outside [lo, hi], naming the flag and the range."""
    if value is not None and not lo <= value <= hi:
        raise FlapgymValueError(f"{flag} must be an integer in [{lo}, {hi}], got {value}")


def check_float(flag: str, value: float | None, lo: float, hi: float, *, lo_open: bool = False) -> None:
    """Refuse a number outside [lo, hi] (or (lo, hi] with ``lo_open``), NaN and inf."""
    if value is None:
        return
    ok = math.isfinite(value) and (value > lo if lo_open else value >= lo) and value <= hi
    if not ok:
        raise FlapgymValueError(f"{flag} must be a number in {'(' if lo_open else '['}{lo:g}, {hi:g}], got {value}")


def _writable_ancestor(flag: str, path: Path, shown: Path | None = None) -> None:
    """The nearest existing ancestor of ``path`` must be a writable directory (errors name ``shown``)."""
    p = path.absolute().parent
    is_dir, path = shown is not None, shown or path
    while not p.exists():
        p = p.parent
    if not p.is_dir():
        raise FlapgymValueError(f"{flag} {str(path)!r}: {str(p)!r} is a file, so the folder cannot be made")
    _probe(flag, path, p, is_dir)


def _probe(flag: str, path: Path, folder: Path, is_dir: bool = True) -> None:
    """Create and remove a temporary file in ``folder`` (permission bits do not bind root; /proc is not writable)."""
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".flapgym-write-test-")
    except OSError as e:
        what = " is not a writable directory:" if is_dir else ":"
        raise FlapgymValueError(f"{flag} {str(path)!r}{what} cannot write in {str(folder)!r}: {e.strerror or e}") from None
    os.close(fd)
    os.unlink(tmp)


def check_out_file(flag: str, path: Path | None, suffixes: tuple[str, ...] | None = None,
                   default_name: str | None = None) -> Path | None:
    """Check an output file before the work; returns the file that will be written.

    An existing directory is refused, unless ``default_name`` is given: then the file
    is written inside it under that name (and the returned path says so).
    """
    if path is None:
        return None
    path = Path(path)
    if path.is_dir():
        if default_name is None:
            raise FlapgymValueError(f"{flag} {str(path)!r} is a directory; give a file name")
        path = path / default_name
    if suffixes is not None and path.suffix not in suffixes:
        raise FlapgymValueError(f"{flag} must end in {' or '.join(suffixes)}, got {path.name!r}")
    if path.is_dir():
        raise FlapgymValueError(f"{flag} {str(path)!r} is a directory; give a file name")
    if path.exists():
        try:
            with open(path, "ab"):
                pass
        except OSError as e:
            raise FlapgymValueError(f"{flag} {str(path)!r} exists and cannot be written: {e.strerror or e}") from None
    _writable_ancestor(flag, path)
    return path


def check_out_dir(flag: str, path: Path | str | None) -> Path | None:
    """Check an output folder before the work: an existing folder must be writable, a new one makeable."""
    if path is None:
        return None
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise FlapgymValueError(f"{flag} {str(path)!r} exists and is not a directory")
        _probe(flag, path, path)
        return path
    _writable_ancestor(flag, path / "x", shown=path)
    return path


class FolderLock:
    """An exclusive lock on an output folder for the life of a run (``DIR/.flapgym.lock``).

    A second run on the same folder is refused with the holder's pid. The lock is an
    ``flock`` on the file, so the kernel drops it when the holder dies (even by ``kill -9``):
    there is no stale lock to clean up.
    """

    NAME = ".flapgym.lock"

    def __init__(self, folder: Path | str, flag: str = "--out", command: str = "flapgym") -> None:
        self.folder, self.flag, self.command = Path(folder), flag, command
        self._fd: int | None = None

    def _take(self, fd: int) -> None:
        import fcntl

        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 64, 0).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            raise FlapgymValueError(
                f"{self.flag} {str(self.folder)!r} is in use by another {self.command} run (pid {holder}); "
                f"wait for it to finish or choose another {self.flag}"
            ) from None

    def check_free(self) -> None:
        """Refuse now, as ``with`` would, if another run holds the folder; writes nothing
        (for checks that must see the folder unchanged before the lock is taken)."""
        try:
            fd = os.open(self.folder / self.NAME, os.O_RDONLY)
        except OSError:
            return  # no lock file: no run has held the folder
        self._take(fd)
        os.close(fd)

    def __enter__(self) -> "FolderLock":
        self.folder.mkdir(parents=True, exist_ok=True)
        path = self.folder / self.NAME
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        self._take(fd)
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._fd = fd
        return self

    def __exit__(self, *exc) -> None:
        if self._fd is not None:
            os.close(self._fd)  # releases the flock
            self._fd = None
