"""The nitrogen bank (bopreport.hydraulics.gas): ideal polytropic laws in closed form, real
gas against CoolProp, and the ODE's curve against the sizing's exact state."""

from __future__ import annotations

import math
from typing import get_args

import numpy as np
import pytest
from CoolProp.CoolProp import PropsSI

from bopreport.compliance.accumulator import pressure_after_delivery
from bopreport.constants import P_ATM, PSI
from bopreport.hydraulics.gas import GAS_LAWS, Bank, BankCurve, polytropic_pressure
from bopreport.parameters import GasModel
from bopreport.workbook.schema import SUPPLY

P0 = 1000.0 * PSI  # precharge, gauge
P1 = 3000.0 * PSI  # charge, gauge
V0 = 0.5  # m^3 nominal gas volume
T = 293.15


def curve(*args, **kwargs) -> BankCurve:
    """The ODE's curve of the bank ``Bank(*args, **kwargs)``."""
    return BankCurve(Bank(*args, **kwargs))


def test_polytropic_boyle():
    # p V = const for n = 1; p V^1.4 = const for n = 1.4.
    assert polytropic_pressure(2.0, 10e6, 1.0, 1.0) == pytest.approx(5e6)
    assert polytropic_pressure(2.0, 10e6, 1.0, 1.4) == pytest.approx(10e6 / 2**1.4)


def test_isothermal_bank_is_boyle():
    # Charge: V1 = V0 p0_abs / p1_abs. Delivering V_d: p_abs = p1_abs V1 / (V1 + V_d).
    b = curve(P0, P1, V0, T, "isothermal")
    p0a, p1a = P0 + P_ATM, P1 + P_ATM
    V1 = V0 * p0a / p1a
    assert pytest.approx(V1) == b.V1
    assert b.stored_volume == pytest.approx(V0 - V1)
    for Vd in (0.0, 0.01, 0.1, 0.3):
        p, _ = b.pressure(Vd)
        assert p + P_ATM == pytest.approx(p1a * V1 / (V1 + Vd), rel=1e-12)
    # Delivering all the stored fluid brings the bank back to the precharge pressure.
    assert b.pressure(V0 - V1)[0] == pytest.approx(P0, rel=1e-12)


def test_adiabatic_bank_exponent():
    # Charge isothermal, discharge p V^1.4 = const from the charged state.
    b = curve(P0, P1, V0, T, "adiabatic")
    V1 = b.V1
    p, _ = b.pressure(0.05)
    assert p + P_ATM == pytest.approx((P1 + P_ATM) * (V1 / (V1 + 0.05)) ** 1.4, rel=1e-12)
    b2 = curve(P0, P1, V0, T, "adiabatic", polytropic_exponent=1.2)
    assert b2.pressure(0.05)[0] + P_ATM == pytest.approx(
        (P1 + P_ATM) * (V1 / (V1 + 0.05)) ** 1.2, rel=1e-12
    )


@pytest.mark.parametrize("model", ["real", "real_adiabatic"])
def test_real_gas_interpolant_against_coolprop(model):
    # The RHS evaluates a PCHIP fit of ln p(ln V); compare with direct CoolProp calls
    # at volumes between the grid nodes, over the whole discharge.
    b = curve(P0, P1, V0, T, model)
    m = PropsSI("Dmass", "P", P0 + P_ATM, "T", T, "Nitrogen") * V0
    assert b.bank.gas_mass == pytest.approx(m)
    assert pytest.approx(m / PropsSI("Dmass", "P", P1 + P_ATM, "T", T, "Nitrogen")) == b.V1
    s1 = PropsSI("Smass", "P", P1 + P_ATM, "T", T, "Nitrogen")
    for V in np.linspace(0.7 * b.V1, V0, 37) * 1.0003:
        if model == "real":
            direct = PropsSI("P", "Dmass", m / V, "T", T, "Nitrogen")
        else:
            direct = PropsSI("P", "Dmass", m / V, "Smass", s1, "Nitrogen")
        assert b.gas_pressure_abs(V)[0] == pytest.approx(direct, rel=1e-6)


def test_real_isothermal_is_near_boyle_at_moderate_pressure():
    # Nitrogen at 20 C and 7-21 MPa has Z = 1.0..1.04: the real and ideal isothermal
    # pressures after the same delivery agree within a few percent.
    real = curve(P0, P1, V0, T, "real")
    ideal = curve(P0, P1, V0, T, "isothermal")
    assert real.pressure(0.05)[0] == pytest.approx(ideal.pressure(0.05)[0], rel=0.05)


@pytest.mark.parametrize("model", ["isothermal", "adiabatic", "real", "real_adiabatic"])
def test_derivative_against_finite_difference(model):
    b = curve(P0, P1, V0, T, model)
    for Vd in (0.0, 0.02, 0.15, 0.3):
        h = 1e-7
        fd = (b.pressure(Vd + h)[0] - b.pressure(Vd - h)[0]) / (2 * h)
        assert b.pressure(Vd)[1] == pytest.approx(fd, rel=1e-4)


def test_exhausted_bank_collapses_smoothly():
    # Past the point where the gas fills V0 the bottles hold no fluid: the pressure
    # falls to zero gauge within 1 % of V0, continuously.
    b = curve(P0, P1, V0, T, "isothermal")
    Ve = b.stored_volume
    assert b.pressure(Ve)[0] == pytest.approx(P0, rel=1e-9)
    assert b.pressure(Ve + 0.005 * V0)[0] < P0
    assert b.pressure(Ve + 0.011 * V0)[0] == 0.0
    assert math.isfinite(b.pressure(Ve + 0.0049 * V0)[1])


def test_bad_inputs_raise():
    with pytest.raises(ValueError, match="must exceed precharge"):
        curve(P1, P0, V0, T)
    with pytest.raises(ValueError, match="gas_model"):
        curve(P0, P1, V0, T, "vanderwaals")


@pytest.mark.parametrize("model", tuple(GAS_LAWS))
@pytest.mark.parametrize(("p0", "p1"), [(1000.0, 3000.0), (2000.0, 5000.0), (5000.0, 15000.0)])
def test_ode_curve_agrees_with_the_sizing(model, p0, p1):
    # One bank, two uses: the ODE's curve (closed form or PCHIP through CoolProp nodes)
    # and the sizing's exact state (CoolProp at each point) must give the same pressure
    # over the whole discharge, from charge until the bottles are empty. 0.1 % is the
    # agreement the two need for the report's bank check and the simulated bank to tell
    # the same story; the interpolant is ~1e-6 (test above), the ideal laws exact.
    bank = Bank(p0 * PSI, p1 * PSI, V0, T, model)
    ode = BankCurve(bank)
    for v_d in np.linspace(0.0, bank.stored_volume * (1.0 - 1e-9), 41):
        sizing = pressure_after_delivery(bank, v_d)
        assert sizing is not None
        assert ode.pressure(v_d)[0] == pytest.approx(sizing, rel=1e-3)


def test_gas_models_are_the_workbook_choices():
    # One choice list (parameters.GasModel, which the schema reads); hydraulics may not
    # import parameters, so gas.py keeps the registry and this test keeps them equal.
    assert tuple(SUPPLY.key("gas_model").choices) == tuple(GAS_LAWS) == get_args(GasModel)
