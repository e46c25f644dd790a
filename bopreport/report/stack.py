"""The stack's sequences in words: the timeline lines the terminal prints (and the
report's table rows), in the units the workbook was filled in."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from bopreport.outcome.stack import SequenceResult, SequenceStepResult
from bopreport.report.format import fmt_p, fmt_volume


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
    return f"FAIL at step {seq.first_failed_step}: {seq.message}; {banks}"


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
                lines.append(f"        {s.message}")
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


def sequence_tables(sequences: Sequence[SequenceResult]) -> tuple[SequenceTable, ...]:
    """Each sequence's table; call inside ``user_units`` (the workbook's units)."""
    out = []
    for seq in sequences:
        if seq.outcome == "NOT RUN":
            out.append(SequenceTable(seq.id, "NOT RUN", "", STEP_HEADER, (), (seq.message,)))
            continue
        notes = tuple(f"Step {s.step}: {s.message}" for s in seq.steps if s.outcome != "PASS")
        out.append(
            SequenceTable(
                seq.id,
                sequence_summary(seq),
                "pass" if seq.outcome == "PASS" else "fail",
                STEP_HEADER,
                tuple(tuple(step_row(s)) for s in seq.steps),
                notes,
            )
        )
    return tuple(out)
