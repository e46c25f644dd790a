"""Everything one workbook's build produced, before rendering: the pipeline fills it,
results.json and the report read it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from bopreport.outcome.checks import (
    Check,
    ClosingCurve,
    OperatorPressureCheck,
    PressureMargin,
    ScenarioAnswer,
    ShearCheck,
    Verdict,
)
from bopreport.outcome.measurements import MeasurementsResult
from bopreport.outcome.sizing import AccumulatorCheck, AccumulatorSizing, RegulatoryQuantities
from bopreport.outcome.stack import FunctionRow, SequenceResult
from bopreport.outcome.studies import UncertaintyResult

if TYPE_CHECKING:  # imported for types only, to keep this module light
    from bopreport.inputs import LoadedWorkbook
    from bopreport.parameters import Limit, Parameters
    from bopreport.simulation.findings import Notice, Reason
    from bopreport.simulation.results import Result


@dataclass(frozen=True)
class BuildResult:
    """Everything one workbook's build produced, before rendering."""

    loaded: LoadedWorkbook
    parameters: Parameters
    scenarios: dict[str, Result]  # "scenario_1", "scenario_2" (when a pipe), "opening"
    skipped: dict[str, str]  # scenario id -> why it was not run
    checks: tuple[Check, ...]
    pressure_margins: tuple[PressureMargin, ...]
    curves: tuple[ClosingCurve, ...]
    shear: ShearCheck | None
    accumulator: tuple[AccumulatorCheck, ...]
    verdict: Verdict
    verdict_reason: str  # in results.json's words (text.findings.reason_text)
    tool_version: str
    # the build's warnings: ``notices`` typed (findings, or a stage's finished sentence),
    # ``warnings`` the same in SI words, as results.json carries them (text.warnings)
    warnings: tuple[str, ...] = ()
    notices: tuple[Notice, ...] = ()
    # the verdict's reason as composed: words and the typed records in it, which the
    # report and the terminal say in the reader's units
    verdict_parts: Reason = ()
    created: str = ""  # ISO date-time of the build
    extra: dict[str, Any] = field(default_factory=dict)
    # the limit set checked and why; the 30 CFR 250.731(a)(4)/(5) quantities;
    # the stack's accumulator sizing by every method
    limit_set: str = "all"
    limit_set_reason: str = ""
    # a sentence per workbook Limits row that replaces shipped rows (compliance.limits)
    limit_overrides: tuple[str, ...] = ()
    # the limit rows applied to this BOP (shipped and workbook rows, each confirmed against
    # the standard's text by an engineer or not: Limit.confirmed_by)
    applied_limits: tuple[Limit, ...] = ()
    regulatory: RegulatoryQuantities | None = None
    sizing: AccumulatorSizing | None = None
    uncertainty: UncertaintyResult | None = None  # the Uncertainty sheet's study
    measurements: MeasurementsResult | None = None  # the Measurements sheet
    # per closing scenario, the one answer on the regulator pressure
    answers: tuple[ScenarioAnswer, ...] = ()
    operator_pressure: OperatorPressureCheck | None = None
    # the stack's sequences (Sequences sheet; empty without one): docs/contract.md section 5
    sequences: tuple[SequenceResult, ...] = ()
    # the 30 CFR 250.731(a)(4)/(5) table of the stack's functions (a Functions sheet;
    # empty without one): docs/contract.md section 5, functions[]
    functions: tuple[FunctionRow, ...] = ()
    # the lumped lines' check against a coarse segmented run (compliance.line_model.LineCheck)
    line_checks: tuple[Any, ...] = ()
