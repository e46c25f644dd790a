"""The shear credit term by term (issue 10.1 and 10.4): simulation.credit and the solver's
use of it, on states given by the test (no integration).

A shear counts only if the pressure the supply holds at the close chamber at rest holds
the peak shear force. With the circuit of tests/test_terms_stall.py (one bore per line,
an elevation change on each, subsea with the vent at the sea, tail rod, well pressure),
the balance at rest is derived by hand:

    available = p_src - rho g (dz_supply + dz_close)
    needed    = (F_peak + max(F_s, F_c) + p_well A_rod + p_back A_o - p_sea A_tail) / A_c
    p_back    = p_sea + rho g (dz_open + dz_vent)

and the regulator pressure that shears statically is ``needed + rho g (dz_supply +
dz_close)``. 600 kN needs 11.9 MPa at the chamber against 7.97 MPa available (not
credited); 100 kN needs 4.7 MPa (credited).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bopreport.constants import PSI, G
from bopreport.simulation import credit
from bopreport.simulation.model import Model
from bopreport.simulation.requirement import chamber_pressures
from bopreport.simulation.results import Event
from bopreport.simulation.solver import _Run
from bopreport.text.findings import sentence
from tests.simcases import accumulator_supply
from tests.test_terms_stall import (
    A_C,
    A_O,
    A_ROD,
    A_TAIL,
    F_C,
    F_PEAK,
    F_S,
    P_SEA,
    P_SET,
    P_WELL,
    RHO,
    _params,
    _rise,
)


def credit_text(c):
    """The shear-credit outcome in results.json's words (text.outcome "shear_surge")."""
    return sentence(credit.finding(c))


RG = RHO * G
HEAD_IN = RG * (_rise("supply") + _rise("close"))
P_BACK = P_SEA + RG * (_rise("open") + _rise("vent"))
T_CONTACT, T_SEVERED, T_CLOSED, T_SEALED = 1.0, 1.4, 1.7, 1.9


def _needed(force: float) -> float:
    return (force + max(F_S, F_C) + P_WELL * A_ROD + P_BACK * A_O - P_SEA * A_TAIL) / A_C


def _with(params, *, shear: float | None = None, option: bool | None = None):
    if shear is not None:
        params = dataclasses.replace(
            params, drill_pipe=dataclasses.replace(params.drill_pipe, shear_force=shear)
        )
    if option is not None:
        params = dataclasses.replace(
            params, solver=dataclasses.replace(params.solver, credit_dynamic_shear=option)
        )
    return params


def _evaluate(m: Model, pC_peak: float, V_src: np.ndarray | None = None):
    """States over the shear: the close chamber rising to pC_peak at mid-shear, the
    source volume following V_src (sampled on the same times)."""

    def evaluate(t: np.ndarray) -> np.ndarray:
        Y = np.tile(m.y0[:, None], (1, len(t)))
        s = (t - T_CONTACT) / (T_SEVERED - T_CONTACT)
        Y[2] = pC_peak * (1.0 - (2.0 * s - 1.0) ** 2)  # 0 at both ends, peak at s = 1/2
        if V_src is not None:
            Y[m.iVs] = np.interp(s, np.linspace(0.0, 1.0, len(V_src)), V_src)
        return Y

    return evaluate


def test_hand_balance_of_the_two_cases() -> None:
    assert _needed(F_PEAK) > P_SET - HEAD_IN > _needed(100e3)


@pytest.mark.parametrize("force", [F_PEAK, 100e3])
@pytest.mark.parametrize("option", [False, True])
def test_assess_against_the_hand_balance(force, option) -> None:
    m = Model(_with(_params(), shear=force, option=option), "scenario_2")
    peak_pc = 14.0e6
    c = credit.assess(m, _evaluate(m, peak_pc), T_CONTACT, T_SEVERED, T_CLOSED, T_SEALED)
    holds = force == 100e3
    assert c.quasi_static is holds
    assert c.credited is (holds or option)
    assert c.dynamic_credit is (option and not holds)
    assert c.supply_pressure == pytest.approx(P_SET, rel=1e-12)
    assert c.chamber_available == pytest.approx(P_SET - HEAD_IN, rel=1e-12)
    assert c.chamber_needed == pytest.approx(_needed(force), rel=1e-12)
    assert c.required_regulator_pressure == pytest.approx(_needed(force) + HEAD_IN, rel=1e-12)
    # the sampled peak of the given chamber pressure (201 points: s = 1/2 is one of them)
    assert c.peak_chamber_pressure == pytest.approx(peak_pc, rel=1e-12)
    assert c.simulated_speed == pytest.approx(m.shear.sever / (T_SEVERED - T_CONTACT), rel=1e-12)
    assert (c.dynamic_closing_time, c.dynamic_seal_time) == (T_CLOSED, T_SEALED)
    assert c.surge == pytest.approx(peak_pc - (P_SET - HEAD_IN), rel=1e-12)
    if holds:
        assert c.quasi_static_speed is not None and c.quasi_static_speed > 0.0
    else:
        assert c.quasi_static_speed is None


