"""The regulator set point varied: minimum pressure that meets the limit, closing-time curve,
and the pressure-margin table that reports both.

Every point is a full simulation with ``supply.regulator_pressure`` replaced
(:func:`~bopreport.studies.paths.replace_path`); nothing here changes the model.
"""

from __future__ import annotations

import contextlib

from scipy.optimize import brentq

from bopreport.compliance.requirement import (
    available_pressure,
    break_away_requirement,
    operating_requirement,
    shear_force,
)
from bopreport.constants import PSI
from bopreport.errors import SimulationError
from bopreport.outcome import ClosingCurve, PressureMargin
from bopreport.parameters import Limit, Parameters
from bopreport.simulation.requirement import seal_criterion, static_balance
from bopreport.simulation.results import Times
from bopreport.simulation.solver import simulate_times
from bopreport.studies import Count, Progress, quiet
from bopreport.studies.paths import replace_path

CURVE_POINTS = 7  # regulator pressures on the closing-time curve, per scenario
SEARCH_REL_TOL = 0.01  # minimum-regulator-pressure search: bracket width / answer
SEARCH_MAX_SIMULATIONS = 16
# The first run above the search's floor, x (1 + this): clear of the round-off at the
# seal floor's equality (static chamber pressure = seal pressure) [-]
FLOOR_STEP = 1.0e-6
REGULATOR = "supply.regulator_pressure"  # the parameter these studies vary
SEAL = "supply.seal_pressure"  # held at the workbook's seal pressure while they do


def with_regulator(params: Parameters, pressure: float) -> Parameters:
    """The same function with another regulator set point [Pa], sealing at the same
    pressure.

    The seal pressure belongs to the ram, not to the regulator: it is fixed at the
    workbook's (``simulation.requirement.seal_criterion`` at its own set point) for
    every set point tried. Scaled with the set point instead, a 60 psi regulator would
    "seal" at 54 psi, and at a set point equal to the bank's charge 0.9 x the charge
    would be out of reach of the drooping bank, so the search would report no
    pressure sealing while the workbook's own set point seals.
    """
    if params.supply.seal_pressure is None:
        params = replace_path(params, SEAL, seal_criterion(params).pressure)
    return replace_path(params, REGULATOR, pressure)


def search_ceiling(params: Parameters) -> float:
    """Highest regulator pressure tried: the control system's working pressure [Pa].

    docs/contract.md: the accumulator charge pressure; without one, the set point itself.
    """
    sup = params.supply
    return max(sup.accumulator_charge_pressure or 0.0, sup.regulator_pressure)


class RegulatorRuns:
    """The lean runs (:func:`~bopreport.simulation.solver.simulate_times`) of one scenario
    at varied set points, each pressure simulated once: the closing-time curve's points
    serve the minimum-pressure search too. ``made`` counts the simulations run."""

    def __init__(self, params: Parameters, scenario: str, t_end: float, kernel: bool = False):
        self.params = params
        self.scenario = scenario
        self.t_end = t_end
        self.kernel = kernel
        self.runs: dict[float, Times] = {}
        self.made = 0

    def at(self, pressure: float, purpose: str) -> Times:
        """The run at ``pressure`` [Pa]; a failure says which run it was, as the user's own
        set point may have simulated fine."""
        if pressure not in self.runs:
            try:
                self.runs[pressure] = simulate_times(
                    with_regulator(self.params, pressure),
                    self.scenario,
                    t_end=self.t_end,
                    kernel=self.kernel,
                )
            except SimulationError as exc:
                raise type(exc)(  # a SolverFault stays one
                    f"{exc.message} (in the {purpose}, at a regulator pressure of "
                    f"{pressure / PSI:.0f} psi)"
                ) from None
            self.made += 1
        return self.runs[pressure]

    def meets(self, pressure: float, limit: float) -> bool | None:
        """Whether the run at ``pressure`` seals within ``limit``; None: not run."""
        r = self.runs.get(pressure)
        if r is None:
            return None
        return r.seal_time is not None and r.seal_time <= limit


class _Narrow(Exception):
    """The search's bracket is within its tolerance: stop the root finder."""


