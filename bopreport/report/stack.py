"""The stack in words: the sequences' timeline lines the terminal prints (and the
report's table rows), and the functions' 30 CFR 250.731(a)(4)/(5) table (a line per
function on the terminal, section 2.7), in the units the workbook was filled in."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from bopreport.outcome.stack import (
    FunctionCheck,
    FunctionRow,
    MinimumBank,
    SequenceResult,
    SequenceStepResult,
)
from bopreport.report.figures import timeline_caption, timelined
from bopreport.report.format import (
    DASH,
    SECONDARY_MARK,
    fmt_limit,
    fmt_p,
    fmt_seconds,
    fmt_time,
    fmt_volume,
    fmt_volume_number,
    or_dash,
    prefs,
    simulated_name,
    volume_unit,
)
from bopreport.report.sections import FigureRef, governing_check
from bopreport.text.findings import sentence, step_failure, step_text

if TYPE_CHECKING:
    from bopreport.outcome import BuildResult, Check

# what a sequence that ran to its end reached, and why it is not called a PASS (the
# terminal, page 1 and section 2.6 say the same)
REACHED_END = "every step reached its end (closes sealed, opens fully open)"
NO_SEQUENCE_LIMIT = "no limit names this sequence"


def _failing(m: MinimumBank) -> str:
    """The failing trial's step outcome in the report's units."""
    if m.failing_finding is None:
        return m.failing_message
    return sentence(m.failing_finding, prefs())


def _t(seconds: float | None) -> str:
    return "-" if seconds is None else f"{seconds:.2f} s"


def step_row(s: SequenceStepResult) -> list[str]:
    """One step as table cells: step, function, action, start, close, seal, end, fluid
    drawn, bank before -> after, outcome."""
    return [
        s.step,
        s.function,
        s.action,
        _t(s.start_s),
        _t(s.closing_time_s),
        _t(s.seal_time_s),
        _t(s.end_s),
        fmt_volume(s.fluid_drawn_m3),
        f"{fmt_p(s.bank_pressure_before_pa)} -> {fmt_p(s.bank_pressure_after_pa)}",
        step_word(s),
    ]


def step_word(s: SequenceStepResult) -> str:
    """A step's result: what it reached (sealed, opened), else its outcome."""
    if s.outcome == "PASS":
        return "sealed" if s.action == "close" else "opened"
    return s.outcome


def sequence_summary(seq: SequenceResult) -> str:
    """One sentence per sequence, the same on the terminal, page 1 and section 2.6. A
    sequence that ran to its end is not called a PASS: no limit names a sequence (none
    with a public source), so it says what the steps reached."""
    if seq.outcome == "NOT RUN":
        return f"NOT RUN: {seq.message}"
    banks = "; ".join(
        f"bank {b.id} {fmt_p(b.initial_pressure_pa)} -> {fmt_p(b.final_pressure_pa)}"
        for b in seq.banks
    )
    if seq.outcome == "PASS":
        return f"{REACHED_END} in {_t(seq.total_time_s)}; {banks}; {NO_SEQUENCE_LIMIT}"
    return f"FAIL at step {seq.first_failed_step}: {_failure(seq)}; {banks}"


def _failure(seq: SequenceResult) -> str:
    """Why a sequence failed, its first failed step's outcome in the report's units."""
    failed = next((s for s in seq.steps if s.step == seq.first_failed_step), None)
    return seq.message if failed is None else step_failure(failed, prefs())


def minimum_bank_line(m: MinimumBank) -> str:
    """The minimum-bank study of one bank in one sentence (terminal and section 2.6)."""
    if m.minimum is None:
        return (
            f"minimum bank '{m.bank}': no bottle count up to {m.ceiling} makes every step "
            f"reach its end ({m.entered} entered): more gas alone does not make this "
            "sequence seal (see the failed step: a set point, another bank, the function)"
        )
    short = m.minimum - m.entered
    state = (
        f"{m.entered} entered, short by {short}"
        if short > 0
        else f"{m.entered} entered, {-short} to spare"
    )
    below = ""
    if m.failing_step is not None and m.minimum > 1:
        said = f": {_failing(m)}" if m.failing_message else " fails"
        below = f"; with {m.minimum - 1}, step {m.failing_step}{said}"
    return (
        f"minimum bank '{m.bank}': {m.minimum} bottles for every step to reach its end "
        f"({state}{below}; {m.runs} more runs of the sequence)"
    )


