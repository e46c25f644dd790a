"""build(): workbook -> validated parameters -> scenarios -> checks and margins -> outputs.

Each stage is one function call; no stage reaches back into an earlier one, and nothing
here computes or prints (the command line shows progress through the ``progress``
callback).
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import Executor, Future
from pathlib import Path
from typing import Any

from bopreport import __version__, report
from bopreport.compliance.accumulator import accumulator_checks
from bopreport.compliance.answers import scenario_answer
from bopreport.compliance.checks import (
    overall_verdict,
    shear_check,
    time_checks,
    verdict_parts,
)
from bopreport.compliance.limits import (
    confirmation_issues,
    governing_limits,
    horizon,
    limit_overrides,
    never_governing_issues,
    override_issues,
    override_text,
    set_reason,
)
from bopreport.compliance.line_model import line_checks, lumped_line_warnings
from bopreport.compliance.operator import operator_pressure_check
from bopreport.compliance.regulatory import function_rows, regulatory_quantities
from bopreport.compliance.requirement import seal_assumption
from bopreport.compliance.sizing import sizing_warning, stack_sizing
from bopreport.errors import CalibrationError, InputError, Issue, SimulationError
from bopreport.inputs import LoadedWorkbook
from bopreport.outcome import (
    BuildResult,
    CalibrationResult,
    FunctionRow,
    MeasurementsResult,
    PressureMargin,
    RegulatoryQuantities,
    ScenarioAnswer,
    SequenceResult,
    UncertaintyResult,
    Verdict,
)
from bopreport.outputs import OutputSet
from bopreport.parameters import Limit, Parameters, StackFunction
from bopreport.report import plots
from bopreport.results_json import (
    calibration_document,
    dumps,
    results_json,
    simulate_document,
    stack_sections,
)
from bopreport.simulation.experiment import Stack, run_experiment, scenario_experiment
from bopreport.simulation.findings import Notice, Reason
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import CLOSING, SCENARIO_2, SCENARIOS
from bopreport.simulation.solver import simulate, simulate_times
from bopreport.studies import Progress, calibration, quiet
from bopreport.studies.acceptance import compare, measurements_result
from bopreport.studies.paths import replace_path
from bopreport.studies.regulator import pressure_margin, regulator_study
from bopreport.studies.sequence_spread import sequence_spreads
from bopreport.studies.sequences import FunctionLoader, run_sequences
from bopreport.studies.uncertainty import quantile_verdict, uncertainty_study
from bopreport.text.findings import reason_text
from bopreport.text.warnings import scenario_notices, si_text
from bopreport.workbook.calibrated import calibrated_workbook
from bopreport.workbook.schema import MAX_BUILD_TIME
from bopreport.workbook.stack_rules import function_workbook_path
from bopreport.workbook.traces import trace_path
from bopreport.workbook.validate import load_workbook, require_valid


class Budget:
    """A :data:`Progress` that also holds the whole build to its wall-clock budget
    (``Solver.max_build_time``): each stage announces itself through it, and a stage that
    ran past the budget raises SimulationError (exit 3) naming that stage.

    Cooperative: a single stage can overrun by at most its own length (one simulation is
    bounded by ``Solver.max_wall_time``; the PDF by the text limits of the workbook).
    """

    def __init__(self, progress: Progress = quiet, limit: float | None = None):
        self.progress = progress
        self.limit = limit
        self.start = time.monotonic()
        self.stage = "reading and validating the workbook"

    def __call__(self, message: str) -> None:
        self.check()
        self.stage = message
        self.progress(message)

    def check(self) -> None:
        spent = time.monotonic() - self.start
        if self.limit is not None and spent > self.limit:
            raise SimulationError(
                f"the build ran out of its time budget (Solver.max_build_time = "
                f"{self.limit:g} s) in the stage '{self.stage}', after {spent:.3g} s in all; "
                "nothing was written. Raise Solver.max_build_time (at most "
                f"{MAX_BUILD_TIME:g} s) or find what makes that stage slow"
            )


def _budget(progress: Progress, params: Parameters) -> Budget:
    budget = progress if isinstance(progress, Budget) else Budget(progress)
    budget.limit = params.solver.max_build_time
    return budget


def standards_issues(params: Parameters) -> list[Issue]:
    """What only the compliance layer can see in a valid workbook (the workbook package
    never imports it): Limits rows that replace shipped rows (a warning naming the shipped
    value; an error where a row loosens one without a document; a warning where a
    confirmation names a shipped row of another limit set)."""
    return override_issues(params) + confirmation_issues(params) + never_governing_issues(params)


def check_workbook(path: str | Path) -> LoadedWorkbook:
    """``load_workbook`` and :func:`standards_issues`: every problem with its cell, in one
    pass; ``parameters`` is None when there is an error (``bopreport validate``)."""
    loaded = load_workbook(path)
    if loaded.parameters is None:
        return loaded
    more = standards_issues(loaded.parameters)
    issues = (*loaded.issues, *more)
    ok = not any(i.severity == "error" for i in issues)
    return dataclasses.replace(loaded, issues=issues, parameters=loaded.parameters if ok else None)


def _load(path: str | Path) -> tuple[LoadedWorkbook, Parameters]:
    loaded = require_valid(check_workbook(path))
    assert loaded.parameters is not None
    return loaded, loaded.parameters


def run_scenarios(
    params: Parameters, t_end: float, progress: Progress = quiet
) -> tuple[dict[str, Result], dict[str, str]]:
    """Scenario 1, scenario 2 when a drill pipe is present, and the opening: each a
    one-step experiment on the workbook's stack of one function, from rest."""
    results: dict[str, Result] = {}
    skipped: dict[str, str] = {}
    stack = Stack.single(params)
    for sid, scenario in SCENARIOS.items():
        if scenario.drill_pipe and not params.drill_pipe.present:
            skipped[sid] = "no drill pipe in the bore (DrillPipe.present = no)"  # why not run
            continue
        progress(f"simulating {sid}")
        ran = run_experiment(stack, scenario_experiment(sid, horizon=t_end))
        results[sid] = ran.steps[0].result
    return results, skipped