def seal_floor(params: Parameters) -> float:
    """Set point below which no run can seal [Pa]: the workbook's seal pressure (held for
    every set point, :func:`with_regulator`) plus the head from the regulator to the close
    chamber. The seal event needs the supply's static chamber pressure at the seal
    pressure, and the regulator outlet never exceeds its set point."""
    p = params.supply.regulator_pressure
    head = p - static_balance(params, "close", p).chamber_pressure
    return seal_criterion(params).pressure + head


def _bracket(
    runs: RegulatorRuns, limit: float, floor: float, ceiling: float
) -> tuple[float, float]:
    """The narrowest bracket the runs made so far give: ``hi`` the lowest set point that
    meets the limit, ``lo`` the highest below it that does not (``floor`` if none)."""
    tried = sorted(p for p in runs.runs if floor <= p <= ceiling)
    hi = min((p for p in tried if runs.meets(p, limit)), default=ceiling)
    lo = max((p for p in tried if p < hi and not runs.meets(p, limit)), default=floor)
    return lo, hi


def minimum_regulator_pressure(
    params: Parameters,
    scenario: str,
    limit: float,
    floor: float,
    t_end: float,
    progress: Progress = quiet,
    runs: RegulatorRuns | None = None,
) -> tuple[float | None, float, int]:
    """Lowest set point whose seal time meets ``limit``: Brent's method on full simulations.

    Bracket: ``floor`` (the break-away requirement, below which the ram cannot move) or
    the :func:`seal_floor`, whichever is higher (not run: nothing below it seals), to
    :func:`search_ceiling`, narrowed first by the runs already in ``runs`` (the
    closing-time curve's points). When the bracket starts at that floor, a run just above
    it comes first: a ram that seals there within the limit has its minimum found in one
    run. Otherwise Brent's method (:func:`scipy.optimize.brentq`) finds where ``limit /
    seal time - 1`` changes sign (-1 for a run that does not seal).

    Returns (pressure or None, bracket width, simulations made). The answer is the
    lowest set point simulated that meets the limit; below it by at most the width
    (``SEARCH_REL_TOL`` of it, never finer than 1 psi needed) is a set point that was
    simulated and does not meet it, or the floor. So the answer always meets the limit;
    after ``SEARCH_MAX_SIMULATIONS`` runs the width reached is stated.
    """
    runs = runs or RegulatorRuns(params, scenario, t_end)
    made0 = runs.made
    purpose = "minimum regulator pressure search"
    ceiling = search_ceiling(params)
    runs.at(ceiling, purpose)
    if not runs.meets(ceiling, limit):
        return None, SEARCH_REL_TOL * ceiling, runs.made - made0
    base = min(max(floor, seal_floor(params)), ceiling)
    lo, hi = _bracket(runs, limit, base, ceiling)

    def narrow(lo: float, hi: float) -> bool:
        spent = runs.made - made0 >= SEARCH_MAX_SIMULATIONS
        return hi - lo <= max(SEARCH_REL_TOL * hi, PSI) or spent

    def rate(p: float) -> float:
        """limit / seal time - 1 at set point p (-1: no seal); stops once narrow."""
        if p == base and p not in runs.runs:
            return -1.0  # the floor: the ram cannot move or cannot seal
        if p not in runs.runs:
            step = runs.made - made0 + 1
            progress(
                Count(
                    f"{scenario}: minimum regulator pressure, run {step} (at most "
                    f"{SEARCH_MAX_SIMULATIONS}), trying {p / PSI:.0f} psi",
                    step,
                    SEARCH_MAX_SIMULATIONS,
                )
            )
        seal = runs.at(p, purpose).seal_time
        if narrow(*_bracket(runs, limit, base, ceiling)):
            raise _Narrow
        return -1.0 if seal is None else limit / max(seal, 1e-9) - 1.0

    if lo == base and base * (1.0 + FLOOR_STEP) < hi and not narrow(lo, hi):
        with contextlib.suppress(_Narrow):
            rate(base * (1.0 + FLOOR_STEP))
        lo, hi = _bracket(runs, limit, base, ceiling)
    if not narrow(lo, hi):
        with contextlib.suppress(_Narrow):
            # rtol just inside the tolerance: Brent's own stop leaves a bracket narrower
            # than SEARCH_REL_TOL x the answer; _Narrow usually stops it first
            rtol = 0.99 * SEARCH_REL_TOL
            brentq(rate, lo, hi, xtol=1e-6, rtol=rtol, maxiter=SEARCH_MAX_SIMULATIONS)
    lo, hi = _bracket(runs, limit, base, ceiling)
    return hi, max(hi - lo, 0.0), runs.made - made0