def _short(parameter: str) -> str:
    return parameter.rpartition(".")[2]


def _corner_words(seq: SequenceResult) -> str:
    """``worst corner 15.45 s (all 2 run, kinematic_viscosity high)``, or where a step
    failed at it; a normal or lognormal row stands at 2 sigma: not a bound."""
    u = seq.uncertainty
    w = None if u is None else u.worst
    if w is None:
        return ""
    how = f"all {w.runs} run" if w.how == "all corners" else "by the one-at-a-time runs"
    where = ", ".join(f"{_short(p)} {end}" for p, end, _ in w.corner)
    bound = "" if w.bounded else f"; {', '.join(map(_short, w.unbounded))} at 2 sigma: not a bound"
    if w.total_time is None:
        return (
            f"worst corner: step {w.first_failed_step or '?'} failed ({w.failed} "
            f"corner{'s' * (w.failed != 1)} with a failed step; {how}, {where}{bound})"
        )
    return f"worst corner {_t(w.total_time)} ({how}, {where}{bound})"


def spread_line(seq: SequenceResult) -> str:
    """The Uncertainty sheet's spread of a sequence's total time in one sentence
    (terminal and section 2.6); "" when none was run. A sample with a failed step is
    counted, never given a time; no limit names a sequence, so it is no verdict."""
    u = seq.uncertainty
    if u is None:
        return ""
    if not u.ran:
        return f"total-time uncertainty {u.note}"
    level = f"p{round(100 * u.confidence):d}"
    if u.reached:
        n = (
            f"{u.samples} samples"
            if u.reached == u.samples
            else f"the {u.reached} of {u.samples} samples that reached their end"
        )
        head = (
            f"total time {level} {_t(u.quantile_total_time)} over {n} (p05 "
            f"{_t(u.total.p05)}, p50 {_t(u.total.p50)}; at the workbook values "
            f"{_t(u.nominal_total_time)})"
        )
    else:
        head = f"total time: none of {u.samples} samples reached its end"
    counts = [f"{n} sample{'s' * (n != 1)} failed step {step}" for step, n in u.failed_steps]
    if u.not_simulated:
        counts.append(f"{u.not_simulated} could not be simulated")
    if not counts:
        counts.append("no sample failed a step")
    elif u.reached:
        counts[-1] += " (not in the quantiles)"
    applied = [i.parameter for i in u.inputs if i.applied_to]
    left = [i.parameter for i in u.inputs if not i.applied_to]
    rows = f"rows applied: {', '.join(applied)}"
    if left:
        rows += f"; not applied: {', '.join(left)} (results.json says why)"
    parts = [head, ", ".join(counts), _corner_words(seq), rows]
    parts.append("information, not a verdict: no limit names a sequence")
    return "; ".join(p for p in parts if p)


STEP_HEADER = (
    "step",
    "function",
    "action",
    "start",
    "closed / opened",
    "sealed",
    "end",
    "fluid drawn",
    "bank",
    "result",
)


def timeline_lines(sequences: Sequence[SequenceResult]) -> list[str]:
    """Each sequence's verdict line, then a line per step (times from the sequence's
    start; closed and sealed from the step's command)."""
    lines = []
    for seq in sequences:
        if seq.outcome == "NOT RUN":
            lines.append(f"sequence {seq.id}: NOT RUN: {seq.message}")
            continue
        lines.append(f"sequence {seq.id}: {sequence_summary(seq)}")
        for s in seq.steps:
            if s.action == "close":
                timing = f"closed {_t(s.closing_time_s)}, sealed {_t(s.seal_time_s)}"
            else:
                timing = f"opened {_t(s.closing_time_s)}"
            lines.append(
                f"  {step_word(s)}  {s.step} {s.function} {s.action} at {_t(s.start_s)}: "
                f"{timing}, ends {_t(s.end_s)}; drew {fmt_volume(s.fluid_drawn_m3)}, bank "
                f"{fmt_p(s.bank_pressure_before_pa)} -> {fmt_p(s.bank_pressure_after_pa)}"
            )
            if s.outcome != "PASS":
                lines.append(f"        {step_text(s, prefs())}")
        lines += [f"  {minimum_bank_line(m)}" for m in seq.minimum_banks]
    return lines


