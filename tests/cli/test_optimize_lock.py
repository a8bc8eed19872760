"""flapgym optimize holds its --out folder: a second run is refused with the holder's pid."""

import subprocess
import sys
import time
from pathlib import Path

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
        holder.communicate()


def test_lock_released_when_holder_killed(tmp_path):
    """kill -9 of the holder leaves no stale lock: the next run takes it."""
    from flapgym.cli._checks import FolderLock

    out = tmp_path / "run"
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "held"
    holder.kill()
    holder.communicate()
    t0 = time.monotonic()
    with FolderLock(out):
        assert (out / ".flapgym.lock").read_text().strip() != str(holder.pid)
    assert time.monotonic() - t0 < 5


def _children(pid: int) -> list[int]:
    out = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                stat = (p / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(p.name))
    return out


def _alive(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"  # a zombie has exited


def test_workers_die_with_killed_parent(tmp_path):
    """kill -9 of flapgym optimize: its worker processes exit within seconds (they watch their parent)."""
    import os
    import signal

    p = subprocess.Popen([sys.executable, "-m", "flapgym", "optimize", "--insect", "monarch", "--task", "hover",
                          "--starts", "2", "--workers", "2", "--design", "4", "--maxiter", "50", "--quiet",
                          "--out", str(tmp_path / "run")], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    kids: list[int] = []
    try:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 240 and len(kids) < 2:
            time.sleep(0.5)
            kids = _children(p.pid)
            assert p.poll() is None, "the run ended before its workers started"
        assert len(kids) >= 2, kids
        time.sleep(2.0)  # let the workers reach their initializer
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
        t1 = time.monotonic()
        while time.monotonic() - t1 < 15 and any(_alive(k) for k in kids):
            time.sleep(0.25)
        left = [k for k in kids if _alive(k)]
        assert not left, f"still running after the parent was killed: {left}"
    finally:  # on failure, do not leave the orphans running (they were re-parented: use the recorded pids)
        if p.poll() is None:
            p.kill()
        for k in kids:
            if _alive(k):
                try:
                    os.kill(k, signal.SIGKILL)
                except OSError:
                    pass


def test_budget_message_says_what_was_cut(tmp_path):
    """Never 'exhausted after 8 of 8 starts': the message says which starts the budget cut."""
    from flapgym.baselines.optimizer import OptimizerSettings, optimize

    res = optimize("hawkmoth", "hover", settings=OptimizerSettings(starts=8, n_design=8, maxiter=200, workers=1,
                                                                  budget_s=1.0), out=tmp_path)
    assert res.status in (1, 2)
    if res.status == 1:
        assert res.success and res.message.startswith("time budget exhausted (")
        if res.starts_done < 8:
            assert f"{res.starts_done} of 8 starts finished, {8 - res.starts_done} not begun" in res.message
        else:
            n_cut = sum(r["status"] == "timeout" for r in res.history)
            assert f"all 8 starts ran, {n_cut} of them stopped early" in res.message and n_cut > 0
        assert "the search is incomplete" in res.message


def test_default_workers_are_the_usable_cores():
    """Pinned to one core, the default is 1 worker (os.cpu_count() would say every core of the machine)."""
    code = ("import os; os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]}); "
            "from flapgym.baselines.optimizer import OptimizerSettings; "
            "print(OptimizerSettings().resolved_workers(), os.cpu_count())")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    workers, cpus = map(int, r.stdout.split())
    assert workers == 1, (workers, cpus)