def test_the_quasi_static_speed_is_where_the_balance_crosses_zero() -> None:
    """The returned speed v*: the supply holds the shear steadily below it and not above
    (the balance of simulation.requirement at flow A_c v, tested on its own in
    tests/test_requirement.py), to the search's relative accuracy."""
    p = _with(_params(), shear=100e3)
    v = credit.quasi_static_speed(p, 100e3, P_SET)
    assert v is not None and 1e-3 < v < credit.SPEED_CAP

    def excess(speed: float) -> float:
        available, needed = chamber_pressures(p, 100e3, A_C * speed, P_SET)
        return available - needed

    tol = 3 * credit.SPEED_RTOL
    assert excess(v * (1 - tol)) > 0.0 > excess(v * (1 + tol))
    # the losses rise with the speed: holding at rest is necessary
    assert credit.quasi_static_speed(p, 100e3, 0.5 * _needed(100e3)) is None
    assert credit.quasi_static_speed(p, F_PEAK, P_SET) is None


def test_holding_at_rest_decides_whether_there_is_a_speed() -> None:
    """Just above the static requirement a steady speed exists, just below none: once
    moving, the friction falls from break-away (9 kN) to Coulomb (4 kN), so the speed
    is where the line losses take up those 5 kN on A_c (73 kPa), not near zero."""
    p = _with(_params(), shear=100e3)
    p_edge = _needed(100e3) + HEAD_IN  # exactly the static requirement
    v = credit.quasi_static_speed(p, 100e3, p_edge * (1 + 1e-6))
    assert v is not None
    available, needed = chamber_pressures(p, 100e3, A_C * v, p_edge)
    drop = (F_S - F_C) / A_C
    assert abs(available - needed) < 0.01 * drop
    assert credit.quasi_static_speed(p, 100e3, p_edge * (1 - 1e-6)) is None


def test_the_lowest_supply_during_the_shear_is_the_one_judged() -> None:
    """A bank droops while it delivers: the shear is judged at its lowest outlet
    pressure between contact and severing, not at the start or the end."""
    # a bank charged below the regulator set point: the outlet follows the bank
    sup = accumulator_supply(precharge=500 * PSI, charge=1100 * PSI, regulator=P_SET)
    p = dataclasses.replace(_params(), supply=dataclasses.replace(sup, vent_location="sea"))
    m = Model(p, "scenario_2")
    # the source volume delivered rises and falls back (not physical, but it puts the
    # lowest pressure in the middle of the interval, away from both ends)
    V = np.array([0.0, 0.02, 0.05, 0.02, 0.0])
    c = credit.assess(m, _evaluate(m, 10e6, V), T_CONTACT, T_SEVERED, T_CLOSED, None)
    lowest = m.source_pressure(0.05)[0]  # the bank law itself: tests/test_terms_boyle.py
    assert lowest < m.source_pressure(0.0)[0] - 1e5
    assert c.supply_pressure == pytest.approx(lowest, rel=1e-9)
    assert c.chamber_available == pytest.approx(lowest - HEAD_IN, rel=1e-9)


