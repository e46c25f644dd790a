"""The model at the conditions of an acceptance-test run, and its comparison with the run.

A Measurements run is simulated as scenario 1 (the ram closing on an empty bore: a
FAT closes without a pipe) with the run's regulator set point
(:func:`~bopreport.studies.regulator.with_regulator`: the seal pressure stays the ram's),
and its well pressure and fluid temperature where the row gives them. Every simulation
of a run, in the build's comparison and in each step of the fit, goes through
:func:`simulate_run`, so a leaner solve can replace it in one place.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from bopreport.errors import SimulationError, SolverFault
from bopreport.outcome import MeasurementsResult, RunComparison, TraceOverlay
from bopreport.parameters import MeasuredRun, Parameters, Trace
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import SCENARIO_1
from bopreport.simulation.solver import simulate
from bopreport.studies.paths import replace_path
from bopreport.studies.regulator import with_regulator
from bopreport.text.outcome import message as run_message

SCENARIO = SCENARIO_1
# trace channel -> (simulated series, SI unit)
SERIES = {
    "close_pressure": ("p_close_chamber", "Pa"),
    "regulator_pressure": ("p_regulator", "Pa"),
    "position": ("x", "m"),
}
PRECHARGE_TEMPERATURE = "Supply.precharge_temperature"  # follows the fluid's when blank


def run_parameters(params: Parameters, run: MeasuredRun) -> Parameters:
    """The parameters at the run's conditions (set point, well pressure, temperature)."""
    q = with_regulator(params, run.regulator_pressure)
    if run.well_pressure is not None:
        q = replace_path(q, "well.well_pressure", run.well_pressure)
    if run.fluid_temperature is not None:
        q = replace_path(q, "fluid.temperature", run.fluid_temperature)
        if PRECHARGE_TEMPERATURE in params.defaults_used:
            q = replace_path(q, "supply.precharge_temperature", run.fluid_temperature)
    return q


def horizon(params: Parameters, runs: Sequence[MeasuredRun], t_end: float) -> float:
    """A horizon that covers every run: the build's, or 3 x the longest measured time."""
    longest = max(max(r.closing_time, r.seal_time or 0.0) for r in runs)
    return max(t_end, 3.0 * longest)


def simulate_run(params: Parameters, run: MeasuredRun, t_end: float) -> Result:
    """The one simulation of a run (the fit calls this for every residual evaluation)."""
    return simulate(run_parameters(params, run), SCENARIO, t_end=t_end)


def trace_samples(trace: Trace, points: int) -> np.ndarray:
    """Indices of ``points`` of the trace's own samples, evenly over its span: the fit
    compares the model with measured samples, never with values interpolated between
    them (across a pressure spike that would be a bias far above the noise)."""
    n = len(trace.time)
    return np.unique(np.round(np.linspace(0, n - 1, min(points, n))).astype(int))


def overlays(result: Result, trace: Trace | None) -> tuple[TraceOverlay, ...]:
    """Each traced channel with the simulated one over the traced span; ``rms`` over
    every measured sample."""
    if trace is None:
        return ()
    out = []
    t = np.asarray(trace.time)
    for channel, values in trace.channels:
        series, unit = SERIES[channel]
        inside = (result.t >= t[0]) & (result.t <= t[-1])
        sim_t, sim = result.t[inside], result.series[series][inside]
        diff = np.interp(t, result.t, result.series[series]) - np.asarray(values)
        out.append(
            TraceOverlay(
                channel=channel,
                unit=unit,
                measured_t=tuple(float(v) for v in t),
                measured=tuple(float(v) for v in values),
                simulated_t=tuple(float(v) for v in sim_t),
                simulated=tuple(float(v) for v in sim),
                rms=float(np.sqrt(np.mean(diff**2))),
            )
        )
    return tuple(out)


def comparison(
    params: Parameters, run: MeasuredRun, result: Result | None, why: str = ""
) -> RunComparison:
    """The run beside the simulation (``result`` None: the simulation could not run)."""
    well = run.well_pressure if run.well_pressure is not None else params.well.well_pressure
    return RunComparison(
        reference=run.reference,
        date=run.date,
        regulator_pressure=run.regulator_pressure,
        well_pressure=well,
        measured_closing_time=run.closing_time,
        predicted_closing_time=result.closing_time if result else None,
        measured_seal_time=run.seal_time,
        predicted_seal_time=result.seal_time if result else None,
        measured_close_volume=run.close_volume,
        predicted_close_volume=result.close_volume if result else None,
        termination=result.termination if result else "failed",
        message=run_message(result) if result else why,
        note=run.note,
        overlays=overlays(result, run.trace) if result else (),
    )


def compare(
    params: Parameters, runs: Sequence[MeasuredRun], t_end: float
) -> tuple[RunComparison, ...]:
    """Every run beside the model at the parameters given (a build: the workbook's)."""
    out = []
    t_end = horizon(params, runs, t_end)
    for run in runs:
        try:
            out.append(comparison(params, run, simulate_run(params, run, t_end)))
        except SolverFault:
            raise  # the solver's code failed, not this run: stop the build
        except SimulationError as exc:
            out.append(comparison(params, run, None, exc.message))
    return tuple(out)


# The inputs a FAT usually calibrates: the report names those left as entered.
CANDIDATES = (
    "Friction.coulomb_force",
    "Components.loss_factor",
    "Fluid.entrained_air_fraction",
    "Supply.spm_opening_time",
)


def measurements_result(params: Parameters, runs: tuple[RunComparison, ...]) -> MeasurementsResult:
    """The comparison with the statement of what was calibrated (Study.calibration set by
    `bopreport calibrate`) and what was not."""
    test = params.acceptance
    assert test is not None
    spec = test.calibration
    named = tuple(p.parameter for p in spec.parameters) if spec else ()
    done = bool(spec and spec.calibrated)
    if done and spec is not None:  # a row the runs did not inform was left as entered
        named = tuple(n for n in named if n not in spec.not_fitted)
    return MeasurementsResult(
        runs=runs,
        calibrated=named if done else (),
        calibration_note=spec.calibrated if spec else "",
        listed=() if done else named,
        not_calibrated=tuple(c for c in CANDIDATES if not (done and c in named)),
        scenario=SCENARIO,
    )
