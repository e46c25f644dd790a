"""bopreport build: each workbook built into its output folder, with the closings, the
checks and the warnings printed; one executor for the uncertainty studies of all."""

from __future__ import annotations

import concurrent.futures
import sys
from pathlib import Path
from typing import Any

import click

from bopreport.cli.console import (
    _debug,
    _report_error,
    _sigterm_as_interrupt,
    print_warnings,
)
from bopreport.cli.progress import _StudyProgress
from bopreport.errors import EXIT_INVALID_INPUT
from bopreport.output_folder import require_utf8_name, shown
from bopreport.outputs import prepare_output, sanitise_stem


@click.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=True, path_type=Path))
@click.option(
    "-o",
    "--output",
    "output",
    # no file_okay=False: a file in the way is exit 4 (could not write), not a usage error
    type=click.Path(path_type=Path),
    default=Path("output"),
    show_default=True,
    help="Folder under which output/<workbook stem>/ is written.",
)
@click.option("--fail-on-noncompliance", is_flag=True, help="Exit 1 when a compliance check fails.")
@click.option("--quiet", is_flag=True, help="No progress display.")
@click.option(
    "--samples",
    type=click.IntRange(2, 100_000),
    default=None,
    help="Uncertainty study: samples (overrides the Study sheet).",
)
@click.option(
    "-j",
    "--jobs",
    type=click.IntRange(1, 1024),
    default=None,
    help="Uncertainty study: worker processes (default: one per CPU).",
)
@click.option(
    "--scheduler",
    envvar="BOPREPORT_SCHEDULER",
    default=None,
    metavar="ADDRESS",
    help="Uncertainty study on a Dask cluster, e.g. tcp://host:8786 "
    "(env BOPREPORT_SCHEDULER; needs bopreport[dask]).",
)
def build(
    files: tuple[Path, ...],
    output: Path,
    fail_on_noncompliance: bool,
    quiet: bool,
    samples: int | None,
    jobs: int | None,
    scheduler: str | None,
) -> None:
    """Validate, simulate, check and write the PDF report for each workbook.

    Writes report.pdf, results.json, one CSV per scenario, plots/ and manifest.json
    as OUTPUT/<workbook stem>/, replacing what the folder held. Exit 0 built, 1
    non-compliant (with --fail-on-noncompliance), 2 invalid input (or two workbooks
    that would share a folder), 3 simulation could not run, 4 could not write the output.
    """
    clashes = _shared_folders(files, output)
    if clashes:
        for clash in clashes:
            click.echo(f"error: {clash}", err=True)
        click.echo(
            "  nothing was built: rename one of them, or build them with different -o folders",
            err=True,
        )
        click.get_current_context().exit(EXIT_INVALID_INPUT)
    worst = 0
    from bopreport.studies.executors import study_executor

    study = _Study(study_executor(jobs, scheduler), samples)
    with _sigterm_as_interrupt(), study:
        for i, file in enumerate(files):
            try:
                code = _build_one(file, output, fail_on_noncompliance, quiet, study)
            except KeyboardInterrupt as exc:
                if _debug():
                    raise
                # Ctrl-C stops the whole command, not only the workbook being built
                code = _report_error(exc)
                skipped = len(files) - i - 1
                if skipped:
                    click.echo(f"  {file} and {skipped} more not built", err=True)
                click.get_current_context().exit(code)
            except Exception as exc:
                if _debug():
                    raise
                code = _report_error(exc)
            # 4 (no output) outranks 3 (could not run), 2 (invalid input), 1 (non-compliant)
            worst = max(worst, code)
    click.get_current_context().exit(worst)


def _shared_folders(files: tuple[Path, ...], output: Path) -> list[str]:
    """Pairs of workbooks whose output folders would be one (``a/x.xlsx`` and
    ``b/x.xlsx``; names that both sanitise to ``workbook``): the later would overwrite
    the earlier. Compared ignoring case, as on macOS and Windows."""
    first: dict[str, Path] = {}
    clashes = []
    for file in files:
        folder = sanitise_stem(file.stem)
        earlier = first.setdefault(folder.casefold(), file)
        if earlier is not file:
            clashes.append(
                f"{shown(earlier)} and {shown(file)} would both be written to "
                f"{shown(output / folder)}"
            )
    return clashes


class _Study:
    """The uncertainty study's executor for the whole command: on Ctrl-C, what is queued is
    cancelled and the running samples finish (the workers ignore SIGINT) before exit."""

    def __init__(self, executor: concurrent.futures.Executor, samples: int | None):
        self.executor, self.samples = executor, samples

    def __enter__(self) -> _Study:
        return self

    def __exit__(self, kind: Any, exc: Any, tb: Any) -> None:
        self.executor.shutdown(wait=True, cancel_futures=kind is not None)


