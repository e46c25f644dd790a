"""The template context: a BuildResult turned into finished strings (:func:`build_context`).

:class:`ReportContext` and the rows inside it are frozen dataclasses holding nothing but
strings, booleans and tuples. Every number is formatted and every unit chosen before the
template sees it; the templates compute nothing.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from bopreport.compliance.accumulator import PRECHARGE_MARGIN_SOURCE
from bopreport.compliance.line_model import cell_notes, page_one_line
from bopreport.report import answers as ans
from bopreport.report import (
    echo,
    labels,
    methods,
    pressure,
    schematic,
    sections,
    standards,
    summary,
)
from bopreport.report import measurements as meas
from bopreport.report import uncertainty as unc
from bopreport.report.echo import InputSheet
from bopreport.report.format import (
    DASH,
    fmt_bore,
    fmt_datetime,
    fmt_limit,
    fmt_pressure,
    fmt_run,
    prefs,
    scenario_title,
    text_or_dash,
    user_units,
)
from bopreport.report.methods import Method
from bopreport.report.pressure import MarginBlock, ShearBlock
from bopreport.report.sections import (
    AccumulatorRow,
    CheckRow,
    Field,
    FigureRef,
    PlotSection,
    ScenarioRow,
    SignOff,
)
from bopreport.report.stack import (
    FunctionTable,
    SequenceTable,
    StackPage,
    function_table,
    is_stack,
    sequence_tables,
    stack_page,
)
from bopreport.text.warnings import user_text

if TYPE_CHECKING:
    from bopreport.outcome import BuildResult, Check
    from bopreport.parameters import Project

# the PDF keywords: what the note is about (and the standards checked, from the checks)
_KEYWORDS = ("BOP", "ram closing time")


@dataclass(frozen=True)
class DocumentMeta:
    """What names the document: the PDF's metadata, the running header and footer, and
    page 1's title block (the report's other sections are ReportContext's)."""

    # PDF metadata
    title: str
    subject: str
    author: str
    keywords: str
    created: str  # ISO 8601, for the PDF metadata
    generator: str
    # running header and footer
    header_left: str
    header_right: str
    footer_left: str
    document_number: str  # Project.document_number ("": none; the header keeps its widths)
    # (1) title block
    project: str
    bop_id: str
    function: str
    revision: str
    date: str
    title_block: tuple[tuple[Field, ...], ...]  # rows of one or two label/value pairs


