"""Minor losses: dp = K rho v^2 / 2 in the line equations, scaled by K, count and the SPM ramp.

Every expected value comes from the definition of the loss coefficient,
dp = K rho v^2 / 2 with v = Q / A the velocity in the component's stated bore, and
from the quasi-steady motion it implies; none is read from the model.
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from bopreport.hydraulics.fittings import minor_loss
from bopreport.parameters import Component, Fluid, Line, Segment, Supply
from bopreport.simulation.lines import LineModel, line_loss
from bopreport.simulation.solver import simulate
from bopreport.text.outcome import message as run_message
from tests.simcases import simple_case


def test_minor_loss_is_the_definition():
    # K = 2 at 50 mm, water, 10 L/s: A = pi/4 0.05^2 = 1.9635e-3 m^2, v = 5.0930 m/s,
    # dp = 2 * 1000 * 5.0930^2 / 2 = 25,938 Pa (hand value, 5 digits); signed with Q.
    assert minor_loss(2.0, 0.05, 1000.0, 0.01) == pytest.approx(25938.0, rel=1e-4)
    assert minor_loss(2.0, 0.05, 1000.0, -0.01) == pytest.approx(-25938.0, rel=1e-4)
    # proportional to K and rho, to Q^2, and to D^-4 at fixed flow
    base = minor_loss(1.0, 0.05, 1000.0, 0.01)
    assert minor_loss(3.0, 0.05, 1000.0, 0.01) == pytest.approx(3 * base, rel=1e-12)
    assert minor_loss(1.0, 0.05, 500.0, 0.01) == pytest.approx(0.5 * base, rel=1e-12)
    assert minor_loss(1.0, 0.05, 1000.0, 0.02) == pytest.approx(4 * base, rel=1e-12)
    assert minor_loss(1.0, 0.10, 1000.0, 0.01) == pytest.approx(base / 16, rel=1e-12)


@pytest.mark.parametrize("role", ["fitting", "spm_valve"])
def test_line_model_minor_loss_scales_with_K_and_count(role):
    # A line of one 1 m x 0.5 m segment (its friction is ~1e-9 of the fitting's) and
    # `count` fittings of K at 20 mm: loss = count K rho Q|Q| / (2 A^2), the SPM valve
    # fully open (ramp factor 1). Water, Q = 2 L/s: v = 6.366 m/s in the 20 mm bore,
    # rho v^2 / 2 = 20,264 Pa per unit K (hand value).
    rho, mu = 1000.0, 1.0e-3
    seg = (Segment("wide", 1.0, 0.5, 0.0),)
    q = 2.0e-3
    per_K = rho * (q / (math.pi / 4 * 0.02**2)) ** 2 / 2
    assert per_K == pytest.approx(20264.0, rel=1e-4)
    for count, K in ((1, 1.0), (1, 4.0), (3, 4.0), (2, 0.5)):
        line = Line("close", segments=seg, components=(Component("f", count, K, 0.02, role),))
        ln = LineModel(line, 1, True, rho, mu, 1000.0)
        dp, ddp = line_loss(q, ln.groups, ln.kq_fixed + ln.kq_spm)
        assert dp == pytest.approx(count * K * per_K, rel=1e-6)
        assert ddp == pytest.approx(2 * count * K * per_K / q, rel=1e-6)  # d(kQ^2)/dQ
        assert line_loss(-q, ln.groups, ln.kq_fixed + ln.kq_spm)[0] == pytest.approx(-dp)
        # the SPM valve's loss is the ramped part, any other fitting's the fixed part
        assert (ln.kq_spm > 0.0) == (role == "spm_valve")
        # an unramped line (the return side) keeps the SPM valve fixed
        fixed = LineModel(line, 1, False, rho, mu, 1000.0)
        assert fixed.kq_spm == 0.0
        assert fixed.kq_fixed == pytest.approx(ln.kq_fixed + ln.kq_spm, rel=1e-12)


# ----------------------------------------------------------------- in the simulation
#
# Water (1000 kg/m^3, 1 cSt) from 2 MPa through a 1 m x 50 mm close line holding one
# fitting of K referred to a 10 mm bore; open line 0.1 m x 0.2 m; 0.1 m piston, stroke
# 0.1 m, 1 kg ram, no friction. The fitting takes the whole 2 MPa (the 50 mm line's
# friction at 1.6 L/s is ~1.3 kPa, the open line's ~1 Pa, the piston pressure ~0 as
# the ram runs free), so the steady flow is the definition solved for Q:
#     Q_s = A_k sqrt(2 dp / (K rho))   (K = 10: 1.571e-3 m^3/s, Re_line = 4e4)
# The column starts from rest: I dQ/dt = dp (1 - (Q/Q_s)^2) gives Q = Q_s tanh(t/tau),
# tau = I Q_s / dp, I = rho L / A_line, and the swept volume V = A_c S is reached at
#     t = V / Q_s + tau ln 2
# (ln cosh u -> u - ln 2). Neglected: the line's friction (below 0.1 % of dp, so
# 0.05 % of the flow), the compression of the chamber (V dp/beta ~ 1e-4 V) and the
# 10 ms valve ramp of a plain fitting (none: a fitting does not ramp). Tolerance 1 %;
# a K read 10 % wrong moves t by 5 %.

RHO = 1000.0
DK = 0.010
AK = math.pi / 4 * DK**2
P = 2.0e6
V_SWEPT = math.pi / 4 * 0.1**2 * 0.1


def k_case(
    K: float, count: int = 1, role: str = "fitting", ramp: float = 0.01, where: str = "close"
):
    """The orifice in the close line, or (``where="supply"``) in a supply line of the same
    1 m x 50 mm pipe, the close line then 1 m x 50 mm bare: the same series circuit,
    with twice the (negligible) pipe friction and inertance."""
    base = simple_case(
        density=RHO, kinematic_viscosity=1e-6, close_length=1.0, close_diameter=0.05, pressure=P
    )
    pipe = (Segment("line", 1.0, 0.05, 0.0),)
    orifice = (Component("orifice", count, K, DK, role),)
    circuit = replace(base.circuit, close=Line("close", segments=pipe, components=orifice))
    if where == "supply":
        circuit = replace(
            circuit,
            supply=Line("supply", segments=pipe, components=orifice),
            close=Line("close", segments=pipe),
        )
    supply = Supply(mode="regulated", regulator_pressure=P, spm_opening_time=ramp)
    fluid = Fluid(RHO, 1e-6, 1.5e9, 293.15, entrained_air_fraction=0.0)
    return replace(base, circuit=circuit, supply=supply, fluid=fluid)


def k_time(K: float) -> float:
    Qs = AK * math.sqrt(2 * P / (K * RHO))
    inertance = RHO * 1.0 / (math.pi / 4 * 0.05**2)
    tau = inertance * Qs / P
    return V_SWEPT / Qs + tau * math.log(2.0)


@pytest.mark.parametrize("K", [5.0, 10.0, 40.0])
def test_closing_time_follows_the_K_definition(K):
    r = simulate(k_case(K))
    assert r.closed, run_message(r)
    assert r.closing_time == pytest.approx(k_time(K), rel=0.01)


def test_pressure_drop_proportional_to_K_at_fixed_flow():
    # At fixed pressure, Q ~ K^-1/2 so the loss-limited time ~ K^1/2: quadrupling K
    # doubles V / Q_s. Equivalently, at a fixed flow the drop is proportional to K.
    t10 = simulate(k_case(10.0)).closing_time
    t40 = simulate(k_case(40.0)).closing_time
    assert t40 / t10 == pytest.approx(k_time(40.0) / k_time(10.0), rel=0.005)
    assert k_time(40.0) / k_time(10.0) == pytest.approx(2.0, rel=1e-3)


def test_count_multiplies_K():
    # two fittings of K in series are one of 2 K: the same equation, the same time
    a = simulate(k_case(10.0, count=2)).closing_time
    b = simulate(k_case(20.0, count=1)).closing_time
    assert a == pytest.approx(b, rel=1e-6)


@pytest.mark.parametrize("where", ["close", "supply"])
def test_spm_valve_loss_follows_the_opening_ramp(where):
    # The SPM valve's K is divided by s(t)^2 while it opens, s rising from s_min (1e-3)
    # to 1 by the cubic smoothstep over t_ramp. Loss-limited flow Q = Q_s s(t) (K/s^2
    # in the definition), so against a plain fitting of the same K the close is late by
    # int_0^t_ramp (1 - s) dt = (1 - s_min) t_ramp / 2 (the smoothstep's mean is 1/2):
    # 0.2 s ramp -> 0.0999 s. The column follows s(t) closely (tau = 0.4 ms << 0.2 s).
    # Tolerance 5 % of the delay. A loss divided by s instead of s^2 would give
    # Q = Q_s sqrt(s) and a delay of t_ramp (1 - mean sqrt(s)) = 0.054 s.
    # The same holds for an SPM valve in the supply line (both sides of the valve are
    # ramped; the 1 m supply pipe adds 0.05 % to the loss and 1e-4 s to tau).
    ramp = 0.2
    plain = simulate(k_case(10.0, ramp=ramp, where=where)).closing_time
    valve = simulate(k_case(10.0, role="spm_valve", ramp=ramp, where=where)).closing_time
    assert plain == pytest.approx(k_time(10.0), rel=0.01)
    assert valve - plain == pytest.approx((1 - 1e-3) * ramp / 2, rel=0.05)