def spread_lines(sequences: Sequence[SequenceResult]) -> list[str]:
    """The terminal's line per sequence with a total-time spread, printed beside the
    scenario study's lines."""
    return [f"sequence {s.id}: {spread_line(s)}" for s in sequences if s.uncertainty is not None]


@dataclass(frozen=True)
class SequenceTable:
    """A sequence's timeline as the report prints it (section 2.6)."""

    id: str
    summary: str  # sequence_summary
    status_class: str  # "pass" / "fail" / ""
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    notes: tuple[str, ...]  # the failed steps' messages, or why it was not run
    figure: FigureRef | None = None  # its timeline (bars and bank pressure); None: not run
    minimum_banks: tuple[str, ...] = ()  # the minimum-bank study, a line per bank
    spread: str = ""  # the Uncertainty sheet's spread of its total time (spread_line)


def sequence_tables(
    sequences: Sequence[SequenceResult], first_figure: int = 1
) -> tuple[SequenceTable, ...]:
    """Each sequence's table and timeline figure, the figures numbered from
    ``first_figure`` (section 2.6 comes before section 3's figures); call inside
    ``user_units`` (the workbook's units)."""
    keys = {id(seq): key for key, seq in timelined(sequences)}
    number = first_figure
    out = []
    for seq in sequences:
        if seq.outcome == "NOT RUN":
            out.append(SequenceTable(seq.id, "NOT RUN", "", STEP_HEADER, (), (seq.message,)))
            continue
        notes = tuple(
            f"Step {s.step}: {step_text(s, prefs())}" for s in seq.steps if s.outcome != "PASS"
        )
        figure = None
        if id(seq) in keys:
            figure = FigureRef(keys[id(seq)], str(number), timeline_caption(seq))
            number += 1
        out.append(
            SequenceTable(
                seq.id,
                sequence_summary(seq),
                "pass" if seq.outcome == "PASS" else "fail",
                STEP_HEADER,
                tuple(tuple(step_row(s)) for s in seq.steps),
                notes,
                figure,
                tuple(minimum_bank_line(m) for m in seq.minimum_banks),
                spread_line(seq),
            )
        )
    return tuple(out)


# ------------------------------------------------------------------ functions[]


def _check_word(row: FunctionRow) -> str:
    """The function's checks in one word: FAIL, PASS, or n/a (none applied)."""
    results = [c.passed for c in row.checks]
    if False in results:
        return "FAIL"
    if True in results:
        return "PASS"
    return "n/a" if row.checks else DASH


def function_line(row: FunctionRow) -> str:
    """One function as the terminal prints it: times (or why not), volumes, setting."""
    if row.closing_time_s is None:
        times = row.times_basis.split(":")[0]
    elif not row.simulated:
        times = f"closed {_t(row.closing_time_s)} (given)"
    else:
        times = f"closed {_t(row.closing_time_s)}, sealed {_t(row.seal_time_s)}"
        times += f", opened {_t(row.opening_time_s)}" if row.opening_time_s is not None else ""
    setting = or_dash(row.regulator_setting_to_seal_pa, fmt_p)
    volumes = "/".join(
        or_dash(v, fmt_volume)
        for v in (row.close_volume_m3, row.seal_volume_m3, row.open_volume_m3)
    )
    check = "".join(f"; {c.name}: {c.message}" for c in row.checks)
    bank = f" on {row.bank}" if row.bank else ""
    name = simulated_name(row.id, row.simulated)
    return (
        f"function {name} ({row.kind}{bank}): {times}; close/seal/open {volumes}; "
        f"seals at {setting}{check}"
    )


def function_lines(rows: Sequence[FunctionRow]) -> list[str]:
    """A line per function of the Functions sheet (none for a one-function workbook)."""
    return [function_line(r) for r in rows]


FUNCTION_HEADER = (
    "function",
    "kind",
    "bank",
    "closed",
    "sealed",
    "opened",
    "close",
    "seal",
    "open",
    "setting to seal",
    "check",
)


@dataclass(frozen=True)
class FunctionTable:
    """The 30 CFR 250.731(a)(4)/(5) table of the stack (section 2.7)."""

    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    row_classes: tuple[str, ...]
    notes: tuple[str, ...]  # each function's bases, and each check's message