def submit_regulator_studies(
    params: Parameters, strictest: Limit | None, t_end: float, executor: Executor | None
) -> dict[str, Future]:
    """each closing scenario's regulator study (7-10 runs, independent of
    everything else) sent to the study's executor, so that they run on the other cores
    while this process simulates the scenarios (on the Python reference: ~10 runs do not
    pay for loading the compiled kernel). No executor: none sent (the build runs them
    itself, in order)."""
    if executor is None:
        return {}
    return {
        sid: executor.submit(regulator_study, params, sid, strictest, t_end, quiet)
        for sid in CLOSING
        if not SCENARIOS[sid].drill_pipe or params.drill_pipe.present
    }


def all_notices(loaded: LoadedWorkbook, results: dict[str, Result]) -> tuple[Notice, ...]:
    """The workbook's warnings ('Sheet!B3: ...'), then each scenario's findings
    ('scenario_1: ...', said by the text package)."""
    return tuple(Notice(text=str(w)) for w in loaded.warnings) + scenario_notices(results)


def seal_notices(params: Parameters) -> tuple[Notice, ...]:
    """The seal-off assumption, when seal-off rests on the default ('Supply: ...')."""
    f = seal_assumption(params)
    return () if f is None else (Notice(f.where, f),)


def said(texts: Iterable[str]) -> tuple[Notice, ...]:
    """Warnings from the stages that still give finished sentences (SI, scoped in the text)."""
    return tuple(Notice(text=w) for w in texts if w)


def run_uncertainty(
    params: Parameters,
    applicable: list[Limit],
    t_end: float,
    results: dict[str, Result],
    executor: Executor | None,
    samples: int | None,
    progress: Progress,
) -> UncertaintyResult | None:
    """The Uncertainty sheet's study, when it has rows (``samples`` overrides the sheet)."""
    study = params.study
    if study is None:
        return None
    if samples is not None:
        study = dataclasses.replace(study, samples=samples)
    closing = [sid for sid in CLOSING if sid in results]
    return uncertainty_study(params, study, closing, applicable, t_end, results, executor, progress)


