"""Ctrl-C or SIGTERM where a build's output folder is being made or swapped.

tests/test_interrupts.py sends SIGINT the moment a build's staging folder appears (it
polls every 5 ms); now and then the signal landed between the folder's mkdir and the
``OutputSet`` knowing of it, and the folder stayed behind (found when that test failed
in session 5). The hold that was meant to cover such windows (the two renames of the
swap) masked the signals in the main thread only; a build has more threads, the kernel
then hands the signal to one of them, and Python runs the handler in the main thread at
once (the ``two threads`` cases send the signal to the other thread, as the kernel
does then; they fail on a mask-only hold).

Each child sends itself the signal from inside the ``os.mkdir`` of the staging folder,
or between the swap's two renames, and then sleeps 50 ms in steps (the GIL changes hands,
so the main thread sees the signal), so the handler gets every chance to run inside
the window: the window must hold it.
"""

from __future__ import annotations

import signal
import subprocess
import sys

import pytest

PRELUDE = """
import os, signal, sys, threading, time
from pathlib import Path
from bopreport.outputs import OutputSet

class Terminated(BaseException):
    pass

def on_term(signum, frame):
    raise Terminated

signal.signal(signal.SIGTERM, on_term)
other = None
if {threads}:  # a build has more threads (the pool's manager, the progress display)
    other = threading.Thread(target=time.sleep, args=(60,), daemon=True)
    other.start()
out = Path(sys.argv[1]) / "case"

def signal_and_run_python():
    if other is None:
        os.kill(os.getpid(), {sig})
    else:  # where the kernel puts a signal the main thread blocks: another thread
        signal.pthread_kill(other.ident, {sig})
    for _ in range(10):  # the GIL changes hands: the main thread sees the signal
        time.sleep(0.005)
"""

AT_MKDIR = """
real_mkdir = os.mkdir

def mkdir_then_signal(path, *args, **kwargs):
    real_mkdir(path, *args, **kwargs)
    if ".staging-" in os.fspath(path):
        signal_and_run_python()

os.mkdir = mkdir_then_signal
try:
    OutputSet(out)
except (KeyboardInterrupt, Terminated) as exc:
    print("stopped by", type(exc).__name__)
else:
    print("not stopped")
os.mkdir = real_mkdir
print("left:", sorted(p.name for p in out.parent.iterdir()))
"""

BETWEEN_RENAMES = """
with OutputSet(out) as files:  # an earlier build's folder
    files.write_text("old.txt", "old")
real_rename = os.rename

def rename_then_signal(src, dst):
    real_rename(src, dst)
    if ".previous-" in os.fspath(dst):  # the old folder is aside, the new not in place
        signal_and_run_python()

try:
    with OutputSet(out) as files:
        files.write_text("new.txt", "new")
        os.rename = rename_then_signal
except (KeyboardInterrupt, Terminated) as exc:
    print("stopped by", type(exc).__name__)
else:
    print("not stopped")
os.rename = real_rename
print("left:", sorted(p.name for p in out.parent.iterdir()))
print("files:", sorted(p.name for p in out.iterdir()) if out.exists() else None)
"""

CASES = [(signal.SIGINT, "KeyboardInterrupt"), (signal.SIGTERM, "Terminated")]
THREADS = pytest.mark.parametrize("threads", [False, True], ids=["one thread", "two threads"])


def _child(body: str, tmp_path, sig, threads) -> str:
    code = PRELUDE.format(sig=int(sig), threads=threads) + body
    proc = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


@THREADS
@pytest.mark.parametrize(("sig", "name"), CASES)
def test_a_signal_at_the_staging_mkdir_leaves_nothing(tmp_path, sig, name, threads):
    out = _child(AT_MKDIR, tmp_path, sig, threads)
    assert f"stopped by {name}" in out, out
    assert "left: []" in out, out


@THREADS
@pytest.mark.parametrize(("sig", "name"), CASES)
def test_a_signal_between_the_two_renames_waits_for_the_second(tmp_path, sig, name, threads):
    """The swap finishes (the new folder in place, no old one aside), then the
    interrupt ends the program: a reader never finds the folder missing."""
    out = _child(BETWEEN_RENAMES, tmp_path, sig, threads)
    assert f"stopped by {name}" in out, out
    assert "left: ['case']" in out, out
    assert "files: ['manifest.json', 'new.txt']" in out, out
