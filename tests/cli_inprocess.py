"""The command line run inside the calling Python process (no interpreter start-up).

``invoke(args)`` runs ``bopreport.cli.main`` through click's test runner and returns what
``subprocess.run(capture_output=True, text=True)`` would: the exit code, stdout and
stderr. An exception that escapes the command is not swallowed: its traceback is added
to stderr and the exit code is 1, as the Python interpreter does, so a test asserting
"no traceback" fails exactly as it would on the real process. Python's warning filters
are the interpreter's defaults for the run (and restored after), so a warning shows once
per run as it would in a fresh process, and the CLI's own warning display does not leak.

Tests about the process itself (signals, pipes, the console's encoding, start-up) keep a
real subprocess. Run as a script, ``python tests/cli_inprocess.py jobs.json out.json``
runs a batch of command lines in one fresh process and writes their results and its
peak resident memory (tests/test_hostile_files.py).
"""

from __future__ import annotations

import contextlib
import json
import os
import resource
import subprocess
import sys
import traceback
import warnings
from collections.abc import Sequence
from pathlib import Path


def invoke(args: Sequence[object], cwd: Path | None = None) -> subprocess.CompletedProcess:
    """``bopreport ARGS`` in this process, as a CompletedProcess."""
    from click.testing import CliRunner

    from bopreport.cli import main

    argv = [str(a) for a in args]
    runner = CliRunner()
    with contextlib.chdir(cwd or os.getcwd()), warnings.catch_warnings():
        warnings.resetwarnings()  # the interpreter's defaults (python -W not given)
        warnings.simplefilter("ignore", DeprecationWarning)
        warnings.simplefilter("ignore", PendingDeprecationWarning)
        warnings.simplefilter("ignore", ImportWarning)
        warnings.simplefilter("ignore", ResourceWarning)
        result = runner.invoke(main, argv, prog_name="bopreport", catch_exceptions=True)
    code, err = result.exit_code, result.stderr
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        err += "".join(traceback.format_exception(result.exception))
        code = 1
    return subprocess.CompletedProcess(["bopreport", *argv], code, result.stdout, err)


def peak_rss() -> int:
    """This process's peak resident memory so far [bytes].

    Linux's VmHWM (/proc/self/status, KiB): the high-water mark of this process's own
    memory, which starts afresh at exec. getrusage's ru_maxrss does not: Linux carries
    the parent's resident size at the fork into it across exec (a runner started by a
    pytest worker that had grown to 400 MB reported 400 MB whatever it did itself), so it
    is only the fallback where /proc is missing."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _batch(jobs_file: str, out_file: str) -> None:
    jobs = json.loads(Path(jobs_file).read_text())
    results = {}
    for name, args in jobs.items():
        r = invoke(args)
        results[name] = {"returncode": r.returncode, "stdout": r.stdout, "stderr": r.stderr}
    Path(out_file).write_text(json.dumps({"results": results, "peak_rss": peak_rss()}))


if __name__ == "__main__":
    _batch(*sys.argv[1:])