def function_table(rows: Sequence[FunctionRow]) -> FunctionTable | None:
    """The table of section 2.7; call inside ``user_units``. None without functions."""
    if not rows:
        return None
    cells, classes, notes = [], [], []
    for r in rows:
        cells.append(
            (
                simulated_name(r.id, r.simulated),
                r.kind + (f" x{r.count}" if r.count != 1 else ""),
                r.bank or DASH,
                _t(r.closing_time_s) if r.closing_time_s is not None else "not simulated",
                _t(r.seal_time_s),
                _t(r.opening_time_s),
                or_dash(r.close_volume_m3, fmt_volume),
                or_dash(r.seal_volume_m3, fmt_volume),
                or_dash(r.open_volume_m3, fmt_volume),
                or_dash(r.regulator_setting_to_seal_pa, fmt_p),
                _check_word(r),
            )
        )
        classes.append({"FAIL": "fail", "PASS": "pass"}.get(_check_word(r), "info"))
        notes.append(
            f"{r.id}: times {r.times_basis}. Volumes: {r.volumes_basis}. Setting: "
            f"{r.regulator_setting_basis}."
        )
        notes += [f"{r.id}: {c.name}: {c.message} ({c.source})." for c in r.checks]
    masp = rows[0]
    notes.append(f"MASP used: {fmt_p(masp.masp_pa)}, {masp.masp_basis}.")
    return FunctionTable(FUNCTION_HEADER, tuple(cells), tuple(classes), tuple(notes))


# ------------------------------------------------------------------ page 1 of a stack


def is_stack(build: BuildResult) -> bool:
    """A workbook that describes a stack (Banks, Regulators or Sequences rows), or whose
    build ran sequences: its page 1 is the stack's table (:func:`stack_page`). A
    Functions sheet alone (a bank's functions for its sizing) leaves the one-function page."""
    return build.parameters.stack is not None or bool(build.sequences)


@dataclass(frozen=True)
class StackFunctionLine:
    """One function on a stack's page 1: times [s] and volumes as numbers in the units
    the header names, the governing limit with its source, and the result."""

    name: str
    kind: str
    close: str
    seal: str
    open: str
    close_volume: str
    open_volume: str
    limit: str
    result: str  # "PASS" | "FAIL" | "not checked"
    result_class: str  # "pass" | "fail" | "info"


@dataclass(frozen=True)
class StackSequenceLine:
    """One sequence on a stack's page 1: its steps, total time [s] and what it reached."""

    name: str
    steps: str
    total: str
    result: str  # the words of sequence_summary, without the banks (section 2.6 has them)
    result_class: str  # "" (ran to its end: no limit names it) | "fail"


@dataclass(frozen=True)
class StackPage:
    """Page 1 of a stack: every function, then every sequence, in one table."""

    function_header: tuple[str, ...]
    functions: tuple[StackFunctionLine, ...]
    sequence_header: tuple[str, ...]
    sequences: tuple[StackSequenceLine, ...]
    notes: tuple[str, ...]


NOT_CHECKED = "not checked"


def _source_id(source: str) -> str:
    """The document a stack check's source names: its words before the first colon
    (compliance.regulatory writes them 'API Std 53: what it says; where restated')."""
    return source.split(":", 1)[0].strip()


def _stack_check_limit(checks: Sequence[FunctionCheck]) -> tuple[str, bool]:
    """(the governing limit with its source, from a secondary source) of a function's
    own checks: the strictest failing one, else the applied one nearest its limit, else
    the first with a limit; a dash without one."""
    failing = [c for c in checks if c.passed is False and c.limit_s is not None]
    applied = [c for c in checks if c.passed is True and c.limit_s is not None]
    known = [c for c in checks if c.limit_s is not None]
    if failing:
        c = min(failing, key=lambda k: k.limit_s or 0.0)
    elif applied:
        c = min(applied, key=lambda k: (k.limit_s - (k.value_s or 0.0)) / (k.limit_s or 1.0))
    elif known:
        c = known[0]
    else:
        return DASH, False
    secondary = c.evidence != "primary"
    mark = f" {SECONDARY_MARK}" if secondary else ""
    if c.standard:  # a limit row: the number as the standard writes it
        return f"{fmt_limit(c.limit_s or 0.0)}{mark} ({c.standard})", secondary
    return f"{fmt_time(c.limit_s or 0.0)}{mark} ({_source_id(c.source)})", secondary


