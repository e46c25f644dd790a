"""The stack in words: the sequences' timeline lines the terminal prints (and the
report's table rows), and the functions' 30 CFR 250.731(a)(4)/(5) table (a line per
function on the terminal, section 2.7), in the units the workbook was filled in."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from bopreport.outcome.stack import FunctionRow, MinimumBank, SequenceResult, SequenceStepResult
from bopreport.report.figures import timeline_caption, timelined
from bopreport.report.format import DASH, fmt_p, fmt_volume, or_dash, prefs, simulated_name
from bopreport.report.sections import FigureRef
from bopreport.text.findings import sentence, step_failure, step_text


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
        return (
            f"every step reached its end (closes sealed, opens fully open) in "
            f"{_t(seq.total_time_s)}; {banks}; no limit names this sequence"
        )
    failed = next((s for s in seq.steps if s.step == seq.first_failed_step), None)
    why = seq.message if failed is None else step_failure(failed, prefs())
    return f"FAIL at step {seq.first_failed_step}: {why}; {banks}"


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
