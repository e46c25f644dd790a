"""Ctrl-C at the instant a build's staging folder is made leaves no staging folder.

tests/test_interrupts.py sends SIGINT the moment the folder appears (it polls every 5 ms);
now and then the signal landed between the folder's mkdir and the ``OutputSet`` knowing
of it, and the folder stayed behind (found when that test failed in session 5). Here
the child sends itself SIGINT from inside ``os.mkdir`` of the staging folder, so the
race is hit every time: the set must discard the folder and let the interrupt through.
SIGTERM (the CLI turns it into an exception too) is held off the same way.
"""

from __future__ import annotations

import signal
import subprocess
import sys

import pytest

CHILD = """
import os, signal, sys
from pathlib import Path
from bopreport.outputs import OutputSet

class Terminated(BaseException):
    pass

def on_term(signum, frame):
    raise Terminated

signal.signal(signal.SIGTERM, on_term)
out = Path(sys.argv[1]) / "case"
real_mkdir = os.mkdir

def mkdir_then_signal(path, *args, **kwargs):
    real_mkdir(path, *args, **kwargs)
    if ".staging-" in os.fspath(path):
        os.kill(os.getpid(), {sig})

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


@pytest.mark.parametrize(
    ("sig", "name"), [(signal.SIGINT, "KeyboardInterrupt"), (signal.SIGTERM, "Terminated")]
)
def test_a_signal_at_the_staging_mkdir_leaves_nothing(tmp_path, sig, name):
    code = CHILD.format(sig=int(sig))
    proc = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert f"stopped by {name}" in proc.stdout, proc.stdout
    assert "left: []" in proc.stdout, proc.stdout