def build(
    path: str | Path,
    progress: Progress = quiet,
    *,
    executor: Executor | None = None,
    samples: int | None = None,
) -> BuildResult:
    """Validate, simulate, check and assess one workbook. Raises InputError/SimulationError.

    ``executor`` runs the uncertainty study's samples (default: in this process);
    ``samples`` overrides the Study sheet's count.
    """
    progress("reading and validating the workbook")
    loaded, params = _load(path)
    progress = _budget(progress, params)
    applicable, strictest = governing_limits(params)
    t_end = horizon(params, strictest)
    pending = submit_regulator_studies(params, strictest, t_end, executor)
    try:
        results, skipped = run_scenarios(params, t_end, progress)
    except BaseException:
        for fut in pending.values():
            fut.cancel()
        raise

    checks = time_checks(params, applicable, results)
    margins, curves = [], []
    for sid in (s for s in CLOSING if s in results):
        progress(f"{sid}: pressure margin")
        if sid in pending:
            margin, curve = pending[sid].result()
        else:
            margin, curve = regulator_study(params, sid, strictest, t_end, progress)
        margins.append(margin)
        curves.append(curve)
    shear = shear_check(params, results.get(SCENARIO_2))
    accumulator = accumulator_checks(params, results, shear)
    sizing = stack_sizing(params, results, shear)
    verdict, reason = verdict_parts(checks, accumulator, params.supply.gas_model, results, sizing)
    answers = closing_answers(params, results, margins, strictest)
    operator = operator_pressure_check(params, results)
    spread = run_uncertainty(params, applicable, t_end, results, executor, samples, progress)
    if spread is not None and spread.verdict_on == "quantile":
        gas = params.supply.gas_model
        verdict, reason = quantile_verdict((verdict, reason), spread, accumulator, gas)
    measured = run_measurements(params, t_end, progress)
    sequences = run_stack_sequences(loaded, params, progress)
    verdict, reason = sequence_verdict((verdict, reason), sequences)
    # information, after the verdict: no limit names a sequence
    sequences = run_sequence_uncertainty(loaded, params, sequences, executor, samples, progress)
    regulatory, settings = regulatory_at_masp(
        params, results, tuple(margins), strictest, t_end, progress
    )
    # the functions table's setting "under MASP": the search at the MASP where one is given
    functions = function_rows(params, results, settings, sequences)
    verdict, reason = function_verdict((verdict, reason), functions)
    progress("assessing the results")
    overrides = limit_overrides(params)
    notices = all_notices(loaded, results)
    progress("line model: checking the lumped lines")
    lines = line_checks(params, results, simulate_times)
    notices += seal_notices(params) + said((sizing_warning(sizing),))
    notices += said(sizing.warnings if sizing is not None else ())
    notices += said(lumped_line_warnings(params, checks, lines))
    if operator is not None and (not operator.passed or operator.face_above_rating):
        notices += (Notice("operator", operator.finding()),)
    notices += said(sequence_warnings(sequences))
    notices += said(function_warnings(functions))
    notices += said(masp_warnings(params, settings))
    return BuildResult(
        loaded=loaded,
        parameters=params,
        scenarios=results,
        skipped=skipped,
        checks=tuple(checks),
        pressure_margins=tuple(margins),
        curves=tuple(curves),
        shear=shear,
        accumulator=accumulator,
        verdict=verdict,
        verdict_reason=reason_text(reason),
        verdict_parts=reason,
        tool_version=__version__,
        warnings=tuple(si_text(n) for n in notices),
        notices=notices,
        created=_dt.datetime.now(_dt.UTC).replace(microsecond=0).isoformat(),
        regulatory=regulatory,
        sizing=sizing,
        limit_set=params.project.limit_set,
        limit_set_reason=set_reason(
            params.project.limit_set, "Project.limit_set" not in params.defaults_used, overrides
        ),
        limit_overrides=tuple(override_text(o) for o in overrides),
        applied_limits=tuple(applicable),
        uncertainty=spread,
        measurements=measured,
        answers=answers,
        operator_pressure=operator,
        sequences=sequences,
        functions=functions,
        line_checks=tuple(lines),
    )


def masp_warnings(params: Parameters, settings: Sequence[PressureMargin]) -> tuple[str, ...]:
    """A closing scenario that no set point up to the search ceiling closes and seals at
    the workbook's MASP: 30 CFR 250.731(a)(5) asks for the setting that seals under MASP,
    and there is none (said on the terminal and in the report's warnings)."""
    if params.well.masp is None:
        return ()
    return tuple(
        f"MASP: {m.scenario}: no regulator set point up to the search ceiling closes and "
        "seals within the strictest limit at the MASP (Well.masp, report 2.4): the ram "
        "cannot be shown to seal under MASP"
        for m in settings
        if m.minimum_regulator_pressure is None
    )


