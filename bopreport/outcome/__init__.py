"""What a build produces, as typed objects: the pipeline fills them, results.json and the
report read them. SI throughout; no formatting here.

One module per concern; every name is re-exported here, so ``from bopreport.outcome
import X`` is the import to use:

- ``checks``: the limit checks, pressure margin, closing curve, shear, operator pressure
  and the one answer on the regulator pressure;
- ``sizing``: the accumulator check, the stack's accumulator sizing and the 30 CFR
  250.731(a)(4)/(5) quantities;
- ``studies``: the uncertainty study;
- ``measurements``: the Measurements sheet and the calibration;
- ``stack``: the stack's sequences and the banks they drew on;
- ``build``: ``BuildResult``, everything one build produced.
"""

from bopreport.outcome.build import BuildResult
from bopreport.outcome.checks import (
    Check,
    ClosingCurve,
    OperatorPressureCheck,
    PressureMargin,
    ScenarioAnswer,
    ShearCheck,
    ShearMethodRow,
    Verdict,
)
from bopreport.outcome.measurements import (
    CalibrationResult,
    FittedParameter,
    MeasurementsResult,
    RunComparison,
    TraceOverlay,
)
from bopreport.outcome.sizing import (
    AccumulatorCheck,
    AccumulatorSizing,
    BankCheck,
    PrechargeOptimum,
    RegulatoryQuantities,
    RegulatoryRow,
    SizingFunction,
    SizingRow,
)
from bopreport.outcome.stack import (
    BankResult,
    FunctionCheck,
    FunctionRow,
    SequenceResult,
    SequenceStepResult,
)
from bopreport.outcome.studies import (
    Exceedance,
    ScenarioSpread,
    Sensitivity,
    SequenceCorner,
    SequenceInput,
    SequenceSpread,
    Spread,
    UncertaintyResult,
    WorstCase,
)

__all__ = [
    "AccumulatorCheck",
    "AccumulatorSizing",
    "BankCheck",
    "BankResult",
    "BuildResult",
    "CalibrationResult",
    "Check",
    "ClosingCurve",
    "Exceedance",
    "FittedParameter",
    "FunctionCheck",
    "FunctionRow",
    "MeasurementsResult",
    "OperatorPressureCheck",
    "PrechargeOptimum",
    "PressureMargin",
    "RegulatoryQuantities",
    "RegulatoryRow",
    "RunComparison",
    "ScenarioAnswer",
    "ScenarioSpread",
    "Sensitivity",
    "SequenceCorner",
    "SequenceInput",
    "SequenceResult",
    "SequenceSpread",
    "SequenceStepResult",
    "ShearCheck",
    "ShearMethodRow",
    "SizingFunction",
    "SizingRow",
    "Spread",
    "TraceOverlay",
    "UncertaintyResult",
    "Verdict",
    "WorstCase",
]
