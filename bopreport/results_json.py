"""results.json and the ``bopreport simulate --json`` document (docs/contract.md section 3).

Both are plain dicts of finished values; :func:`dumps` writes them. NaN and infinities
become null so that the files parse everywhere.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Sequence
from typing import Any

from bopreport import __version__
from bopreport.inputs import LoadedWorkbook
from bopreport.outcome import BuildResult, CalibrationResult, Check, SequenceResult, Verdict
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import SCENARIOS
from bopreport.text.findings import reason_text, sentence
from bopreport.text.outcome import message
from bopreport.text.warnings import result_warnings


def _clean(value: Any) -> Any:
    """JSON-safe: NaN and infinities become null (results.json must parse everywhere)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


def _not_run(sid: str, why: str) -> dict[str, Any]:
    """The scenarios entry of results.json for a scenario the build skipped."""
    return {
        "id": sid,
        "drill_pipe": SCENARIOS[sid].drill_pipe,
        "run": False,
        "closed": False,
        "closing_time_s": None,
        "seal_time_s": None,
        "stalled": False,
        "message": f"not run: {why}",
    }


def results_json(build: BuildResult) -> dict[str, Any]:
    """results.json (docs/contract.md section 3) with the extra sections the report uses."""
    params = build.parameters
    scenarios = [
        r.to_dict(message=message(r), warnings=result_warnings(r)) for r in build.scenarios.values()
    ]
    scenarios += [_not_run(sid, why) for sid, why in build.skipped.items()]
    doc = {
        "tool": {"name": "bopreport", "version": build.tool_version},
        "input": {"file": build.loaded.path.name, "sha256": build.loaded.sha256},
        "created": build.created,
        "project": dataclasses.asdict(params.project),
        "scenarios": scenarios,
        "checks": [c.to_dict() for c in build.checks],
        "limit_set": {"name": build.limit_set, "reason": build.limit_set_reason},
        "pressure_margins": [m.to_dict() for m in build.pressure_margins],
        "closing_time_curves": [c.to_dict() for c in build.curves],
        "shear_check": build.shear.to_dict() if build.shear else None,
        "accumulator_checks": [a.to_dict() for a in build.accumulator],
        "regulatory_quantities": build.regulatory.to_dict() if build.regulatory else None,
        "accumulator_sizing": build.sizing.to_dict(say=reason_text) if build.sizing else None,
        "verdict": build.verdict,
        "verdict_reason": build.verdict_reason,
        "defaults_used": list(params.defaults_used),
        "warnings": list(build.warnings),
    }
    if build.uncertainty is not None:  # the Uncertainty sheet's study (docs/contract.md section 4)
        doc["uncertainty"] = build.uncertainty.to_dict()
    if build.measurements is not None:  # the Measurements sheet
        doc["measurements"] = build.measurements.to_dict()
    # the one answer per closing scenario (docs/contract.md)
    doc["answers"] = [a.to_dict() for a in build.answers]
    op = build.operator_pressure
    doc["operator_pressure"] = (
        op.to_dict(message=sentence(op.finding())) if op is not None else None
    )
    doc |= stack_sections(build.sequences)
    if build.functions:  # a Functions sheet only: a one-function workbook's is unchanged
        doc["functions"] = [f.to_dict() for f in build.functions]
    return _clean(doc)


def stack_sections(sequences: Sequence[SequenceResult]) -> dict[str, Any]:
    """``sequences[]`` and ``banks[]`` (docs/contract.md section 5), only for a workbook
    with sequences: a one-function workbook's document does not change."""
    if not sequences:
        return {}
    return _clean(
        {
            "sequences": [s.to_dict() for s in sequences],
            "banks": [b.to_dict() for s in sequences for b in s.banks],
        }
    )


def simulate_document(
    loaded: LoadedWorkbook,
    results: dict[str, Result],
    skipped: dict[str, str],
    checks: Sequence[Check],
    verdict: Verdict,
) -> dict[str, Any]:
    """``bopreport simulate --json``: the scenarios that ran and were skipped, the checks."""
    scen = [r.to_dict(message=message(r), warnings=result_warnings(r)) for r in results.values()]
    scen += [
        {"id": sid, "run": False, "message": f"not run: {why}"} for sid, why in skipped.items()
    ]
    return _clean(
        {
            "tool": {"name": "bopreport", "version": __version__},
            "input": {"file": loaded.path.name, "sha256": loaded.sha256},
            "scenarios": scen,
            "checks": [c.to_dict() for c in checks],
            "verdict": verdict,
        }
    )


def calibration_document(loaded: LoadedWorkbook, fit: CalibrationResult) -> dict[str, Any]:
    """calibration.json of `bopreport calibrate` (docs/contract.md)."""
    doc = {
        "tool": {"name": "bopreport", "version": __version__},
        "input": {"file": loaded.path.name, "sha256": loaded.sha256},
        **fit.to_dict(),
    }
    return _clean(doc)


def dumps(doc: dict[str, Any]) -> str:
    """The JSON text of a document, indented; refuses NaN (``_clean`` removed them)."""
    return json.dumps(doc, indent=2, allow_nan=False)