def regulatory_at_masp(
    params: Parameters,
    results: dict[str, Result],
    margins: tuple[PressureMargin, ...],
    strictest: Limit | None,
    t_end: float,
    progress: Progress = quiet,
) -> tuple[RegulatoryQuantities, tuple[PressureMargin, ...]]:
    """The 30 CFR 250.731(a)(4)/(5) quantities "under MASP", and the minimum-regulator
    searches they rest on: with ``Well.masp`` given (and not the well pressure), the
    closing scenarios and the search run again with it as the bore pressure at the ram;
    blank, the build's own runs at the well pressure stand in (the quantities' note says
    which)."""
    masp = params.well.masp
    if masp is None or masp == params.well.well_pressure:
        return regulatory_quantities(params, results, margins), margins
    at = replace_path(params, "well.well_pressure", masp)
    progress("regulator settings at the MASP")
    runs = {sid: simulate(at, sid, t_end=t_end) for sid in results}
    found = tuple(pressure_margin(at, sid, strictest, t_end) for sid in CLOSING if sid in runs)
    return regulatory_quantities(at, runs, found), found


# ------------------------------------------------------------ the stack's sequences


def stack_loader(loaded: LoadedWorkbook, params: Parameters) -> FunctionLoader:
    """A Functions row's own Parameters: its one-function workbook's (read again from the
    folder, the file the validation hashed; once), or this workbook's own for the
    ``simulated`` row."""
    assert params.stack is not None
    read: dict[str, Parameters] = {}
    hashes = dict(params.stack.files)  # the SHA-256 of each function workbook as validated

    def load(function: StackFunction) -> Parameters:
        if not function.workbook:
            return params
        if function.workbook not in read:
            path = function_workbook_path(function.workbook, loaded.path)
            again, fp = _load(path)
            if hashes.get(function.workbook, again.sha256) != again.sha256:
                raise InputError(
                    f"{loaded.path}: workbook '{function.workbook}' of '{function.function}' "
                    "changed on disk after it was validated; build again",
                    file=str(loaded.path),
                )
            read[function.workbook] = fp
        return read[function.workbook]

    return load


def run_stack_sequences(
    loaded: LoadedWorkbook, params: Parameters, progress: Progress = quiet
) -> tuple[SequenceResult, ...]:
    """The Sequences sheet's sequences on the stack's banks (none without the sheet).

    Each function's Parameters are its one-function workbook's (read again from the
    folder, the file the validation hashed), or this workbook's own for the
    ``simulated`` row."""
    stack = params.stack
    if stack is None or not stack.sequences:
        return ()
    progress(f"simulating the stack's {len(stack.sequence_names)} sequence(s)")
    return run_sequences(stack, stack_loader(loaded, params), params)


def run_sequence_uncertainty(
    loaded: LoadedWorkbook,
    params: Parameters,
    sequences: tuple[SequenceResult, ...],
    executor: Executor | None,
    samples: int | None,
    progress: Progress = quiet,
) -> tuple[SequenceResult, ...]:
    """Each sequence that ran with the Uncertainty sheet's spread of its total time
    (``uncertainty``; docs/uncertainty.md, "A sequence's total time"), on the study's
    executor; unchanged without Uncertainty rows or sequences."""
    if params.study is None or params.stack is None or not sequences:
        return sequences
    load = stack_loader(loaded, params)
    return sequence_spreads(
        params.stack, sequences, params, load, params.study, executor, progress, samples
    )


def sequence_verdict(
    verdict: tuple[Verdict, Reason], sequences: Sequence[SequenceResult]
) -> tuple[Verdict, Reason]:
    """FAIL when a sequence has a step that did not reach its end (a bank that ran
    down included); a sequence not run leaves the verdict as it is (its warning says
    why)."""
    failed = [s for s in sequences if s.outcome == "FAIL"]
    if not failed:
        if verdict[0] != "PASS" or not sequences:
            return verdict
        ran = sum(s.outcome == "PASS" for s in sequences)
        skipped = len(sequences) - ran
        parts: Reason = verdict[1]
        if ran:
            parts += (
                f"; every step of the {ran} sequence{'s' * (ran != 1)} run reached its end "
                "(no limit names a sequence)",
            )
        if skipped:
            parts += (f"; {skipped} sequence{'s' * (skipped != 1)} not run (the warnings say why)",)
        return "PASS", parts
    words = "; ".join(f"sequence '{s.id}': {s.message}" for s in failed)
    if verdict[0] == "FAIL":
        return "FAIL", (*verdict[1], f"; {words}")
    return "FAIL", (words,)


