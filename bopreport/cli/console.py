"""What the command line shows and how: a console that never fails (unencodable text
escaped, a closed pipe ends the output quietly), Python warnings as one line, the
errors mapped to their message and exit code, the issues and warnings as lists.
"""

from __future__ import annotations

import contextlib
import functools
import io
import os
import signal
import sys
from collections.abc import Callable, Sequence
from typing import Any

import click

from bopreport.errors import (
    EXIT_SIMULATION,
    BopReportError,
    InputError,
    Issue,
)


class Terminated(KeyboardInterrupt):
    """SIGTERM during a build: unwound like Ctrl-C, so staged outputs are removed."""


EXIT_INTERRUPTED = 130  # 128 + SIGINT, as a shell reports Ctrl-C
EXIT_TERMINATED = 143  # 128 + SIGTERM


def _print_issues(issues: list[Issue], stream: Any = None) -> None:
    for issue in issues:
        tag = "error  " if issue.severity == "error" else "warning"
        click.echo(f"  {tag} {issue}", file=stream)


def _report_error(exc: BaseException) -> int:
    """Print an error for the user and return its exit code."""
    if isinstance(exc, InputError):
        n_err = len(exc.errors)
        if exc.issues:
            click.echo(
                f"{exc.file or ''}: invalid input: {n_err} error{'s' if n_err != 1 else ''}",
                err=True,
            )
            _print_issues(exc.issues, stream=sys.stderr)
        else:
            click.echo(f"error: {exc.message}", err=True)
        return exc.exit_code
    if isinstance(exc, BopReportError):
        click.echo(f"error: {exc.message}", err=True)
        return exc.exit_code
    if isinstance(exc, KeyboardInterrupt):
        what = "terminated" if isinstance(exc, Terminated) else "interrupted"
        click.echo(f"{what}: nothing was written", err=True)
        return EXIT_TERMINATED if isinstance(exc, Terminated) else EXIT_INTERRUPTED
    click.echo(
        f"internal error: {type(exc).__name__}: {exc}\n"
        "  rerun with --debug for a traceback, and report it",
        err=True,
    )
    return EXIT_SIMULATION


class _PipeSafeWriter(io.RawIOBase):
    """fd 1 or 2 under sys.stdout / sys.stderr: once the reader has gone (``| head -1``)
    the rest is dropped instead of raising BrokenPipeError, so the command finishes
    its work and ends with its own exit code."""

    def __init__(self, fd: int):
        super().__init__()
        self._fd = fd
        self._gone = False

    def writable(self) -> bool:
        return True

    def fileno(self) -> int:
        return self._fd

    def isatty(self) -> bool:
        return os.isatty(self._fd)

    def write(self, data: Any) -> int:
        if not self._gone:
            try:
                return os.write(self._fd, data)
            except BrokenPipeError:
                self._gone = True
        return len(data)


def _safe_console() -> None:
    """sys.stdout and sys.stderr that never fail: text the console's encoding lacks is
    escaped (``\u0416``; cp1252 cannot show Cyrillic), a closed pipe ends the output
    quietly. Streams replaced by a test runner or an embedding application are left."""
    for name, fd in (("stdout", 1), ("stderr", 2)):
        stream = getattr(sys, name)
        if stream is None or stream is not getattr(sys, f"__{name}__"):
            continue
        try:
            if stream.fileno() != fd:
                continue
            stream.flush()
        except (OSError, ValueError):
            continue
        safe = io.TextIOWrapper(
            io.BufferedWriter(_PipeSafeWriter(fd)),
            encoding=stream.encoding,
            errors="backslashreplace",
            line_buffering=stream.line_buffering,
            write_through=name == "stderr",
        )
        setattr(sys, name, safe)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Python warnings (e.g. from scipy's integrators) as one line, without the library's
    file path and source line, which read like a traceback; --debug keeps the default."""
    click.echo(f"warning: {category.__name__}: {message}", err=True)


def _debug() -> bool:
    ctx = click.get_current_context(silent=True)
    return bool(ctx and ctx.find_root().params.get("debug"))


def _guard(func: Callable[..., Any]) -> Callable[..., Any]:
    """Turn library errors into a message and an exit code; no traceback without --debug."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except click.exceptions.Exit:
            raise
        except click.ClickException:
            raise
        except (Exception, KeyboardInterrupt) as exc:
            if _debug():
                raise
            click.get_current_context().exit(_report_error(exc))

    return wrapper


@contextlib.contextmanager
def _sigterm_as_interrupt():
    """SIGTERM (kill, a CI timeout) unwinds like Ctrl-C: the staging folder is removed and
    the previous outputs stay. Without it the process would die with the folder left."""

    def handler(signum, frame) -> None:
        raise Terminated()

    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread (an embedding application): leave it
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


# ----------------------------------------------------------------- warnings

WARNING_WIDTH = 240  # characters of one warning on the terminal; results.json has it whole


def print_warnings(warnings: Sequence[str], stream: Any = None) -> None:
    """The warnings of a workbook and its simulations, grouped by sheet (or scenario),
    each on one short line with its cell: 'Sheet!B3: message' -> '  Sheet  B3  message'.

    Printed to stderr so that ``simulate --json`` stays valid JSON on stdout.
    """
    if not warnings:
        return
    groups: dict[str, list[tuple[str, str]]] = {}
    for w in warnings:
        where, sep, message = w.partition(": ")
        if not sep or " " in where:
            where, message = "workbook", w
        sheet, _, cell = where.partition("!")
        groups.setdefault(sheet, []).append((cell, message))
    stream = sys.stderr if stream is None else stream
    n = len(warnings)
    click.echo(f"  {n} warning{'s' if n != 1 else ''}:", file=stream)
    for sheet, items in groups.items():
        click.echo(f"    {sheet}", file=stream)
        for cell, message in items:
            message = shorten_warning(message)
            click.echo(f"      {cell + ' ' if cell else ''}{message}", file=stream)


MORE = " [more in results.json]"


def shorten_warning(message: str, width: int = WARNING_WIDTH) -> str:
    """``message`` whole if it fits, else up to the last clause that fits (a '; ' or '. '
    or ': ' boundary, so that no number or unit is cut in two) and a pointer to the rest."""
    if len(message) <= width:
        return message
    room = width - len(MORE)
    cut = max(message.rfind(sep, 0, room) for sep in ("; ", ". ", ": ", ", "))
    if cut < room // 3:  # no boundary late enough: cut at a word
        cut = message.rfind(" ", 0, room)
    return message[: cut if cut > 0 else room].rstrip(" ;:,.") + MORE
