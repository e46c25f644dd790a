"""The stack's sequences as run: each step's timeline and the banks they drew on
(docs/contract.md section 5, ``sequences[]`` and ``banks[]``). SI throughout."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

from bopreport.simulation.findings import Finding

if TYPE_CHECKING:
    from bopreport.outcome.studies import SequenceSpread

# PASS: the step reached its end (sealed, opened); FAIL: it did not; NOT RUN: the
# sequence was refused (a part of it the simulation does not build yet) or the step
# could not be simulated
StepOutcome = Literal["PASS", "FAIL", "NOT RUN"]
TRACE_POINTS = 300  # samples kept of a step's bank pressure (the report's figure draws them)


@dataclass(frozen=True)
class SequenceStepResult:
    """One step of a sequence: times from the sequence's start [s], the fluid it drew
    from its bank [m^3] and the bank's gas pressure before and after it [Pa gauge].

    ``trace_t_s`` / ``trace_bank_pa``: the bank's gas pressure over the step's run (times
    from the sequence's start; the run goes on past ``end_s`` for the solver's settling
    tail, and ``bank_pressure_after_pa`` is at its end), for the report's figure only:
    not in results.json. Empty when not recorded."""

    step: str
    function: str
    action: str
    bank: str
    start_s: float
    closing_time_s: float | None  # from the step's command to full stroke (open: fully open)
    seal_time_s: float | None  # from the step's command (close only)
    end_s: float  # start_s + the time the step reached its end (or ran until it stopped)
    fluid_drawn_m3: float
    bank_pressure_before_pa: float
    bank_pressure_after_pa: float
    seal_pressure_pa: float | None  # the close-chamber pressure sealing needs (close only)
    outcome: StepOutcome
    message: str  # results.json's words for ``finding``
    # how the step ended, typed (text.findings words it in the reader's units)
    finding: Finding | None = field(default=None, repr=False)
    trace_t_s: tuple[float, ...] = field(default=(), repr=False)
    trace_bank_pa: tuple[float, ...] = field(default=(), repr=False)

    def to_dict(self) -> dict[str, Any]:
        return {
            "step": self.step,
            "function": self.function,
            "action": self.action,
            "bank": self.bank,
            "start_s": self.start_s,
            "closing_time_s": self.closing_time_s,
            "seal_time_s": self.seal_time_s,
            "end_s": self.end_s,
            "fluid_drawn_m3": self.fluid_drawn_m3,
            "bank_pressure_before_pa": self.bank_pressure_before_pa,
            "bank_pressure_after_pa": self.bank_pressure_after_pa,
            "seal_pressure_pa": self.seal_pressure_pa,
            "outcome": self.outcome,
            "message": self.message,
        }


def bank_trace(
    t: Sequence[float], p: Sequence[float], start_s: float, points: int = TRACE_POINTS
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(times from the sequence's start [s], pressures [Pa]) of a run's series, at most
    ``points`` samples evenly spaced in index, the first and the last always kept."""
    n = len(t)
    keep = (
        range(n)
        if n <= points
        else sorted({round(i * (n - 1) / (points - 1)) for i in range(points)})
    )
    return tuple(start_s + float(t[i]) for i in keep), tuple(float(p[i]) for i in keep)


@dataclass(frozen=True)
class BankResult:
    """A bank over one sequence (every sequence starts from its banks at charge)."""

    id: str
    sequence: str
    initial_pressure_pa: float
    final_pressure_pa: float
    fluid_drawn_m3: float
    usable_m3: float | None  # from charge down to the minimum operating pressure (or the
    # precharge when none is given); None for a regulated source

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "sequence": self.sequence,
            "initial_pressure_pa": self.initial_pressure_pa,
            "final_pressure_pa": self.final_pressure_pa,
            "fluid_drawn_m3": self.fluid_drawn_m3,
            "usable_m3": self.usable_m3,
        }


@dataclass(frozen=True)
class MinimumBank:
    """The fewest bottles of one accumulator bank for which every step of a sequence
    still reaches its end, the other banks as entered (the stack's counterpart of the
    minimum regulator pressure). ``minimum`` None: none up to ``ceiling``; the step
    that fails with one bottle fewer, with the bank pressure it had and the seal
    pressure it needed [Pa gauge], where the search ran that count."""

    bank: str
    entered: int
    minimum: int | None
    ceiling: int
    runs: int  # sequence runs the search took (the entered count's not counted)
    failing_step: str | None  # the first step that fails with minimum - 1 bottles
    failing_before_pa: float | None  # that step's bank pressure before it
    failing_after_pa: float | None  # and at its end
    failing_needed_pa: float | None  # the close-chamber pressure its seal needs
    basis: str
    failing_message: str = ""  # that step's message: what it reached, had and needed
    # that step's outcome, typed (text.findings words it in the reader's units)
    failing_finding: Finding | None = field(default=None, repr=False)

    def to_dict(self) -> dict[str, Any]:
        return {
            "bank": self.bank,
            "bottle_count_entered": self.entered,
            "minimum_bottle_count": self.minimum,
            "ceiling": self.ceiling,
            "runs": self.runs,
            "failing_step_below": self.failing_step,
            "failing_bank_pressure_pa": self.failing_before_pa,
            "failing_bank_pressure_after_pa": self.failing_after_pa,
            "failing_seal_pressure_pa": self.failing_needed_pa,
            "basis": self.basis,
            "failing_message": self.failing_message,
        }