def function_verdict(
    verdict: tuple[Verdict, Reason], functions: Sequence[FunctionRow]
) -> tuple[Verdict, Reason]:
    """FAIL when a function's check fails (a choke or kill valve slower than the fastest
    ram); a check not applied leaves the verdict as it is (its message says why)."""
    failed = [(f, c) for f in functions for c in f.checks if c.passed is False]
    if not failed:
        passed = sum(c.passed is True for f in functions for c in f.checks)
        if passed and verdict[0] == "PASS":  # said, so the reason counts every check
            plural = "s" if passed != 1 else ""
            return verdict[0], (
                *verdict[1],
                f"; {passed} check{plural} of the stack's other functions within "
                f"{'their' if plural else 'its'} limit{plural}",
            )
        return verdict
    words = "; ".join(f"function '{f.id}': {c.name}: {c.message}" for f, c in failed)
    if verdict[0] == "FAIL":
        return "FAIL", (*verdict[1], f"; {words}")
    return "FAIL", (words,)


def function_warnings(functions: Sequence[FunctionRow]) -> tuple[str, ...]:
    """A function's failed check, as a warning (page 1 and the terminal)."""
    return tuple(
        f"function {f.id}: {c.name}: {c.message}"
        for f in functions
        for c in f.checks
        if c.passed is False
    )


def sequence_warnings(sequences: Sequence[SequenceResult]) -> tuple[str, ...]:
    """A sequence not run: why, as a warning (page 1 and the terminal)."""
    return tuple(
        f"sequence {s.id}: not run: {s.message}" for s in sequences if s.outcome == "NOT RUN"
    )


# ------------------------------------------------ measurements and calibration


def run_measurements(
    params: Parameters, t_end: float, progress: Progress = quiet
) -> MeasurementsResult | None:
    """The model at each Measurements run's conditions, beside what was measured."""
    test = params.acceptance
    if test is None:
        return None
    progress(f"comparing with {len(test.runs)} measured run(s)")
    return measurements_result(params, compare(params, test.runs, t_end))


def calibrate(
    path: str | Path, progress: Progress = quiet
) -> tuple[LoadedWorkbook, CalibrationResult]:
    """``bopreport calibrate``: fit the Calibration rows to the Measurements runs.

    Raises InputError (invalid workbook, or nothing to calibrate) or CalibrationError
    (exit 3: no converged fit, or a measured time out of reach inside the bounds).
    """
    progress("reading and validating the workbook")
    loaded, params = _load(path)
    test = params.acceptance
    if test is None or test.calibration is None:
        raise InputError(
            f"{loaded.path}: nothing to calibrate: the workbook needs a Measurements sheet "
            "with runs and a Calibration sheet naming the parameters to fit",
            file=str(loaded.path),
        )
    progress = _budget(progress, params)
    _, strictest = governing_limits(params)
    return loaded, calibration.calibrate(params, horizon(params, strictest), progress)


def write_calibration(loaded: LoadedWorkbook, fit: CalibrationResult, out_dir: str | Path) -> Path:
    """calibrated.xlsx (a copy of the input with the fitted values), the runs' trace files
    beside it (so the copy builds where it is) and calibration.json, as one set
    (OutputSet); the copy must validate, else nothing is written (exit 3). The input file
    itself is never opened for writing."""
    values = [(p.parameter, p.value, p.standard_error) for p in fit.parameters if p.fitted]
    left = [p.parameter for p in fit.parameters if not p.fitted]
    xlsx = calibrated_workbook(loaded.data, loaded.path, values, fit.fitted_to, left)
    assert loaded.parameters is not None and loaded.parameters.acceptance is not None
    runs = loaded.parameters.acceptance.runs
    source = {"input_file": loaded.path.name, "input_sha256": loaded.sha256}
    with OutputSet(out_dir, **source) as out:
        for name in dict.fromkeys(r.trace.file for r in runs if r.trace is not None):
            out.write_bytes(name, trace_path(name, loaded.path).read_bytes())
        out.write_bytes("calibrated.xlsx", xlsx)
        check = check_workbook(out.path("calibrated.xlsx"))
        if not check.ok:
            raise CalibrationError(
                "calibrated.xlsx would not validate (nothing was written): "
                + "; ".join(str(e) for e in check.errors[:3])
            )
        out.write_bytes("calibration.json", dumps(calibration_document(loaded, fit)).encode())
    return Path(out_dir)


