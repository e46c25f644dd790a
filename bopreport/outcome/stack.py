"""The stack's sequences as run: each step's timeline and the banks they drew on
(docs/contract.md section 5, ``sequences[]`` and ``banks[]``). SI throughout."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

# PASS: the step reached its end (sealed, opened); FAIL: it did not; NOT RUN: the
# sequence was refused (a part of it the simulation does not build yet) or the step
# could not be simulated
StepOutcome = Literal["PASS", "FAIL", "NOT RUN"]


@dataclass(frozen=True)
class SequenceStepResult:
    """One step of a sequence: times from the sequence's start [s], the fluid it drew
    from its bank [m^3] and the bank's gas pressure before and after it [Pa gauge]."""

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
    message: str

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
        }