@dataclass(frozen=True)
class ReportContext:
    """Everything the templates print, already formatted. Nothing here is a number."""

    # the document: its metadata, running header and footer, and title block
    doc: DocumentMeta
    # (2) summary
    verdict: str  # "PASS" | "FAIL"
    verdict_class: str  # "pass" | "fail"
    verdict_reason: str
    research_options: tuple[str, ...]  # options that make the result less conservative
    line_warnings: tuple[str, ...]  # lumped times the segmented check found optimistic
    checks: tuple[CheckRow, ...]
    checks_empty: str
    limit_set: str  # the set checked and why
    any_secondary: bool
    secondary_note: str
    scenarios: tuple[ScenarioRow, ...]
    stalls: tuple[Field, ...]  # label ("Stall", "Not credited", ...) and statement
    not_run: tuple[str, ...]
    # (3) margins
    margins: tuple[MarginBlock, ...]
    margin_table: pressure.MarginTable | None
    shear: ShearBlock | None
    shear_absent: str
    accumulator: tuple[AccumulatorRow, ...]
    accumulator_absent: str
    # 30 CFR 250.731(a)(4)/(5) quantities; stack sizing
    precharge_margin_source: str
    regulatory: standards.RegulatoryBlock | None
    sizing: standards.SizingBlock | None
    sizing_absent: str
    # (4) plots
    plot_sections: tuple[PlotSection, ...]
    curve_figures: tuple[FigureRef, ...]
    # (5) inputs
    input_file: str
    input_sha256: str
    defaults_used: tuple[str, ...]
    validation_warnings: tuple[Field, ...]
    inputs: tuple[InputSheet, ...]
    # (6) method
    method: Method
    build_warnings: tuple[str, ...]
    # (7) sign-off
    signoff: tuple[SignOff, ...]
    # the applied limit rows, confirmed against the standard's text or still to confirm
    # (page 1 lists the latter, the sign-off names who confirmed the former)
    confirmations: standards.LimitConfirmations
    # the FAT/SAT test record: the measured runs, or blank steps to fill in at the test
    test_record: meas.TestRecord
    # the Uncertainty sheet's study; None without one
    uncertainty: unc.UncertaintySection | None = None
    quantile_cells: tuple[str, ...] = ()  # the checks table's second column, per check
    # the Measurements sheet; None without one
    measurements: meas.MeasurementsSection | None = None
    # page 1's conditions and answers, the revisions, the circuit schematic;
    # the operator-pressure statement
    conditions: tuple[summary.Condition, ...] = ()
    answers: tuple[summary.AnswerRow, ...] = ()
    revisions: tuple[summary.RevisionRow, ...] = ()
    schematic_uri: str = ""
    operator: str = ""
    operator_class: str = ""
    operator_brief: str = ""  # a stack's page 1: the statement without the surge's account
    required_volume_note: str = ""  # what "Required volume" is
    # what each figure answers (report.labels)
    limit_sources: tuple[CheckRow, ...] = ()
    seal_floor_note: str = ""
    accumulator_scope: str = ""
    accumulator_note: str = ""
    sizing_scope: str = ""
    # the stack's sequences (section 2.6; none for a one-function workbook)
    sequences: tuple[SequenceTable, ...] = ()
    # the stack's functions, 30 CFR 250.731(a)(4)/(5) (section 2.7; a Functions sheet)
    functions: FunctionTable | None = None
    # page 1 of a stack (report.stack.is_stack): every function and sequence in one
    # table, and the conditions that need attention (flagged); the simulated function's
    # other conditions and its answers then open section 1.2. None: the one-function page
    stack: StackPage | None = None
    attention: tuple[summary.Condition, ...] = ()

    @property
    def figure_keys(self) -> tuple[str, ...]:
        """Every figure key the template will ask for."""
        keys = [s.figure.key for s in self.sequences if s.figure is not None]
        keys += [f.key for s in self.plot_sections for f in s.figures]
        keys += [f.key for f in self.curve_figures]
        if self.uncertainty is not None:
            keys += [self.uncertainty.tornado_key, self.uncertainty.cdf_key]
        if self.measurements is not None:
            keys += self.measurements.figure_keys
        return tuple(keys)


def _keywords(proj: Project, checks: tuple[Check, ...]) -> str:
    standards = dict.fromkeys(c.standard for c in checks)
    named = (proj.document_number, proj.bop_id, proj.project_name, "FAT/SAT")
    return ", ".join(k for k in (*_KEYWORDS, *standards, *named) if k)


def _subject(proj: Project, verdict: str, checks: tuple[Check, ...]) -> str:
    """The PDF's subject: the standards whose limits were checked, none named that was not."""
    names = list(dict.fromkeys(c.standard for c in checks))
    against = (
        "checked against "
        + (" and ".join(names) if len(names) < 3 else ", ".join(names[:-1]) + " and " + names[-1])
        if names
        else "no time limit applied"
    )
    return (
        f"Simulated closing and seal time of {proj.bop_id or 'the BOP'} "
        f"({proj.function or 'ram close'}) {against}: {verdict}"
    )


def _title_block(build: BuildResult, date: str, revision: str) -> tuple[tuple[Field, ...], ...]:
    """Rows of one or two label/value pairs under the title."""
    proj = build.parameters.project
    stack = f"{proj.stack_type} stack, {proj.ram_type.replace('_', ' ')} {proj.preventer}"
    bore = fmt_bore(proj.bore_size)
    depth = fmt_run(proj.water_depth) if proj.water_depth else fmt_run(0.0)
    rated = fmt_pressure(proj.rated_working_pressure)
    document = (Field("Document number", proj.document_number),) if proj.document_number else ()
    return (
        (Field("Project", text_or_dash(proj.project_name)),),
        *((document,) if document else ()),
        (
            Field("BOP", text_or_dash(proj.bop_id)),
            Field("Function", text_or_dash(proj.function)),
        ),
        (Field("Preventer", f"{stack}, bore {bore}, rated {rated}"),),
        (Field("Water depth", depth), Field("Revision", revision)),
        (
            Field("Prepared by", text_or_dash(proj.prepared_by)),
            Field("Checked by", text_or_dash(proj.checked_by)),
        ),
        (
            Field("Date", text_or_dash(date)),
            Field("Built", text_or_dash(fmt_datetime(build.created))),
        ),
        (
            Field("Tool", f"bopreport {build.tool_version}"),
            Field("Input file", Path(build.loaded.path).name),
        ),
        (Field("Input SHA-256", build.loaded.sha256, "sha"),),
    )


