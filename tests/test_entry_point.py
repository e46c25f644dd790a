"""The console script's entry point: a Ctrl-C while the CLI is still being imported.

docs/contract.md: an interrupt exits 130 with one line and no traceback. The CLI's handler
exists only once ``bopreport.cli`` is imported (a second or more), so the entry point
(``bopreport.__main__:run``) guards that import. The child process below sends itself a
real SIGINT in the middle of the import (when click is being imported), so the test does
not depend on timing; the unguarded import, run the same way, shows what the user saw
before: a traceback.
"""

from __future__ import annotations

import subprocess
import sys
from importlib.metadata import entry_points

import pytest

from bopreport import __main__ as entry

CHILD = """
import os, signal, sys

class SigintDuringImport:
    def find_spec(self, name, path=None, target=None):
        if name == "click":
            os.kill(os.getpid(), signal.SIGINT)
        return None

sys.meta_path.insert(0, SigintDuringImport())
sys.argv = ["bopreport", "--version"]
{call}
"""


def _child(call: str) -> subprocess.CompletedProcess:
    code = CHILD.format(call=call)
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )


def test_the_console_script_is_the_guarded_entry_point():
    (script,) = [e for e in entry_points(group="console_scripts") if e.name == "bopreport"]
    assert script.value == "bopreport.__main__:run"


def test_ctrl_c_during_the_import_exits_130_with_one_line():
    proc = _child("from bopreport.__main__ import run\nrun()")
    assert proc.returncode == 130, (proc.returncode, proc.stderr)
    assert proc.stderr == "interrupted: nothing was written\n"
    assert proc.stdout == ""


def test_the_unguarded_import_shows_a_traceback():
    """Without the guard the same signal is a traceback and a death by SIGINT: the
    child really is interrupted inside the import, so the test above can fail."""
    proc = _child("from bopreport.cli import main\nmain()")
    assert proc.returncode != 130
    assert "Traceback" in proc.stderr and "KeyboardInterrupt" in proc.stderr


def test_the_guard_uses_the_clis_words_and_code(monkeypatch, capsys):
    """The entry point's line and code are the CLI handler's (it cannot import them:
    it runs before the CLI is imported)."""
    from bopreport.cli import console

    assert entry.EXIT_INTERRUPTED == console.EXIT_INTERRUPTED
    assert console._report_error(KeyboardInterrupt()) == console.EXIT_INTERRUPTED
    assert capsys.readouterr().err == entry.INTERRUPTED + "\n"

    real_import = __import__

    def interrupted(name, *args, **kwargs):
        if name == "bopreport.cli":
            raise KeyboardInterrupt
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr("builtins.__import__", interrupted)
    with pytest.raises(SystemExit) as stop:
        entry.run()
    assert stop.value.code == 130
    assert capsys.readouterr().err == entry.INTERRUPTED + "\n"