def closing_curve(
    params: Parameters,
    scenario: str,
    t_end: float,
    governing: Limit | None,
    progress: Progress = quiet,
    runs: RegulatorRuns | None = None,
) -> ClosingCurve:
    """Closing and seal times at CURVE_POINTS set points from near break-away to the ceiling.

    Run from the top down; once a set point does not close, none below it is run (a
    lower pressure pushes the ram less: it does not close either) and they are recorded
    as not closed.
    """
    runs = runs or RegulatorRuns(params, scenario, t_end)
    floor = break_away_requirement(params, shear_force(params, scenario))
    top = max(search_ceiling(params), params.supply.regulator_pressure)
    low = min(max(1.05 * floor, 0.2 * top), 0.9 * params.supply.regulator_pressure)
    pressures = [low + (top - low) * i / (CURVE_POINTS - 1) for i in range(CURVE_POINTS - 1)]
    pressures.append(top)  # exactly the search's first run (the ceiling), not round-off off
    closing: list[float | None] = [None] * CURVE_POINTS
    seal: list[float | None] = [None] * CURVE_POINTS
    for i in reversed(range(CURVE_POINTS)):
        p = pressures[i]
        done = CURVE_POINTS - 1 - i
        progress(
            Count(
                f"{scenario}: closing-time curve, {done + 1} of {CURVE_POINTS} at "
                f"{p / PSI:.0f} psi",
                done,
                CURVE_POINTS,
            )
        )
        r = runs.at(p, "closing-time curve")
        closing[i], seal[i] = r.closing_time, r.seal_time
        if r.closing_time is None:
            break
    label = ""
    if governing is not None:
        label = f"{governing.standard} {governing.edition}: {governing.limit:g} s"
    return ClosingCurve(
        scenario,
        tuple(pressures),
        tuple(closing),
        tuple(seal),
        governing.limit if governing else None,
        label,
    )


def regulator_study(
    params: Parameters,
    scenario: str,
    governing: Limit | None,
    t_end: float,
    progress: Progress = quiet,
    kernel: bool = False,
) -> tuple[PressureMargin, ClosingCurve]:
    """The closing-time curve, then the pressure margin whose search reuses its runs."""
    runs = RegulatorRuns(params, scenario, t_end, kernel)
    curve = closing_curve(params, scenario, t_end, governing, progress, runs)
    margin = pressure_margin(params, scenario, governing, t_end, progress, runs)
    return margin, curve


def pressure_margin(
    params: Parameters,
    scenario: str,
    governing: Limit | None,
    t_end: float,
    progress: Progress = quiet,
    runs: RegulatorRuns | None = None,
) -> PressureMargin:
    """Required (quasi-static, at the flow that closes within the limit) against available
    regulator pressure, with the minimum set point that meets the governing limit."""
    limit = governing.limit if governing else None
    required, terms, flow = operating_requirement(params, scenario, limit)
    minimum, tol, made, reused = (None, 0.0, 0, 0)
    if limit is None:
        message = "no applicable limit: minimum regulator pressure not searched"
    else:
        floor = break_away_requirement(params, shear_force(params, scenario))
        reused = len(runs.runs) if runs else 0
        minimum, tol, made = minimum_regulator_pressure(
            params, scenario, limit, floor, t_end, progress, runs
        )
        message = ""
        if minimum is None:
            message = (
                f"no regulator pressure up to {search_ceiling(params) / PSI:.0f} psi "
                f"seals within {limit:g} s"
            )
    return PressureMargin(
        scenario=scenario,
        required_pressure=required,
        available_pressure=available_pressure(params),
        terms=terms,
        operating_flow=flow,
        minimum_regulator_pressure=minimum,
        search_ceiling=search_ceiling(params),
        search_tolerance=tol,
        search_simulations=made,
        search_reused=reused,
        governing_limit=limit,
        message=message,
    )