def _figure_count(
    plot_sections: tuple[PlotSection, ...],
    curves: tuple[FigureRef, ...],
    sequences: tuple[SequenceTable, ...],
) -> int:
    timelines = sum(s.figure is not None for s in sequences)
    return sum(len(s.figures) for s in plot_sections) + len(curves) + timelines


def build_context(build: BuildResult) -> ReportContext:
    """Every value the report prints, formatted in the units the workbook was filled in.

    Raises ValueError on a non-finite number."""
    with user_units(ans.unit_prefs(build.loaded)):
        return _build_context(build)


def _noted(row, sid: str, notes: dict[tuple[str, str], str]):
    """A table row (page 1's answers, section 1.2's scenarios) with the line model's note
    beside each lumped time that the segmented check found optimistic."""
    changes = {
        q: f"{getattr(row, q)} ({notes[(sid, q)]})"
        for q in ("closing_time", "seal_time")
        if (sid, q) in notes
    }
    return dataclasses.replace(row, **changes) if changes else row


def _build_context(build: BuildResult) -> ReportContext:
    p = build.parameters
    proj = p.project
    loaded = build.loaded
    file_name = Path(loaded.path).name
    date = proj.date or (build.created[:10] if build.created else "")
    revision = proj.revision or DASH
    verdict = build.verdict
    if verdict not in ("PASS", "FAIL"):
        raise ValueError(f"verdict must be PASS or FAIL, not {verdict!r}")
    checks = tuple(sections.check_row(c) for c in build.checks)
    statements = ans.stall_statements(build)
    # a stalled scenario's checks point at its one stall statement (section 1) instead of
    # repeating the solver's SI message
    checks = tuple(
        dataclasses.replace(row, message=ans.check_message(c, statements))
        for row, c in zip(checks, build.checks, strict=True)
    )
    scenarios, stalls, not_run = sections.scenario_rows(build, statements)
    notes = cell_notes(p, build.line_checks)
    by_title = {scenario_title(sid): sid for sid in build.scenarios}
    scenarios = [_noted(row, row.id, notes) for row in scenarios]
    operator, operator_css = summary.operator_text(build.operator_pressure)
    # section 2.6's timelines are the first figures, section 3's follow
    sequences = sequence_tables(build.sequences)
    first = 1 + sum(t.figure is not None for t in sequences)
    plot_sections, curves = sections.plot_sections(build, statements, first)
    figure_count = _figure_count(plot_sections, curves, sequences)
    margins = tuple(pressure.margin_block(m, build) for m in build.pressure_margins)
    sha = loaded.sha256[:12]
    doc = f"{proj.document_number} " if proj.document_number else ""
    # one line of running header: with a document number beside it (which identifies the
    # document) the project alone, else the project and the BOP; the template cuts the
    # rest with an ellipsis (page 1 gives both in full)
    named = (proj.project_name or proj.bop_id,) if doc else (proj.project_name, proj.bop_id)
    header_left = " \u00b7 ".join(x for x in named if x)
    title = f"Ram BOP closing-time calculation: {proj.project_name} {proj.bop_id}".strip()
    # a stack's page 1 is its table; the flagged conditions stay beside it (every
    # warning on page 1), the simulated function's others move to section 1.2
    stack = stack_page(build) if is_stack(build) else None
    conditions = summary.conditions(build, sequences=stack is None)
    attention: tuple[summary.Condition, ...] = ()
    if stack is not None:
        attention = tuple(x for x in conditions if x.css == "fail")
        conditions = tuple(x for x in conditions if x.css != "fail")
    return ReportContext(
        doc=DocumentMeta(
            # the document number leads the PDF's title (the metadata a document register reads)
            title=f"{doc}Rev. {revision}: {title}" if doc else title,
            subject=_subject(proj, verdict, build.checks),
            author=proj.prepared_by or "bopreport",
            keywords=_keywords(proj, build.checks),
            created=build.created or "",
            generator=f"bopreport {build.tool_version}",
            header_left=header_left or file_name,
            header_right=f"{doc}Rev. {revision} \u00b7 {date or DASH}",
            footer_left=f"{file_name} \u00b7 SHA-256 {sha}\u2026 \u00b7 verdict {verdict}",
            document_number=proj.document_number,
            project=proj.project_name,
            bop_id=proj.bop_id,
            function=proj.function,
            revision=revision,
            date=date or DASH,
            title_block=_title_block(build, date, revision),
        ),
        verdict=verdict,
        verdict_class="pass" if verdict == "PASS" else "fail",
        verdict_reason=sections.verdict_words(build),
        research_options=methods.research_options(p),
        line_warnings=tuple(
            w for w in (page_one_line(p, build.checks, build.line_checks),) if w is not None
        ),
        checks=checks,
        checks_empty="" if checks else sections.CHECKS_EMPTY,
        limit_set=build.limit_set_reason or build.limit_set,
        any_secondary=any(c.secondary for c in checks),
        secondary_note=sections.SECONDARY_NOTE,
        scenarios=tuple(scenarios),
        stalls=tuple(stalls),
        not_run=tuple(not_run),
        margins=margins,
        margin_table=pressure.margin_table(margins, build.pressure_margins),
        shear=None
        if build.shear is None
        else pressure.shear_block(
            build.shear, statements.get("scenario_2"), build.scenarios.get("scenario_2")
        ),
        shear_absent=pressure.SHEAR_ABSENT if build.shear is None else "",
        accumulator=tuple(sections.accumulator_row(a) for a in build.accumulator),
        accumulator_absent=sections.accumulator_absent(build),
        precharge_margin_source=PRECHARGE_MARGIN_SOURCE,
        regulatory=standards.regulatory_block(build.regulatory),
        sizing=standards.sizing_block(build.sizing),
        sizing_absent=standards.SIZING_ABSENT if build.sizing is None else "",
        plot_sections=plot_sections,
        curve_figures=curves,
        input_file=file_name,
        input_sha256=loaded.sha256,
        defaults_used=echo.defaults_with_values(build) or tuple(p.defaults_used),
        validation_warnings=tuple(
            sections.Field(i.location or "workbook", i.message) for i in loaded.warnings
        ),
        inputs=echo.input_sheets(build),
        method=methods.method(build),
        build_warnings=user_text(build.notices, build.scenarios, prefs()),
        signoff=sections.signoff(build),
        confirmations=standards.limit_confirmations(build.applied_limits),
        test_record=_test_record(build),
        uncertainty=None
        if build.uncertainty is None
        else unc.section(build.uncertainty, 1 + figure_count),
        quantile_cells=tuple(unc.quantile_cell(build.uncertainty, c) for c in build.checks),
        measurements=_measurements(build, 1 + figure_count),
        conditions=conditions,
        answers=tuple(
            _noted(row, by_title.get(row.title, ""), notes)
            for row in summary.answer_rows(
                build, {r.id: (r.status, r.status_class) for r in scenarios}
            )
        ),
        revisions=summary.revisions(build, date),
        schematic_uri=schematic.circuit_uri(p),
        operator=operator,
        operator_class=operator_css,
        operator_brief=_operator_brief(build, operator) if stack is not None else "",
        required_volume_note=summary.required_volume_note(build),
        limit_sources=labels.limit_sources(checks),
        seal_floor_note=labels.seal_floor_note(build),
        accumulator_scope=labels.accumulator_scope(build)[0],
        accumulator_note=labels.accumulator_scope(build)[1],
        sizing_scope=labels.sizing_scope(build),
        sequences=sequences,
        functions=function_table(build.functions),
        stack=stack,
        attention=attention,
    )


def _operator_brief(build: BuildResult, full: str) -> str:
    """The operator-pressure statement for a stack's page 1: without the surge's account,
    which section 1.2 gives in full."""
    brief, _ = summary.operator_text(build.operator_pressure, detail=False)
    return brief if brief == full else f"{brief} Section 1.2 explains the surge."


def _test_record(build: BuildResult) -> meas.TestRecord:
    """The Measurements sheet's runs, else a blank close and open per function of the bank."""
    if build.measurements is not None:
        return meas.section(build.measurements, 0).record
    p = build.parameters
    names = tuple(f.function for f in p.functions) or (p.project.function or "this function",)
    timed = [lim for lim in build.applied_limits if lim.quantity == "response_time"]
    strictest = min((lim.limit for lim in timed), default=None)
    return meas.blank_record(names, "" if strictest is None else fmt_limit(strictest))


def _measurements(build: BuildResult, first: int) -> meas.MeasurementsSection | None:
    """The acceptance-test section, numbered after the uncertainty study's two figures."""
    if build.measurements is None:
        return None
    return meas.section(build.measurements, first + (2 if build.uncertainty else 0))
