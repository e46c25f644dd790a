"""The hydrostatic term rho g dz of each line, in the line equations (not only the statics).

Expected values are derived here by hand from the laminar quasi-steady limit, not read
from the model. Circuit: four laminar lines in series (supply a, close b, open c,
vent d), each 10 m x 10 mm, oil of 900 kg/m^3 and 1e-3 m^2/s (0.9 Pa s), a 0.1 m
piston with a 0.02 m rod, stroke 0.05 m, 1 kg ram, no friction, well pressure or drag,
no entrained air, a surface stack (vent and ambient at 0 gauge).

Each line is a Hagen-Poiseuille resistance R = 128 mu L / (pi D^4) (= 3.67e10 Pa s/m^3
here) and the ram is massless on the scale of the losses, so with the ram moving at v:

    flow through a and b:  A_P v,  p_P = p_src - rho g (dz_a + dz_b) - (R_a + R_b) A_P v
    flow through c and d:  A_R v,  p_R = rho g (dz_c + dz_d) + (R_c + R_d) A_R v
    force balance:         p_P A_P = p_R A_R
    =>  v = [(p_src - rho g (dz_a + dz_b)) A_P - rho g (dz_c + dz_d) A_R]
            / ((R_a + R_b) A_P^2 + (R_c + R_d) A_R^2),   t = S / v

with dz the rise in the flow direction of the operation (closing: P = close chamber,
A_P = A_c; opening: P = open chamber, A_P = A_o, and each function line is run against
its nominal direction, so its dz is minus its entered elevation change).

Neglected, and why the tolerances hold: the line time constant I / R = rho D^2 / (32 mu)
= 3 ms and the valve ramp (10 ms) against closing times of ~10 s, the compression of
the chambers (V dp / beta ~ 1e-3 of the swept volume), and the ram's acceleration
(m dv/dt ~ 1e-6 N). Together well under 0.5 %; the absolute time is asked within 1 %.
The ratios to the level circuit are asked within 0.3 % (the start-up errors are common
to both runs and cancel to first order), while each elevation moves the time by 10-25 %:
deleting or mis-signing any one rho g dz term fails by at least 30x the tolerance.
Re = 4 rho Q / (pi D mu) < 10 throughout: laminar, as the derivation assumes.
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from bopreport.constants import G
from bopreport.parameters import Circuit, Fluid, Line, Segment
from bopreport.simulation.solver import simulate
from bopreport.text.outcome import message as run_message
from tests.simcases import simple_case

RHO, NU = 900.0, 1.0e-3
MU = RHO * NU
L, D = 10.0, 0.010
DP, DR, S = 0.1, 0.02, 0.05
P_SRC = 5.0e6
AC = math.pi / 4 * DP**2
AO = math.pi / 4 * (DP**2 - DR**2)
R_LINE = 128 * MU * L / (math.pi * D**4)


def _line(name: str, dz: float) -> Line:
    return Line(name, segments=(Segment(name, L, D, 0.0, elevation_change=dz),))


def case(dz: dict[str, float]):
    """The laminar four-line circuit with the given entered elevation changes [m]."""
    base = simple_case(
        density=RHO,
        kinematic_viscosity=NU,
        piston_diameter=DP,
        rod_diameter=DR,
        stroke=S,
        pressure=P_SRC,
    )
    circuit = Circuit(*(_line(n, dz.get(n, 0.0)) for n in ("supply", "close", "open", "vent")))
    fluid = Fluid(RHO, NU, 1.5e9, 293.15, entrained_air_fraction=0.0)
    return replace(base, circuit=circuit, fluid=fluid)


def expected_time(dz: dict[str, float], opening: bool = False) -> float:
    """t = S / v of the module docstring, from the entered elevation changes."""
    rhog = RHO * G
    if opening:
        AP, AR = AO, AC
        dz_P = dz.get("supply", 0.0) - dz.get("open", 0.0)
        dz_R = -dz.get("close", 0.0) + dz.get("vent", 0.0)
    else:
        AP, AR = AC, AO
        dz_P = dz.get("supply", 0.0) + dz.get("close", 0.0)
        dz_R = dz.get("open", 0.0) + dz.get("vent", 0.0)
    v = ((P_SRC - rhog * dz_P) * AP - rhog * dz_R * AR) / (2 * R_LINE * (AP**2 + AR**2))
    Re = 4 * RHO * AP * v / (math.pi * D * MU)
    assert Re < 100  # the derivation is laminar
    return S / v


@pytest.fixture(scope="module")
def level():
    return {
        "closing": simulate(case({})).closing_time,
        "opening": simulate(case({}), "opening").closing_time,
    }


def test_level_circuit_is_the_laminar_closed_form(level):
    # the reference for the ratios below, itself against the hand value within 1 %
    assert level["closing"] == pytest.approx(expected_time({}), rel=0.01)
    assert level["opening"] == pytest.approx(expected_time({}, opening=True), rel=0.01)


# (line, entered elevation change [m]): each rise of 100 m costs rho g dz = 0.883 MPa
# against 5 MPa at the source; the return lines are raised (a falling return line would
# pull the chamber below vacuum, and this circuit has no air to hold it).
LIFTS = [
    ({"supply": 100.0}, "closing"),
    ({"close": 100.0}, "closing"),
    ({"supply": -150.0}, "closing"),
    ({"open": 100.0}, "closing"),
    ({"vent": 100.0}, "closing"),
    ({"supply": 100.0}, "opening"),
    ({"open": -100.0}, "opening"),
    ({"close": 100.0}, "opening"),
    ({"vent": 100.0}, "opening"),
]


@pytest.mark.parametrize(("dz", "operation"), LIFTS, ids=lambda v: str(v))
def test_elevation_changes_the_time_by_rho_g_dz(dz, operation, level):
    opening = operation == "opening"
    r = simulate(case(dz), "opening" if opening else "scenario_1")
    assert r.closed, run_message(r)
    ratio = expected_time(dz, opening) / expected_time({}, opening)
    assert abs(ratio - 1.0) > 0.1  # the term is large enough to be seen
    assert r.closing_time / level[operation] == pytest.approx(ratio, rel=3e-3)
    assert r.closing_time == pytest.approx(expected_time(dz, opening), rel=0.01)


def test_static_chamber_pressures_hold_the_columns():
    # Before the command both chambers hold the vent's static head: the return lines
    # rise 30 m + 20 m from the open chamber to the vent, so p = rho g 50 m = 0.441 MPa
    # (a hand value: 900 * 9.80665 * 50). The supply line's SPM node holds the source
    # minus the supply line's own rise of 40 m (the close line rises 10 m more).
    from bopreport.simulation.model import Model

    params = case({"open": 30.0, "vent": 20.0, "supply": 40.0, "close": 10.0})
    m = Model(params, "scenario_1")
    names = m.state_names
    # static pressures at the chambers with no flow: the source less the rise of the
    # supply and close lines (50 m), the vent plus the rise of the return lines (50 m)
    p_P, p_R = m.static_pressures(0.0)
    assert p_P == pytest.approx(P_SRC - 900 * 9.80665 * 50.0, rel=1e-12)
    assert p_R == pytest.approx(900 * 9.80665 * 50.0, rel=1e-12)
    assert m.y0[names.index("p_C")] == pytest.approx(900 * 9.80665 * 50.0, rel=1e-12)
    assert m.y0[names.index("p_O")] == pytest.approx(900 * 9.80665 * 50.0, rel=1e-12)
    # U joins half the supply line, at the source less its 40 m rise, and half the close
    # line, vented at the SPM valve (the vent's 20 m column); with no air the modulus is
    # constant, so the node holds their fluid at the volume-weighted mean pressure
    half = [
        0.5 * sum(math.pi / 4 * seg.inner_diameter**2 * seg.length for seg in line.segments)
        for line in (params.circuit.supply, params.circuit.close)
    ]
    p_supply, p_vented = P_SRC - 900 * 9.80665 * 40.0, 900 * 9.80665 * 20.0
    expected = (half[0] * p_supply + half[1] * p_vented) / (half[0] + half[1])
    assert m.y0[names.index("p_U")] == pytest.approx(expected, rel=1e-12)
    assert m.y0[names.index("p_D")] == pytest.approx(900 * 9.80665 * 20.0, rel=1e-12)
