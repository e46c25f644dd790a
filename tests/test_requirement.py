"""simulation.requirement: the one thesis eq. 48/49 balance, for closing and opening.

Expected values are hand calculations on the thesis case (tests/simcases.py) or
invariants between the two entry points (the margin table's requirement and the
solver's static balance).
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from bopreport.parameters import Friction
from bopreport.simulation.requirement import (
    ambient_pressures,
    break_away_force,
    quasi_static_requirement,
    static_balance,
)
from bopreport.simulation.solver import simulate
from bopreport.text.outcome import message as run_message
from tests.simcases import thesis_case

A_CLOSE = math.pi / 4 * 0.3**2
A_ROD = math.pi / 4 * 0.05**2
A_OPEN = A_CLOSE - A_ROD


def test_static_balance_is_the_margin_requirement_at_rest():
    p = thesis_case()
    b = static_balance(p, "close", 10e6, 2.0e6)
    assert b.required_pressure == quasi_static_requirement(p, 0.0, 0.0)[0]
    assert b.required_pressure_shear == quasi_static_requirement(p, 2.0e6, 0.0)[0]
    # level lines, reservoir vent: 7.5 kN break-away + 0.9 MPa on the rod
    assert b.resisting_force == pytest.approx(7.5e3 + 0.9e6 * A_ROD, rel=1e-12)
    assert b.available_force == pytest.approx(10e6 * A_CLOSE, rel=1e-12)


def test_opening_balance_by_hand():
    # Opening: the open area is pressurised and the well pressure on the rod helps:
    # (7.5 kN - 0.9 MPa A_rod) / A_open.
    p = thesis_case()
    required, terms = quasi_static_requirement(p, 0.0, 0.0, "open")
    assert required == pytest.approx((7.5e3 - 0.9e6 * A_ROD) / A_OPEN, rel=1e-12)
    assert "close-side back pressure" in {t.name for t in terms}
    assert static_balance(p, "open", 1e6).required_pressure == required


def test_solver_stall_message_quotes_the_static_balance():
    p = thesis_case(regulator_pressure=0.1e6)
    r = simulate(p)
    b = static_balance(p, "close", 0.1e6)
    assert r.quasi_static["required_regulator_pressure"] == b.required_pressure
    assert f"{b.required_pressure / 1e6:.3f} MPa at the regulator" in run_message(r)


def test_coulomb_friction_breaks_away_at_its_coulomb_force():
    # The Coulomb law has no static peak: the model's break-away force is F_c even
    # when a static force is given, and the requirement uses the same.
    fr = Friction(model="coulomb", coulomb_force=5e3, static_force=9e3)
    assert break_away_force(fr) == 5e3
    assert break_away_force(replace(fr, model="stribeck")) == 9e3
    p = thesis_case(friction=fr)
    required, _ = quasi_static_requirement(p, 0.0, 0.0)
    assert required == pytest.approx((5e3 + 0.9e6 * A_ROD) / A_CLOSE, rel=1e-12)


def test_no_sea_pressure_on_a_surface_stack():
    p = thesis_case()
    surface = replace(p, project=replace(p.project, stack_type="surface", water_depth=300.0))
    sea = replace(surface, supply=replace(p.supply, vent_location="sea"))
    assert ambient_pressures(sea) == (0.0, 0.0)
    subsea = replace(sea, project=replace(sea.project, stack_type="subsea"))
    p_sea = 1025.0 * 9.80665 * 300.0
    assert ambient_pressures(subsea) == pytest.approx((p_sea, p_sea), rel=1e-12)
