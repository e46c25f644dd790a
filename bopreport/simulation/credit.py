"""The conservative shear verdict: credit a shear only if the pressure
available quasi-statically at the close chamber holds the peak shear force.

The lines of the model are rigid columns. At pipe contact the moving fluid is stopped
suddenly and the close-chamber pressure surges above what the supply holds statically
(water hammer); with no hose-wall compliance to soften it the model overstates that
surge, and no OEM or regulator credits a surge for shearing. So after a run that
sheared and closed, the balance of thesis eq. 49 (the one implementation,
:mod:`bopreport.simulation.requirement`) is taken over the shear, from contact to
severing:

- supply: the lowest regulator outlet pressure in that interval (the bank state, so an
  accumulator's droop counts);
- loads: the peak shear force, well pressure on the rod, back pressure, friction, drag;
- losses: the steady supply and close line losses (and the return side's) at the
  shearing speed. They grow with the speed, so a steady shear exists at some speed if
  and only if the balance holds at rest; at rest it is taken with break-away friction
  (at or above Coulomb friction: the conservative side). The speed up to which the
  supply holds the shear steadily is reported.

The simulated speed through the shear is not used for the losses: it is what the surge
drives (and on the thesis lines the losses at it are a quarter of the supply, so every
shear would fail at any margin).

If the chamber pressure the supply holds is below what the loads need, the shear is not
credited (unless ``SolverSettings.credit_dynamic_shear``, a research option).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from scipy.optimize import brentq

from bopreport.parameters import Parameters
from bopreport.simulation.findings import Finding
from bopreport.simulation.model import Model
from bopreport.simulation.requirement import chamber_pressures, quasi_static_requirement
from bopreport.simulation.results import Event, ShearCredit

SHEAR_SAMPLES = 201  # points from contact to severing on the dense output
SPEED_RTOL = 1e-3  # relative accuracy of the quasi-static shearing speed
SPEED_START = 1e-3  # [m/s] first bracket of that speed, doubled until the supply falls short
SPEED_CAP = 100.0  # [m/s] beyond any ram speed: reported as this when nothing limits it


def quasi_static_speed(
    params: Parameters, shear_force: float, supply_pressure: float
) -> float | None:
    """Fastest steady ram speed at which ``supply_pressure`` holds ``shear_force`` [m/s].

    None when it does not hold it at rest (break-away friction, no flow). Above zero
    flow the friction is Coulomb + viscous, and the losses rise with the flow.
    """
    if _excess(params, shear_force, supply_pressure, 0.0) < 0.0:
        return None
    lo, hi = 0.0, SPEED_START
    while (f_hi := _excess(params, shear_force, supply_pressure, hi)) > 0.0:
        lo, hi = hi, 2.0 * hi
        if hi > SPEED_CAP:  # nothing limits it within any realistic speed
            return SPEED_CAP
    if f_hi == 0.0:
        return hi
    return float(
        brentq(lambda v: _excess(params, shear_force, supply_pressure, v), lo, hi, rtol=SPEED_RTOL)
    )


def _excess(params: Parameters, shear_force: float, supply_pressure: float, v: float) -> float:
    """Static chamber pressure held minus needed, ram at steady speed ``v`` [Pa]."""
    flow = params.cylinder.operator_count * params.cylinder.close_area * v
    available, needed = chamber_pressures(params, shear_force, flow, supply_pressure)
    return available - needed


def assess_run(
    m: Model,
    evaluate: Callable[[np.ndarray], np.ndarray],
    events: Sequence[Event],
    closing_time: float | None,
    seal_time: float | None,
) -> ShearCredit | None:
    """The :class:`ShearCredit` of a run, None when it did not shear the pipe and close."""
    times = {e.name: e.time for e in events}
    if closing_time is None or "contact" not in times or "severed" not in times:
        return None
    return assess(m, evaluate, times["contact"], times["severed"], closing_time, seal_time)


def assess(
    m: Model,
    evaluate: Callable[[np.ndarray], np.ndarray],
    t_contact: float,
    t_severed: float,
    closing_time: float,
    seal_time: float | None,
) -> ShearCredit:
    """The :class:`ShearCredit` of a run that sheared (``evaluate(times)`` -> states)."""
    assert m.shear is not None
    params = m.params
    t = np.linspace(t_contact, t_severed, SHEAR_SAMPLES)
    Y = evaluate(t)
    T = Y[m.iT] if m.iT >= 0 else [None] * Y.shape[1]  # the thermal law's gas temperature
    p_src = min(
        m.source_pressure(float(V), 0.0, None if Tk is None else float(Tk))[0]
        for V, Tk in zip(Y[m.iVs], T, strict=True)
    )
    peak = m.shear.peak
    available, needed = chamber_pressures(params, peak, 0.0, p_src)
    required, _ = quasi_static_requirement(params, peak, 0.0)
    holds = available >= needed
    option = params.solver.credit_dynamic_shear
    return ShearCredit(
        credited=holds or option,
        quasi_static=holds,
        dynamic_credit=option and not holds,
        supply_pressure=p_src,
        chamber_available=available,
        chamber_needed=needed,
        peak_chamber_pressure=float(np.max(Y[2])),
        required_regulator_pressure=required,
        quasi_static_speed=quasi_static_speed(params, peak, p_src),
        simulated_speed=m.shear.sever / max(t_severed - t_contact, 1e-12),
        dynamic_closing_time=closing_time,
        dynamic_seal_time=seal_time,
    )


def finding(c: ShearCredit) -> Finding:
    """What a run whose shear the quasi-static pressure does not hold says about itself,
    as a typed record (text.outcome "shear_surge" words it)."""
    values = {
        "surge": c.surge,
        "credited": 1.0 if c.credited else 0.0,
        "supply": c.supply_pressure,
        "available": c.chamber_available,
        "needed": c.chamber_needed,
        "shortfall": c.shortfall,
        "required": c.required_regulator_pressure,
    }
    return Finding("shear_surge", t0=c.dynamic_closing_time, t1=c.dynamic_seal_time, values=values)