def _scenario_check_limit(checks: Sequence[Check]) -> tuple[str, bool]:
    """(the governing limit with its standard and edition, from a secondary source) of
    the simulated function's scenario checks (page 1's answers table quotes the same)."""
    c = governing_check(checks)
    if c is None:
        return DASH, False
    mark = f" {SECONDARY_MARK}" if c.secondary_source else ""
    edition = c.edition.split(",")[0].strip()
    return f"{fmt_limit(c.limit)}{mark} ({c.standard} {edition})", c.secondary_source


def _result(passed: Sequence[bool | None]) -> tuple[str, str]:
    """(word, css) of a function's checks: FAIL when one fails, PASS when one passes and
    none fails, not checked when none was applied (or there are none)."""
    if False in passed:
        return "FAIL", "fail"
    if True in passed:
        return "PASS", "pass"
    return NOT_CHECKED, "info"


def _function_line(
    row: FunctionRow, scenario_checks: Sequence[Check]
) -> tuple[StackFunctionLine, bool]:
    """A function's page-1 line; the simulated function's limit and result are its
    scenarios' checks (the verdict's) with its own."""
    own = tuple(scenario_checks) if row.simulated else ()
    limit, secondary = _scenario_check_limit(own) if own else _stack_check_limit(row.checks)
    word, css = _result([c.passed for c in own] + [c.passed for c in row.checks])
    line = StackFunctionLine(
        name=simulated_name(row.id, row.simulated),
        kind=row.kind + (f" x{row.count}" if row.count != 1 else ""),
        close=or_dash(row.closing_time_s, fmt_seconds),
        seal=or_dash(row.seal_time_s, fmt_seconds),
        open=or_dash(row.opening_time_s, fmt_seconds),
        close_volume=or_dash(row.close_volume_m3, fmt_volume_number),
        open_volume=or_dash(row.open_volume_m3, fmt_volume_number),
        limit=limit,
        result=word,
        result_class=css,
    )
    return line, secondary


def sequence_result(seq: SequenceResult) -> tuple[str, str]:
    """(words, css) of a sequence on page 1: :func:`sequence_summary`'s words without
    the banks' pressures. One that ran to its end is not called a PASS: no limit names
    a sequence."""
    if seq.outcome == "NOT RUN":
        return f"NOT RUN: {seq.message}", "fail"
    if seq.outcome == "PASS":
        return f"{REACHED_END}; {NO_SEQUENCE_LIMIT}", ""
    return f"FAIL at step {seq.first_failed_step}: {_failure(seq)}", "fail"


def stack_page(build: BuildResult) -> StackPage:
    """Page 1's table of a stack: a line per Functions row (functions[]), then a line
    per sequence (sequences[]); call inside ``user_units`` (the workbook's units)."""
    lines, secondary = [], False
    for row in build.functions:
        line, marked = _function_line(row, build.checks)
        lines.append(line)
        secondary = secondary or marked
    spec = build.parameters.stack
    counts: dict[str, int] = {}
    for step in spec.sequences if spec is not None else ():
        counts[step.sequence] = counts.get(step.sequence, 0) + 1
    sequences = []
    for seq in build.sequences:
        words, css = sequence_result(seq)
        steps = counts.get(seq.id, len(seq.steps))
        sequences.append(
            StackSequenceLine(
                seq.id, str(steps), or_dash(seq.total_time_s, fmt_seconds), words, css
            )
        )
    unit = volume_unit()
    dagger = f" {SECONDARY_MARK} Limit not read in the standard's own text." if secondary else ""
    notes = (
        "Times from each function's command: the simulated function's from section 1.2, "
        "the others' from the sequence steps of section 2.6; a dash: not simulated (section "
        "2.7 says why). Limit and result: the simulated function's checks (section 1.1), the "
        f"others' own (section 2.7). Total: a sequence's first command to its end.{dagger}",
    )
    return StackPage(
        function_header=(
            "Function",
            "Kind",
            "Close [s]",
            "Seal [s]",
            "Open [s]",
            f"Close volume [{unit}]",
            f"Open volume [{unit}]",
            "Limit (source)",
            "Result",
        ),
        functions=tuple(lines),
        sequence_header=("Sequence", "Steps", "Total [s]", "Result"),
        sequences=tuple(sequences),
        notes=notes,
    )