def _build_one(
    file: Path, output: Path, fail_on_noncompliance: bool, quiet: bool, study: _Study
) -> int:
    from bopreport.pipeline import Budget, write_outputs
    from bopreport.pipeline import build as run_build

    # output faults that can be known now are exit 4 before any simulation
    require_utf8_name(file)
    out_dir = prepare_output(output, file.stem)
    printer = _StudyProgress(sys.stderr.isatty(), quiet)
    progress = Budget(printer)  # Solver.max_build_time over the build and its outputs
    try:
        result = run_build(file, progress=progress, executor=study.executor, samples=study.samples)
        write_outputs(result, out_dir, progress=progress)
    finally:
        printer.stop()
    printer.finish(f"{shown(file)} built")
    click.echo(f"{shown(file)}: {result.verdict} -> {shown(out_dir / 'report.pdf')}")
    _print_closings(result)
    for sid, why in result.skipped.items():
        click.echo(f"  {sid}: not run: {why}")
    for c in result.checks:
        d = c.to_dict()
        value = "-" if d["value"] is None else f"{d['value']:.2f} s"
        click.echo(
            f"  {'PASS' if d['pass'] else 'FAIL'}  {d['standard']} {d['edition']} "
            f"{d['scenario']}: {value} against {d['limit']:g} s"
        )
    _print_confirmations(result)
    _print_sequences(result)
    if result.uncertainty is not None:
        from bopreport.report.uncertainty import summary_lines

        for line in summary_lines(result.uncertainty):
            click.echo(f"  {line}")
        _print_sequence_spreads(result)
    measured = getattr(result, "measurements", None)
    if measured is not None:
        from bopreport.report.measurements import summary_line

        click.echo(f"  {summary_line(measured)}")
    from bopreport.report.answers import unit_prefs
    from bopreport.report.format import UnitPrefs, user_units
    from bopreport.report.sections import verdict_words
    from bopreport.text.warnings import terminal_text

    # the verdict's reason and the warnings in the user's units, as in the report
    loaded = getattr(result, "loaded", None)
    display = unit_prefs(loaded) if loaded is not None else UnitPrefs()
    if result.verdict != "PASS":
        with user_units(display):  # the rule that failed, in words
            words = verdict_words(result) if hasattr(result, "accumulator") else None
        click.echo(f"  verdict: {words or result.verdict_reason}")
    notices = getattr(result, "notices", ())
    print_warnings(terminal_text(notices, getattr(result, "scenarios", {}), display))
    if fail_on_noncompliance and result.verdict != "PASS":
        return 1
    return 0


def _print_confirmations(result: Any) -> None:
    """One line: the limit rows applied, how many an engineer confirmed against the
    standard's text, and the others by name (what the checker confirms before signing)."""
    from bopreport.report.standards import limit_confirmations

    lc = limit_confirmations(tuple(getattr(result, "applied_limits", ())))
    if not lc.applied:
        return
    line = f"  {lc.applied} limit row{'' if lc.applied == 1 else 's'} applied, "
    line += f"{len(lc.confirmed)} confirmed"
    if lc.to_confirm:
        line += "; confirm before signing: " + "; ".join(lc.to_confirm)
    click.echo(line)


def _print_sequences(result: Any) -> None:
    """Each stack sequence's timeline, then a line per Functions-sheet function (none
    for a one-function workbook)."""
    sequences = getattr(result, "sequences", ())
    functions = getattr(result, "functions", ())
    if not sequences and not functions:
        return
    from bopreport.report.answers import unit_prefs
    from bopreport.report.format import UnitPrefs, user_units
    from bopreport.report.stack import function_lines, timeline_lines

    loaded = getattr(result, "loaded", None)
    with user_units(unit_prefs(loaded) if loaded is not None else UnitPrefs()):
        for line in timeline_lines(sequences) + function_lines(functions):
            click.echo(f"  {line}")


def _print_sequence_spreads(result: Any) -> None:
    """Each stack sequence's total-time spread (the Uncertainty sheet on the sequence),
    a line per sequence beside the scenario lines, in the workbook's units."""
    sequences = getattr(result, "sequences", ())
    if not any(getattr(s, "uncertainty", None) is not None for s in sequences):
        return
    from bopreport.report.answers import unit_prefs
    from bopreport.report.format import UnitPrefs, user_units
    from bopreport.report.stack import spread_lines

    loaded = getattr(result, "loaded", None)
    with user_units(unit_prefs(loaded) if loaded is not None else UnitPrefs()):
        for line in spread_lines(sequences):
            click.echo(f"  {line}")


def _print_closings(result: Any) -> None:
    """Each closing's times, or why it did not close, and the one answer,
    in the units the workbook was filled in."""
    from bopreport.report.answers import (
        answer_line,
        no_seal_statement,
        stall_statement,
        unit_prefs,
    )
    from bopreport.report.format import UnitPrefs, user_units
    from bopreport.text.outcome import message as run_message

    # getattr: a stand-in build (tests) may carry only the scenarios
    answers = {a.scenario: a for a in getattr(result, "answers", ())}
    loaded = getattr(result, "loaded", None)
    # the command line gives the other unit system beside (docs/contract.md Part B)
    shown = unit_prefs(loaded, beside=True) if loaded is not None else UnitPrefs(beside=True)
    with user_units(shown):
        for sid, r in result.scenarios.items():
            if r.operation == "open":
                continue
            research = r.shear_credit is not None and r.shear_credit.dynamic_credit
            a = answers.get(sid)
            if r.closed and r.seal_time is not None and not research:
                click.echo(f"  {sid}: closed {r.closing_time:.2f} s, sealed {r.seal_time:.2f} s")
            elif research:  # the research option's credit
                click.echo(f"  {sid}: {run_message(r, shown)}")
            elif r.closed:  # why no seal time, in the workbook's units
                click.echo(f"  {sid}: {no_seal_statement(r, a)}")
            else:
                how = "not credited" if r.termination == "not_credited" else "did not close"
                click.echo(f"  {sid}: {how}: {stall_statement(r, result.parameters, a)}")
                continue  # the statement ends with the answer
            if a is not None:
                click.echo(f"  {' ' * len(sid)}  {answer_line(a)}")
