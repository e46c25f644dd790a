"""One answer per closing scenario to "what regulator pressure closes and seals it?":
the dynamic search's set point beside the quasi-static requirement, and the supply
pressure at the moments that matter (pipe contact, end of stroke).

Computed once here; the CLI, the report and results.json quote the same object.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from bopreport.compliance.requirement import (
    available_pressure,
    operating_requirement,
    shear_force,
)
from bopreport.outcome import PressureMargin, ScenarioAnswer
from bopreport.parameters import Limit
from bopreport.simulation.requirement import PressureTerm, quasi_static_requirement

if TYPE_CHECKING:
    from bopreport.parameters import Parameters
    from bopreport.simulation.results import Result

# a supply more than this fraction below its set point is said to droop
DROOP_TOLERANCE = 0.005


def _at(result: Result, name: str, time: float | None) -> float | None:
    """Series ``name`` at ``time`` (linear interpolation), None without either."""
    series = result.series.get(name)
    if series is None or time is None or len(result.t) == 0:
        return None
    value = float(np.interp(time, result.t, series))
    return value if np.isfinite(value) else None


def _end_time(result: Result) -> tuple[float | None, str]:
    """(time, event) of the end of the stroke, or of where the ram stopped."""
    for name in ("closed", "stalled"):
        t = result.event_time(name)
        if t is not None:
            return t, name
    if len(result.t):
        return float(result.t[-1]), result.termination
    return None, ""


def _peak_flow(result: Result, t_end: float | None) -> float | None:
    """Highest close-line flow of a closing run up to the end of its stroke [m^3/s]."""
    q = result.series.get("Q_close")
    if q is None or not len(q) or result.operation != "close":
        return None
    moving = q if t_end is None else q[np.asarray(result.t) <= t_end]
    peak = float(np.max(moving)) if len(moving) else float("nan")
    return peak if np.isfinite(peak) and peak > 0.0 else None


def simulated_flow_requirement(
    params: Parameters, result: Result, t_end: float | None
) -> tuple[float | None, float | None, float | None]:
    """(flow, requirement, line losses) at the simulated peak close-line flow [m^3/s, Pa].

    Thesis eq. 48/49 evaluated at the flow the simulated close reached, beside the one at
    the limit's average flow: the losses in the lines grow with the flow, so the
    requirement at the limit's flow understates what the simulated close loses. The line
    losses are the supply and close lines' (the inlet term) plus the rise of the
    open-side back pressure over its value at rest (the open and vent lines), both
    referred to the regulator.
    """
    flow = _peak_flow(result, t_end)
    if flow is None:
        return None, None, None
    force = shear_force(params, result.scenario)
    required, terms = quasi_static_requirement(params, force, flow)
    _, at_rest = quasi_static_requirement(params, force, 0.0)

    def term(ts: tuple[PressureTerm, ...], suffix: str) -> float:
        return sum(t.pressure for t in ts if t.name.endswith(suffix))

    losses = term(terms, "line losses") + term(terms, "back pressure")
    losses -= term(at_rest, "back pressure")
    return flow, required, losses


def _droop(params: Parameters, bank_contact: float | None, bank_end: float | None) -> str:
    """Why the regulator outlet is below its set point, in words ("" when it is not)."""
    sup = params.supply
    if sup.mode != "accumulator":
        return ""
    lowest = min(b for b in (bank_contact, bank_end, np.inf) if b is not None)
    if not np.isfinite(lowest):
        return ""
    if lowest - sup.regulator_drop >= sup.regulator_pressure * (1.0 - DROOP_TOLERANCE):
        return ""
    return "bank_below_set_point"


def scenario_answer(
    params: Parameters,
    result: Result,
    margin: PressureMargin | None,
    governing: Limit | None,
) -> ScenarioAnswer:
    """The answer for one closing scenario; ``margin`` None: no search was run (simulate)."""
    limit = governing.limit if governing is not None else None
    if margin is not None:
        required, flow = margin.required_pressure, margin.operating_flow
        needed, ceiling = margin.minimum_regulator_pressure, margin.search_ceiling
        if margin.governing_limit is None:
            search = "no_limit"
        else:
            search = "found" if needed is not None else "none_up_to_ceiling"
    else:
        required, _, flow = operating_requirement(params, result.scenario, limit)
        needed, ceiling = None, None
        search = "no_limit" if limit is None else "not_searched"
    t_contact = result.event_time("contact")
    t_end, end_event = _end_time(result)
    bank_c = _at(result, "p_bank", t_contact)
    bank_e = _at(result, "p_bank", t_end)
    sim_flow, sim_required, sim_losses = simulated_flow_requirement(params, result, t_end)
    return ScenarioAnswer(
        scenario=result.scenario,
        set_point=params.supply.regulator_pressure,
        available=available_pressure(params),
        governing_limit=limit,
        search=search,
        set_point_needed=needed,
        search_ceiling=ceiling,
        quasi_static_required=required,
        operating_flow=flow,
        supply_at_contact=_at(result, "p_regulator", t_contact),
        bank_at_contact=bank_c,
        supply_at_end=_at(result, "p_regulator", t_end),
        bank_at_end=bank_e,
        end_event=end_event,
        droop=_droop(params, bank_c, bank_e),
        simulated_flow=sim_flow,
        quasi_static_at_simulated_flow=sim_required,
        line_losses_at_simulated_flow=sim_losses,
    )