def test_assess_run_needs_contact_severing_and_a_close() -> None:
    m = Model(_params(), "scenario_2")
    ev = _evaluate(m, 12e6)
    both = [Event("contact", T_CONTACT), Event("severed", T_SEVERED)]
    got = credit.assess_run(m, ev, both, T_CLOSED, T_SEALED)
    assert got == credit.assess(m, ev, T_CONTACT, T_SEVERED, T_CLOSED, T_SEALED)
    assert credit.assess_run(m, ev, both, None, None) is None
    assert credit.assess_run(m, ev, both[:1], T_CLOSED, T_SEALED) is None
    assert credit.assess_run(m, ev, both[1:], T_CLOSED, T_SEALED) is None
    # the times are taken from the events of the same name
    other = [Event("severed", 1.3), Event("signal", 0.1), Event("contact", 0.9)]
    c = credit.assess_run(m, ev, other, T_CLOSED, None)
    assert c.simulated_speed == pytest.approx(m.shear.sever / 0.4, rel=1e-12)


def test_message_says_surge_or_momentum_and_the_verdict() -> None:
    m = Model(_params(), "scenario_2")
    c = credit.assess(m, _evaluate(m, 12e6), T_CONTACT, T_SEVERED, T_CLOSED, T_SEALED)
    text = credit_text(c)
    assert "transient surge of 4.03 MPa" in text  # 12 MPa less the 7.97 MPa held
    assert "not credited" in text and "sealed at 1.90 s" in text and "closed in 1.70 s" in text
    assert text.index("not credited") < text.index("closed in")
    flat = dataclasses.replace(c, peak_chamber_pressure=c.chamber_available)
    assert "momentum" in credit_text(flat) and "surge of" not in credit_text(flat)
    unsealed = dataclasses.replace(c, dynamic_seal_time=None)
    assert "sealed at" not in credit_text(unsealed)
    opted = dataclasses.replace(c, credited=True, dynamic_credit=True)
    t2 = credit_text(opted)
    assert t2.startswith("closed in 1.70 s, sealed at 1.90 s (research option)")
    assert "credit_dynamic_shear = yes" in t2


# ---------------------------------------------------------------- the solver's use of it


def _run_with(m: Model, pC_peak: float) -> _Run:
    r = _Run(m, m.scenario, None, 1e-6, np.ones(m.n), "BDF")
    ev = _evaluate(m, pC_peak)
    r.segments = [(0.0, 3.0, lambda t: ev(np.atleast_1d(t))[:, 0])]
    r.events = [Event("severed", T_SEVERED), Event("contact", T_CONTACT)]
    r.closing_time, r.seal_time = T_CLOSED, T_SEALED
    return r


@pytest.mark.parametrize(
    ("force", "option", "counted"),
    [(F_PEAK, False, False), (F_PEAK, True, True), (100e3, False, True)],
)
def test_a_surge_shear_does_not_count_its_times(force, option, counted) -> None:
    m = Model(_with(_params(), shear=force, option=option), "scenario_2")
    shear, t_close, t_seal = _run_with(m, 12e6)._credited()
    assert shear is not None and shear.credited is counted
    assert (shear.dynamic_closing_time, shear.dynamic_seal_time) == (T_CLOSED, T_SEALED)
    assert (t_close, t_seal) == ((T_CLOSED, T_SEALED) if counted else (None, None))


def test_no_shear_no_credit_record() -> None:
    m = Model(_params(), "scenario_2")
    r = _run_with(m, 12e6)
    r.events = [Event("contact", T_CONTACT)]
    assert r._credited() == (None, T_CLOSED, T_SEALED)


def test_a_slow_quasi_static_speed_below_the_first_bracket() -> None:
    """With Coulomb friction (no break-away step) and a supply a hair above the static
    requirement, the steady speed is below the search's first bracket (1 mm/s): the
    balance still crosses zero there."""
    from bopreport.parameters import Friction

    fr = Friction(model="coulomb", coulomb_force=F_C, static_force=0.0)
    p = dataclasses.replace(_with(_params(), shear=100e3), friction=fr)
    need = (100e3 + F_C + P_WELL * A_ROD + P_BACK * A_O - P_SEA * A_TAIL) / A_C + HEAD_IN
    v = credit.quasi_static_speed(p, 100e3, need + 5.0)  # 5 Pa above it
    assert v is not None and 0.0 < v < credit.SPEED_START

    def excess(speed: float) -> float:
        available, needed = chamber_pressures(p, 100e3, A_C * speed, need + 5.0)
        return available - needed

    tol = 3 * credit.SPEED_RTOL
    assert excess(v * (1 - tol)) > 0.0 > excess(v * (1 + tol))
