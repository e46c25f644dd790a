"""Accumulator bank against Boyle's law, with every volume computed here from the geometry.

Case: the thesis cylinder (0.3 m piston, 0.05 m rod, 0.5 m stroke, dead volumes 0) fed
by four 50 L bottles (precharge 1000 psi, charge 3000 psi, isothermal nitrogen) through
a regulator set to 1500 psi and short 1 in lines (supply and close 10 m each, open
10 m, no vent line); oil of the thesis (854 kg/m^3, beta 1.83 GPa) without entrained
air, so that the compression of the liquid is V dp / beta exactly.

Gas volumes (absolute pressures P = p + P_atm, ideal isothermal nitrogen):
    V0 = 4 x 0.05 m^3 at the precharge P0,  V1 = V0 P0 / P1 at the charge P1,
    after delivering V_d:  P2 = P1 V1 / (V1 + V_d).
Delivered liquid, from the geometry:
    V_d = A_c S  (swept, 35.343 L)
        + (A_c S + V_close line) p_c / beta   (the chamber and the close line, vented
          before the command, end at p_c ~ p_reg: the run stops shortly after the seal
          with the column still ringing from the stop, p_c within 0.9..1.1 p_reg)
The supply line holds the regulated pressure before and after: no net compression.

Tolerance, argued against the drop P1 - P2 = 7.2 MPa (P2 ~ 13.6 MPa abs):
dP2/dV_d = -P2 / (V1 + V_d) = -132 MPa/m^3, and V_d is known here to about 0.1 L:
    p_c anywhere in [0.9, 1.1] p_reg                     +-0.023 L
    compression path (the chamber fills at the running pressure, 3.3 MPa, before it
    rises to p_c, so the formula above overstates V_d): at most (A_c S) 3.3 MPa / beta
                                                         -0.064 L
    the model lumps half the close line at its inlet node, which starts at the source
    pressure: (V_close / 2) p_reg / beta                 0.014 L
    stop penetration (50 um x A_c)                        0.004 L
so V_d is known to 0.11 L and P2 to about 14 kPa, 0.2 % of the drop. The test asks
for 0.5 % of the drop (36 kPa): a gas exponent, a bottle count, a precharge-to-charge volume or a
delivered volume wrong by more than 0.3 L (0.8 % of the swept volume) fails it. The old
test (tests/test_limits_closed_form.py) asked for 1 % of the pressure, 4.5 % of its drop.
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from bopreport.constants import P_ATM, PSI
from bopreport.parameters import Circuit, Fluid, Line, Segment
from bopreport.simulation.solver import simulate
from bopreport.text.outcome import message as run_message
from tests.simcases import accumulator_supply, thesis_case

INCH = 0.0254
BETA = 1.83e9
P_REG = 1500 * PSI
AC = math.pi / 4 * 0.3**2
S = 0.5
LINE_VOLUME = math.pi / 4 * INCH**2 * 10.0


def params():
    def one_in(name: str) -> Line:
        return Line(name, segments=(Segment("pipe", 10.0, INCH, 3e-5),))

    circuit = Circuit(
        supply=one_in("supply"),
        close=one_in("close"),
        open=one_in("open"),
        vent=Line("vent"),
    )
    p = thesis_case(supply=accumulator_supply(bottles=4, gas_model="isothermal"), circuit=circuit)
    return replace(p, fluid=Fluid(854.0, 17.7e-6, BETA, 293.15, entrained_air_fraction=0.0))


@pytest.fixture(scope="module")
def run():
    r = simulate(params())
    assert r.closed and r.seal_time is not None, run_message(r)
    return r


def expected():
    P0, P1 = 1000 * PSI + P_ATM, 3000 * PSI + P_ATM
    V0 = 4 * 0.05
    V1 = V0 * P0 / P1
    p_c = P_REG  # midpoint of [0.9, 1.1] p_reg
    V_d = AC * S + (AC * S + LINE_VOLUME) * p_c / BETA
    P2 = P1 * V1 / (V1 + V_d)
    return P1 - P_ATM, P2 - P_ATM, V_d


def test_bank_starts_at_the_charge_pressure(run):
    assert run.series["p_bank"][0] == pytest.approx(3000 * PSI, rel=1e-9)


def test_bank_pressure_after_the_close_is_boyle(run):
    p1, p2, _ = expected()
    drop = p1 - p2
    assert drop == pytest.approx(7.2e6, rel=0.01)  # the drop the tolerance is argued on
    assert p1 - run.series["p_bank"][-1] == pytest.approx(drop, rel=0.005)


def test_delivered_volume_is_swept_plus_compression(run):
    # within 0.15 L (the 0.11 L budget of the module docstring, rounded up)
    _, _, V_d = expected()
    assert run.series["V_delivered"][-1] == pytest.approx(V_d, abs=1.5e-4)
