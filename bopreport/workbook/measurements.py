"""The Measurements and Calibration sheets: each row checked with its cells.

A Measurements row is one acceptance-test run; its trace file is read here, with the
workbook's guards (:mod:`bopreport.workbook.traces`). A Calibration row names a
parameter exactly as an Uncertainty row does (``Sheet.key`` or a table factor), so the
names, unit conversion, valid ranges, derived partners and cross-key rules are the
Uncertainty sheet's own (:mod:`bopreport.workbook.uncertainty`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bopreport import parameters as P
from bopreport.constants import PSI
from bopreport.errors import Issue
from bopreport.units import SI_DISPLAY
from bopreport.workbook import schema as S
from bopreport.workbook.cells import Bad, fmt, in_unit
from bopreport.workbook.sheets import ParameterValues, TableValues
from bopreport.workbook.traces import read_trace

# The Uncertainty sheet's row checks, shared rather than repeated
from bopreport.workbook.uncertainty import (
    FACTOR,
    _bound,
    _order_problem,
    _paths,
    _shape_problem,
    _spec,
    parameter_rows,
)

RUNS = S.MEASUREMENTS.name
FIT = S.CALIBRATION.name
# Set by each run (its regulator_pressure): fitting it would fit the test conditions.
PER_RUN = ("Supply.regulator_pressure",)
TEMPERATURE_GAP = 5.0  # [K] a run this far from Fluid.temperature: the viscosity does not follow


def _trace(
    row: dict[str, Any], refs: dict[str, str], workbook: Path, issues: list[Issue]
) -> P.Trace | None:
    name = row["trace_file"].strip()
    if not name:
        return None
    try:
        return read_trace(name, workbook)
    except Bad as exc:
        issues.append(Issue("error", exc.message, RUNS, refs["trace_file"], "trace_file"))
        return None


def _run(
    row: dict[str, Any],
    refs: dict[str, str],
    fluid_temperature: float | None,
    workbook: Path,
    issues: list[Issue],
) -> P.MeasuredRun | None:
    """One Measurements row as a MeasuredRun, its problems into ``issues``."""
    ref = row["reference"].strip()
    n = len(issues)
    seal, closing = row["seal_time"], row["closing_time"]
    if seal is not None and seal < closing:
        msg = (
            f"run {ref}: seal_time {fmt(seal)} s is before closing_time {fmt(closing)} s; "
            "the seal comes after full stroke"
        )
        issues.append(Issue("error", msg, RUNS, refs["seal_time"], "seal_time"))
    temp = row["fluid_temperature"]
    gap = abs(temp - fluid_temperature) if temp is not None and fluid_temperature else 0.0
    if gap > TEMPERATURE_GAP:
        msg = (
            f"run {ref}: fluid_temperature differs from Fluid.temperature by {fmt(gap)} K; "
            "the model takes the bank gas temperature from it, but the viscosity stays the "
            "Fluid sheet's (no viscosity-temperature relation in the model)"
        )
        issues.append(Issue("warning", msg, RUNS, refs["fluid_temperature"]))
    trace = _trace(row, refs, workbook, issues)
    if any(i.severity == "error" for i in issues[n:]):
        return None
    return P.MeasuredRun(
        reference=ref,
        regulator_pressure=row["regulator_pressure"],
        closing_time=closing,
        date=row["date"],
        well_pressure=row["well_pressure"],
        fluid_temperature=temp,
        seal_time=seal,
        close_volume=row["close_volume"],
        trace=trace,
        note=row["note"],
        cell=f"{RUNS}!{refs['reference']}",
    )


def _supply_problem(run: P.MeasuredRun, supply: ParameterValues) -> str:
    """A set point above the bank's charge (the workbook's rule for its own set point), or ''."""
    v = supply.values
    charge = v.get("accumulator_charge_pressure")
    if v.get("supply_mode") != "accumulator" or charge is None:
        return ""
    if run.regulator_pressure > charge:
        return (
            f"run {run.reference}: regulator_pressure {fmt(run.regulator_pressure / PSI)} psi "
            f"is above Supply.accumulator_charge_pressure {fmt(charge / PSI)} psi: the "
            "simulated bank cannot feed that set point, so the run's prediction is limited "
            "by the bank (the test was run from another supply?)"
        )
    return ""


def check_runs(
    params: dict[str, ParameterValues],
    tables: dict[str, TableValues],
    workbook: Path,
    issues: list[Issue],
) -> tuple[P.MeasuredRun, ...]:
    """The Measurements rows as runs; every problem into ``issues``, with its cell."""
    table = tables[RUNS]
    runs: list[P.MeasuredRun] = []
    seen: dict[str, str] = {}
    fluid_temperature = params["Fluid"].values.get("temperature")
    for row, refs in zip(table.rows, table.cells, strict=True):
        ref = row["reference"].strip()
        if not ref:
            issues.append(Issue("error", "reference is blank", RUNS, refs["reference"]))
            continue
        if ref.lower() in seen:
            msg = f"run reference {ref} appears twice (also in {seen[ref.lower()]})"
            issues.append(Issue("error", msg, RUNS, refs["reference"], "reference"))
            continue
        seen[ref.lower()] = refs["reference"]
        run = _run(row, refs, fluid_temperature, workbook, issues)
        if run is None:
            continue
        why = _supply_problem(run, params["Supply"])
        if why:
            issues.append(Issue("warning", why, RUNS, refs["regulator_pressure"]))
        runs.append(run)
    return tuple(runs)


def _nominal(canonical: str, k: S.Key, params: dict[str, ParameterValues]) -> float | None:
    if k is FACTOR:
        return 1.0
    sheet, key = canonical.split(".")
    return params[sheet].values.get(key)


def _fit_row(
    row: dict[str, Any], refs: dict[str, str], params: dict[str, ParameterValues]
) -> tuple[P.FitParameter | None, list[Issue]]:
    """One Calibration row as a FitParameter, or the issues that say what is wrong."""
    issues: list[Issue] = []
    name = row["parameter"].strip()
    try:
        canonical, k = _spec(name)
    except Bad as exc:
        return None, [Issue("error", exc.message, FIT, refs["parameter"], "parameter")]
    if canonical in PER_RUN:
        msg = f"{canonical} is set by each Measurements run; it cannot be fitted"
        return None, [Issue("error", msg, FIT, refs["parameter"], "parameter")]
    unit = row["unit"].strip()
    nominal = _nominal(canonical, k, params)
    ends = ("low", "high", "initial") if row["initial"] is not None else ("low", "high")
    bounds: dict[str, float] = {}
    for end in ends:
        try:
            bounds[end] = _bound(k, row[end], unit, refs[end], refs["unit"], issues)
        except Bad as exc:
            msg = f"{canonical} {end}: {exc.message}"
            issues.append(Issue("error", msg, FIT, exc.cell or refs[end], end))
    if len(bounds) < len(ends):
        return None, issues
    low, high = bounds["low"], bounds["high"]
    initial = bounds.get("initial", nominal)
    problem = _shape_problem(canonical, "uniform", low, high, low, unit, k)
    if not problem and initial is None:
        problem = f"{canonical} is blank on its sheet; enter the initial value of the fit"
    elif not problem and not low <= initial <= high:
        shown = in_unit(float(initial), k, unit or None)
        problem = f"{canonical}: the initial value {shown} lies outside low .. high"
    if problem:
        return None, [*issues, Issue("error", problem, FIT, refs["initial"], "initial")]
    paths, why = _paths(canonical, params)
    why = why or _order_problem(canonical, (low, high), unit, k, paths, params)
    if why:
        return None, [*issues, Issue("error", why, FIT, refs["parameter"], "parameter")]
    item = P.FitParameter(
        parameter=canonical,
        low=low,
        high=high,
        initial=float(initial),  # type: ignore[arg-type]
        unit=unit,
        si_unit=SI_DISPLAY[k.dimension],
        nominal=float(nominal if nominal is not None else initial),  # type: ignore[arg-type]
        paths=paths,
        cell=f"{FIT}!{refs['parameter']}",
    )
    return item, issues


def check_fit(
    params: dict[str, ParameterValues],
    tables: dict[str, TableValues],
    issues: list[Issue],
) -> tuple[P.FitParameter, ...]:
    """The Calibration rows as fit parameters; every problem into ``issues``."""
    items = parameter_rows(FIT, params, tables, _fit_row, issues)
    if tables[FIT].rows and not tables[RUNS].rows:
        msg = "the Calibration sheet has rows but the Measurements sheet has no run to fit"
        issues.append(Issue("error", msg, FIT, "A2"))
    return tuple(items)


_FIT_KEYS = (
    "fit_time_uncertainty",
    "fit_pressure_uncertainty",
    "fit_position_uncertainty",
    "fit_trace_points",
    "fit_starts",
    "calibration",
    "calibration_fit",
    "calibration_not_fitted",
)


def check(
    params: dict[str, ParameterValues],
    tables: dict[str, TableValues],
    workbook: Path,
    issues: list[Issue],
) -> P.AcceptanceTest | None:
    """Both sheets as the workbook's acceptance test; None when Measurements has no rows."""
    runs = check_runs(params, tables, workbook, issues)
    fitted = check_fit(params, tables, issues)
    if not runs:
        return None
    calibration = None
    v = params[S.STUDY.name].values
    # a Study key in error is missing from the values: its issue is already listed
    if fitted and all(k in v for k in _FIT_KEYS):
        calibration = P.CalibrationSpec(
            parameters=fitted,
            time_uncertainty=v["fit_time_uncertainty"],
            pressure_uncertainty=v["fit_pressure_uncertainty"],
            position_uncertainty=v["fit_position_uncertainty"],
            trace_points=v["fit_trace_points"],
            starts=v["fit_starts"],
            calibrated=v["calibration"],
            fit_record=v["calibration_fit"],
            not_fitted=tuple(v["calibration_not_fitted"].split()),
        )
    return P.AcceptanceTest(runs=runs, calibration=calibration)