@dataclass(frozen=True)
class SequenceResult:
    """A sequence as run: its steps in the order they ran, its total time (first command
    to the last step's end) and the first step that did not reach its end."""

    id: str
    steps: tuple[SequenceStepResult, ...]
    banks: tuple[BankResult, ...]
    total_time_s: float | None  # None: not run
    outcome: StepOutcome
    first_failed_step: str | None
    message: str
    minimum_banks: tuple[MinimumBank, ...] = ()  # the minimum-bank study, per bank
    # the Uncertainty sheet's inputs on this sequence's total time (None: not run)
    uncertainty: SequenceSpread | None = None

    @property
    def fluid_drawn_m3(self) -> float:
        return sum(s.fluid_drawn_m3 for s in self.steps)

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "total_time_s": self.total_time_s,
            "outcome": self.outcome,
            "first_failed_step": self.first_failed_step,
            "message": self.message,
            "steps": [s.to_dict() for s in self.steps],
            "checks": [],  # no shipped limit names a sequence (no public source found)
            "minimum_banks": [m.to_dict() for m in self.minimum_banks],
            "uncertainty": None if self.uncertainty is None else self.uncertainty.to_dict(),
        }


@dataclass(frozen=True)
class FunctionCheck:
    """A check on one function of the stack (the relative limit of a choke or kill valve
    against the fastest ram). ``passed`` None: not applied (``message`` says why)."""

    name: str
    value_s: float | None  # the function's time compared
    limit_s: float | None  # the time it must not exceed
    passed: bool | None
    wording: str  # "shall" | "should" | "not known"
    evidence: str  # "primary" | "secondary" | "none"
    source: str
    message: str
    # a shipped or Limits-sheet row's standard and edition ("API Std 53 4th ed."), for the
    # report's short citation; "" for a check no limit row gives (the relative limit)
    standard: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "value_s": self.value_s,
            "limit_s": self.limit_s,
            "pass": self.passed,
            "wording": self.wording,
            "evidence": self.evidence,
            "source": self.source,
            "message": self.message,
        }


@dataclass(frozen=True)
class FunctionRow:
    """One function of the stack for the 30 CFR 250.731(a)(4)/(5) table (docs/contract.md,
    ``functions[]``): its volumes to close, seal and open [m^3, per unit], the regulator
    setting that seals it under MASP [Pa gauge at the regulator], and its times [s] from
    its command where they are known. ``None``: not known, the ``*_basis`` says why."""

    id: str
    kind: str
    count: int
    bank: str  # the Banks row its supply names ("" none)
    supply: str
    simulated: bool  # the workbook's own function
    close_volume_m3: float | None
    seal_volume_m3: float | None
    open_volume_m3: float | None
    volumes_basis: str
    regulator_setting_to_seal_pa: float | None
    regulator_setting_basis: str
    masp_pa: float
    masp_basis: str
    closing_time_s: float | None
    seal_time_s: float | None
    opening_time_s: float | None
    scenario: str  # the simulated scenario the times are from ("" none)
    times_basis: str  # "simulated ...", "given ...", or "not simulated: why"
    checks: tuple[FunctionCheck, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "kind": self.kind,
            "count": self.count,
            "bank": self.bank,
            "supply": self.supply,
            "simulated": self.simulated,
            "closing_time_s": self.closing_time_s,
            "seal_time_s": self.seal_time_s,
            "opening_time_s": self.opening_time_s,
            "scenario": self.scenario,
            "times_basis": self.times_basis,
            "close_volume_m3": self.close_volume_m3,
            "seal_volume_m3": self.seal_volume_m3,
            "open_volume_m3": self.open_volume_m3,
            "volumes_basis": self.volumes_basis,
            "regulator_setting_to_seal_pa": self.regulator_setting_to_seal_pa,
            "regulator_setting_basis": self.regulator_setting_basis,
            "masp_pa": self.masp_pa,
            "masp_basis": self.masp_basis,
            "checks": [c.to_dict() for c in self.checks],
        }
