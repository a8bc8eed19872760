"""flapgym optimize holds its --out folder: a second run is refused with the holder's pid."""

import subprocess
import sys
import time

from flapgym.cli import main

HOLD = r"""
import sys, time
from flapgym.cli._checks import FolderLock
with FolderLock(sys.argv[1], "--out", "flapgym optimize"):
    print("held", flush=True)
    time.sleep(120)
"""


def test_second_run_on_same_out_refused_with_pid(tmp_path, capsys):
    out = tmp_path / "run"
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        rc = main(["optimize", "--insect", "monarch", "--task", "hover", "--starts", "1", "--out", str(out)])
        err = capsys.readouterr().err.strip()
        assert rc == 2
        assert f"is in use by another flapgym optimize run (pid {holder.pid})" in err, err
        assert sorted(p.name for p in out.iterdir()) == [".flapgym.lock"]  # the refused run wrote nothing
    finally:
        holder.kill()
        holder.wait()


def test_lock_released_when_holder_killed(tmp_path):
    """kill -9 of the holder leaves no stale lock: the next run takes it."""
    from flapgym.cli._checks import FolderLock

    out = tmp_path / "run"
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "held"
    holder.kill()
    holder.wait()
    t0 = time.monotonic()
    with FolderLock(out):
        assert (out / ".flapgym.lock").read_text().strip() != str(holder.pid)
    assert time.monotonic() - t0 < 5
