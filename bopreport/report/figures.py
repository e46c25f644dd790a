"""Which figures the report has: their keys and, per scenario, the plan of what is drawn;
per sequence of a stack, what its timeline draws of the banks.

Shared by the plots (which draw them) and the report sections (which number and caption
them), so that neither imports the other and matplotlib is loaded only to draw.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from bopreport.report.format import prefs
from bopreport.text.outcome import message as run_message

if TYPE_CHECKING:
    from bopreport.outcome.stack import SequenceResult
    from bopreport.simulation.results import Result

CURVE = "curve"  # kind of the closing-curve figure of a scenario


def figure_key(scenario_id: str, kind: str) -> str:
    """Key of one figure in the mapping given to the renderer (and its file stem)."""
    return f"{scenario_id}_{kind}"


def stall_text(result: Result) -> str | None:
    """Why the ram did not close, or None when it did."""
    if result.closed:
        return None
    return run_message(result, prefs())


def outcome_word(result: Result) -> str:
    """How a run that did not close is labelled: a surge-only shear is not a stall."""
    return "NOT CREDITED" if result.termination == "not_credited" else "STALLED"


def figure_plan(result: Result, stall: str | None = None) -> list[tuple[str, str, str]]:
    """The figures drawn for one scenario: (kind, caption, css class) in report order;
    ``stall`` (the statement in the user's units) replaces the run's own message."""
    stall = (stall or stall_text(result)) if not result.closed else None
    stalled = f" {outcome_word(result)}: {stall}." if stall else ""
    if result.operation == "open":
        events = "opened, stalled"
        forces = (
            "Force breakdown on the ram, every force signed toward opening: pressure force "
            "toward opening; well pressure on the rod, seal friction, mud drag and end "
            "stop, each positive when it opposes opening; net force (m dv/dt toward "
            "opening)."
        )
    else:
        events = "pipe contact, severed, closed, sealed, stalled"
        forces = (
            "Force breakdown on the ram: pressure force toward closing; well pressure on the "
            "rod, seal friction, mud drag, shear and end stop, each positive when it opposes "
            "closing; net force m dv/dt."
        )
    plan = [
        (
            "response",
            "Response as in thesis figure 5-1: flow in each line, pressure at each node, "
            "ram position, ram velocity and the SPM valve signal. Vertical lines: the events "
            f"named above the first panel ({events}).{stalled}",
            "",
        ),
        (
            "forces",
            forces
            + (
                " The shear curve is the pipe's resistance where the ram is: it rises from "
                "contact toward the peak shear force (the dashed line, section 2.2), and the "
                "ram stalled before reaching that peak, so the curve stays below it."
                if result.termination == "stalled" and "F_shear" in result.series
                else ""
            ),
            "",
        ),
    ]
    if "p_bank" in result.series:
        plan.append(
            (
                "supply",
                "Accumulator bank pressure, regulator outlet pressure and the fluid volume "
                "delivered.",
                "",
            )
        )
    return plan


# =========================================================================== sequences

TIMELINE = "timeline"  # kind of a sequence's timeline figure (section 2.6)


def timeline_key(index: int) -> str:
    """Key of the timeline figure of the workbook's ``index``-th sequence (from 1)."""
    return f"sequence_{index}_{TIMELINE}"


def timelined(sequences: Sequence[SequenceResult]) -> list[tuple[str, SequenceResult]]:
    """(key, sequence) of each sequence that has a timeline: every one that ran (a
    sequence NOT RUN has no step to draw)."""
    return [(timeline_key(i), s) for i, s in enumerate(sequences, start=1) if s.steps]


@dataclass(frozen=True)
class BankLine:
    """What the timeline draws of one bank over a sequence [s from its start, Pa gauge].

    ``t``/``p``: one line through the recorded runs of the steps on the bank, each cut
    at the next step's command on the bank (from which that step's run holds the bank);
    ``points_t``/``points_p``: the before and after pressures of the steps whose run was
    not recorded, drawn as points, never joined. ``steps_down``: a run's settling tail
    was cut by the next command, where the line drops to the pressure handed on."""

    bank: str
    regulated: bool  # a regulated source (its pressure held whatever is drawn)
    t: tuple[float, ...]
    p: tuple[float, ...]
    points_t: tuple[float, ...]
    points_p: tuple[float, ...]
    steps_down: bool


def _cut(t: Sequence[float], p: Sequence[float], at: float) -> tuple[list[float], list[float]]:
    """The samples of (t, p) up to ``at``, closed with the value at ``at`` (linear
    between the samples either side) when the series runs past it."""
    tt = [x for x in t if x <= at]
    pp = list(p[: len(tt)])
    if len(tt) < len(t) and tt and tt[-1] < at:
        t0, t1, p0, p1 = tt[-1], t[len(tt)], pp[-1], p[len(tt)]
        tt.append(at)
        pp.append(p0 + (p1 - p0) * (at - t0) / (t1 - t0))
    return tt, pp


def bank_lines(seq: SequenceResult) -> tuple[BankLine, ...]:
    """Each bank the sequence drew on, in the order first drawn (:class:`BankLine`)."""
    regulated = {b.id: b.usable_m3 is None for b in seq.banks}
    out = []
    for bank in dict.fromkeys(s.bank for s in seq.steps):
        steps = [s for s in seq.steps if s.bank == bank]
        t: list[float] = []
        p: list[float] = []
        pts_t: list[float] = []
        pts_p: list[float] = []
        down = False
        for k, s in enumerate(steps):
            if not s.trace_t_s:
                pts_t += [s.start_s, s.end_s]
                pts_p += [s.bank_pressure_before_pa, s.bank_pressure_after_pa]
                continue
            until = steps[k + 1].start_s if k + 1 < len(steps) else math.inf
            tt, pp = _cut(s.trace_t_s, s.trace_bank_pa, until)
            down = down or s.trace_t_s[-1] > until
            t += tt
            p += pp
        out.append(
            BankLine(
                bank=bank,
                regulated=regulated.get(bank, False),
                t=tuple(t),
                p=tuple(p),
                points_t=tuple(pts_t),
                points_p=tuple(pts_p),
                steps_down=down,
            )
        )
    return tuple(out)


def timeline_caption(seq: SequenceResult) -> str:
    """What the timeline of ``seq`` shows, said as it is drawn."""
    lines = bank_lines(seq)
    failed = any(s.outcome != "PASS" for s in seq.steps)
    banks = "the bank" if len(lines) == 1 else "each bank"
    text = (
        f"Sequence {seq.id}, times from its first command. Top: a bar per step from its "
        "command to its end (a close: sealed; an open: fully open"
        + ("; a step that failed, hatched: where its run stopped" if failed else "")
        + "), marked where it closed (an open: where it was fully open) and sealed. "
        f"Bottom: the gas pressure of {banks} (gauge) over the steps' runs."
    )
    if any(line.t for line in lines):
        text += (
            " A run goes on past its step's end for the solver's settling tail, still "
            "drawing on the bank; the fluid drawn and the bank after (the table's) are at "
            "the run's end, and the next step on the bank starts from there."
        )
        if any(line.steps_down for line in lines):
            text += (
                " Where the next step is commanded before that tail has ended, the line is "
                "cut at its command and drops to the pressure handed on."
            )
    if any(line.regulated for line in lines):
        text += " A regulated source holds its pressure whatever is drawn: its line is flat."
    if any(line.points_t for line in lines):
        text += (
            " Points: a bank before and after a step whose run was not recorded, not "
            "joined (its pressure in between is not known here)."
        )
    return text
