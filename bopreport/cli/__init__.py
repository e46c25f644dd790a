"""Command line: thin commands over the library; the only package that prints.

Errors map to the exit codes of docs/contract.md sections 2 and 4: 0 done, 1 a compliance
check failed (with --fail-on-noncompliance), 2 invalid input, 3 the simulation could not
run, 4 the output could not be written. No traceback reaches the user unless --debug is
given, and neither a console that cannot encode a message nor a closed pipe
(``| head``) changes the exit code.

This module holds the command group ``main`` (the console script's entry
point) and registers the commands; ``console`` what is shown and how errors end,
``progress`` the progress display, ``commands`` template/validate/schema/simulate,
``building`` build, ``calibration`` calibrate.
"""

from __future__ import annotations

import warnings
from typing import Any

import click

from bopreport import __version__
from bopreport.cli.building import build
from bopreport.cli.calibration import CALIBRATION_FOLDER, calibrate
from bopreport.cli.commands import schema, simulate, template, validate
from bopreport.cli.console import (
    EXIT_INTERRUPTED,
    EXIT_TERMINATED,
    WARNING_WIDTH,
    Terminated,
    _report_error,
    _safe_console,
    _show_warning,
    print_warnings,
)
from bopreport.errors import BopReportError

__all__ = [
    "CALIBRATION_FOLDER",
    "EXIT_INTERRUPTED",
    "EXIT_TERMINATED",
    "WARNING_WIDTH",
    "Terminated",
    "build",
    "calibrate",
    "main",
    "print_warnings",
    "schema",
    "simulate",
    "template",
    "validate",
]


class _Main(click.Group):
    """The command group: Ctrl-C anywhere in a command exits 130 with one line.

    Click's own handling would print 'Aborted!' and exit 1, which docs/contract.md reserves
    for a failed compliance check (a script would read an interrupt as non-compliant).
    """

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except (KeyboardInterrupt, BopReportError) as exc:
            # a BopReportError here was raised before any workbook's own handler (an option
            # checked once for the whole command): its message and exit code, no traceback
            if ctx.params.get("debug"):
                raise
            ctx.exit(_report_error(exc))


@click.group(cls=_Main, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="bopreport")
@click.option("--debug", is_flag=True, help="Show tracebacks for errors.")
def main(debug: bool) -> None:
    """Closing time of a ram BOP from its data sheets: simulate, check, report.

    Fill a workbook (bopreport template FILE writes a blank one), then run
    bopreport build FILE.
    """
    _safe_console()
    if not debug:
        warnings.showwarning = _show_warning


for _command in (template, validate, schema, simulate, build, calibrate):
    main.add_command(_command)
