"""Progress of a build or a calibration.

On a terminal (stderr): one rich line with a spinner, the stage, a bar with ``done/total``
while a study counts its runs (uncertainty samples, the regulator's closing-time curve and
search steps) and the time elapsed. Off a terminal (a log file, CI): one line per stage,
``  12.3 s  simulating scenario_1`` (the time since the build started), a study's count at
most every LINE_EVERY seconds, and the total at the end, so that a log shows where the
time went. When only stdout goes to a file, those lines go to it too.
"""

from __future__ import annotations

import math
import sys
import time
from typing import Any, TextIO

import click


def _elapsed(seconds: float) -> str:
    return f"{seconds:6.1f} s"


class _StudyProgress:
    """The ``progress`` callback of a build (see bopreport.studies.Progress): a str is a
    stage; a :class:`~bopreport.studies.Count` (a str with ``done`` and ``total``) is a
    step of a study."""

    LINE_EVERY = 5.0  # [s] between two lines of one study off a terminal

    def __init__(self, terminal: bool, quiet: bool, log: TextIO | None = None):
        self.terminal, self.quiet = terminal, quiet
        self.start = time.monotonic()
        self.last = -math.inf
        self.study: tuple[str, int] | None = None  # the study whose counts are shown
        self.bar: Any = None
        self.task: Any = None
        # lines: to stderr off a terminal; to stdout when only stdout is redirected
        self.log = log
        if self.log is None and not quiet:
            if not terminal:
                self.log = sys.stderr
            elif not sys.stdout.isatty():
                self.log = sys.stdout
        if terminal and not quiet:
            self._start_bar()

    # ------------------------------------------------------------------ callback
    def __call__(self, msg: str) -> None:
        if self.quiet:
            return
        total = getattr(msg, "total", None)
        now = time.monotonic()
        if total is None:
            self.study = None
            self._line(f"{_elapsed(now - self.start)}  {msg}")
            self._show(str(msg), None, None)
            return
        what = (msg.split(":")[0], total)  # one study: its name and its count
        first = what != self.study
        self.study = what
        if first or now - self.last >= self.LINE_EVERY or msg.done >= total:
            self._line(f"{_elapsed(now - self.start)}  {msg}")
            self.last = now
        self._show(str(msg), msg.done, total)

    def finish(self, what: str = "done") -> None:
        """The last line: the whole time."""
        if not self.quiet:
            self._line(f"{_elapsed(time.monotonic() - self.start)}  {what}")

    # ------------------------------------------------------------------ output
    def _line(self, text: str) -> None:
        if self.log is not None:
            click.echo(f"  {text}", file=self.log)
            self.log.flush()

    def _start_bar(self) -> None:
        from rich.console import Console
        from rich.progress import BarColumn, Progress, ProgressColumn, SpinnerColumn, TextColumn
        from rich.text import Text

        start = self.start

        class Since(ProgressColumn):  # the build's time, not the task's
            def render(self, task: Any) -> Text:
                spent = int(time.monotonic() - start)
                return Text(f"{spent // 60}:{spent % 60:02d}", style="progress.elapsed")

        self.bar = Progress(
            SpinnerColumn(),
            TextColumn("{task.description}"),
            BarColumn(),
            TextColumn("{task.fields[count]}"),
            Since(),
            console=Console(stderr=True),
            transient=True,
        )
        self.bar.start()
        self.task = self.bar.add_task("starting", total=None, count="")

    def _show(self, text: str, done: int | None, total: int | None) -> None:
        if self.bar is None:
            return
        if total is None:  # a stage: a new task without a total (rich keeps a total once set)
            self.bar.remove_task(self.task)
            self.task = self.bar.add_task(text, total=None, count="")
            return
        self.bar.update(
            self.task, description=text, total=total, completed=done, count=f"{done}/{total}"
        )

    def stop_bar(self) -> None:
        if self.bar is not None:
            self.bar.stop()
            self.bar = None

    def stop(self) -> None:
        self.stop_bar()