def simulate_json(path: str | Path, progress: Progress = quiet) -> dict[str, Any]:
    """``bopreport simulate --json``: both scenarios and the opening, with the time checks."""
    return simulate_run(path, progress)[0]


def simulate_run(
    path: str | Path, progress: Progress = quiet
) -> tuple[
    dict[str, Any],
    LoadedWorkbook,
    dict[str, Result],
    tuple[ScenarioAnswer, ...],
    tuple[SequenceResult, ...],
    tuple[Notice, ...],
]:
    """``bopreport simulate``: the document, the workbook, the runs and their answers,
    the stack's sequences (none without a Sequences sheet) and the warnings, typed (the
    document carries them in SI words)."""
    loaded, params = _load(path)
    progress = _budget(progress, params)
    applicable, strictest = governing_limits(params)
    results, skipped = run_scenarios(params, horizon(params, strictest), progress)
    checks = time_checks(params, applicable, results)
    # the quasi-static answer (simulate runs no set-point search)
    answers = closing_answers(params, results, [], strictest)
    sequences = run_stack_sequences(loaded, params, progress)
    notices = all_notices(loaded, results) + seal_notices(params)
    notices += said(sequence_warnings(sequences))
    doc = simulate_document(loaded, results, skipped, checks, overall_verdict(checks))
    doc["warnings"] = [si_text(n) for n in notices]  # as in results.json
    doc["answers"] = [a.to_dict() for a in answers]
    if sequences:  # only for a workbook with sequences (docs/contract.md section 5)
        doc |= stack_sections(sequences)
    return doc, loaded, results, answers, sequences, notices


def closing_answers(
    params: Parameters,
    results: dict[str, Result],
    margins: Sequence[PressureMargin],
    strictest: Limit | None,
) -> tuple[ScenarioAnswer, ...]:
    """The one answer per closing scenario that ran."""
    by_id = {m.scenario: m for m in margins}
    return tuple(
        scenario_answer(params, results[sid], by_id.get(sid), strictest)
        for sid in CLOSING
        if sid in results
    )


def write_outputs(build: BuildResult, out_dir: str | Path, progress: Progress = quiet) -> Path:
    """Write report.pdf, results.json, one CSV per scenario and the plots into ``out_dir``.

    The files and their manifest.json replace the folder's content as one set
    (bopreport.outputs.OutputSet): a failure leaves an earlier report in ``out_dir``
    untouched, and files of an earlier build that this one does not write are gone.
    """
    doc = results_json(build)
    results_bytes = dumps(doc).encode("utf-8")
    progress("drawing the plots")
    # One draw per figure: SVG serves both the PDF (vector) and the plots/ folder.
    figures = {key: plots.to_svg(fig) for key, fig in plots.build_figures(build).items()}
    progress("rendering the PDF report")
    context = report.build_context(build)
    attachments = [
        report.ReportAttachment(
            build.loaded.path.name,
            build.loaded.data,  # the bytes validated and hashed, not the file as it is now
            "Input workbook the report was built from",
            "Source",
        ),
        report.ReportAttachment(
            "results.json",
            results_bytes,
            "Machine-readable results (docs/contract.md section 3)",
            "Data",
        ),
    ]
    source = {"input_file": build.loaded.path.name, "input_sha256": build.loaded.sha256}
    with OutputSet(out_dir, **source) as out:
        out.write_bytes("results.json", results_bytes)
        for sid, result in build.scenarios.items():
            header, rows = result.table()
            out.write_csv(f"{sid}.csv", header, rows)
        for key, svg in figures.items():
            out.write_bytes(f"plots/{key}.svg", svg)
        report.render_pdf(context, figures, attachments, out.path("report.pdf"))
        if isinstance(progress, Budget):
            progress.check()  # a render past the budget: nothing is committed
    return Path(out_dir)
