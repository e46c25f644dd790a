"""Accumulator sizing (bopreport.compliance.accumulator): usable volume, pressure left, temperature.

Expected values are hand calculations written out below, a published worked example,
or physical invariants; none is copied from the code's output. Pressures are gauge in
psi (converted with PSI); the functions add one standard atmosphere, 14.6959 psi.
"""

from __future__ import annotations

import dataclasses

import pytest

from bopreport.compliance.accumulator import (
    check_accumulator,
    empty_pressure,
    precharge_at_temperature,
    pressure_after_delivery,
    required_volume,
    usable_volume,
)
from bopreport.constants import P_ATM, PSI, US_GAL
from bopreport.hydraulics.gas import GAS_LAWS, Bank, bank_from_supply
from bopreport.parameters import Supply

GAL = US_GAL  # [m^3]
ATM_PSI = P_ATM / PSI  # 14.6959 psi


def bank(p0: float, pc: float, gas_gal: float = 100.0, model: str = "isothermal", **kw) -> Bank:
    """A bank from psi gauge and gallons of nominal gas volume."""
    return Bank(p0 * PSI, pc * PSI, gas_gal * GAL, gas_model=model, **kw)


# 10 bottles of 11 gal nominal, each with 10 gal of gas (the bladder takes the rest), as in
# the usual API-style surface example: precharge 1000, charge 3000, minimum 1200 psi gauge.
SURFACE = bank(1000.0, 3000.0, gas_gal=10 * 10.0)


def test_boyle_usable_volume_hand_calculation():
    # Absolute: p0 = 1014.696, pc = 3014.696, pmin = 1214.696 psia; V0 = 100 gal.
    # V_charge = 100 * 1014.696 / 3014.696 = 33.658 gal
    # V_min    = 100 * 1014.696 / 1214.696 = 83.535 gal
    # usable   = 83.535 - 33.658 = 49.877 gal (gauge arithmetic would give 50.0 gal)
    assert usable_volume(SURFACE, 1200.0 * PSI) / GAL == pytest.approx(49.877, abs=1e-3)
    assert SURFACE.charge_gas_volume / GAL == pytest.approx(33.658, abs=1e-3)


def test_boyle_matches_published_example_with_15_psi_atmosphere():
    # Jean Verges' accumulator spreadsheet (public): 10 gal gas, 1000/3000/1200 psig,
    # atmosphere taken as 15 psi: V1 = 1015*10/3015 = 3.366 gal, V2 = 8.352 gal,
    # usable 4.986 gal per bottle (its intermediate rounding; unrounded 4.9874).
    one = bank(1000.0, 3000.0, gas_gal=10.0, atmospheric_pressure=15.0 * PSI)
    assert usable_volume(one, 1200.0 * PSI) / GAL == pytest.approx(4.986, abs=2e-3)


def test_boyle_pressure_after_delivery_hand_calculation():
    # p V = p0 V0 = 1014.696 psia * 100 gal = 101469.6 psia gal.
    # Delivering 30 gal: V = 33.658 + 30 = 63.658 gal -> p = 1593.97 psia = 1579.28 psig.
    p = pressure_after_delivery(SURFACE, 30.0 * GAL)
    assert p is not None and p / PSI == pytest.approx(1579.28, abs=0.01)


def test_adiabatic_usable_volume_hand_calculation():
    # Charge is isothermal (V_charge = 33.658 gal as above); discharge p V^1.4 = const:
    # V_min = 33.658 * (3014.696 / 1214.696)^(1/1.4) = 33.658 * 2.48185^0.714286
    #       = 33.658 * 1.91418 = 64.428 gal -> usable = 30.770 gal
    adiabatic = dataclasses.replace(SURFACE, gas_model="adiabatic")
    assert usable_volume(adiabatic, 1200.0 * PSI) / GAL == pytest.approx(30.770, abs=1e-3)


@pytest.mark.parametrize("model", tuple(GAS_LAWS))
def test_delivering_the_usable_volume_leaves_the_minimum_pressure(model):
    # Invariant: pressure_after_delivery inverts usable_volume for every gas model.
    b = bank(2000.0, 5000.0, model=model)
    v = usable_volume(b, 2200.0 * PSI)
    p = pressure_after_delivery(b, v)
    assert p is not None and p / PSI == pytest.approx(2200.0, rel=1e-6)


def test_real_gas_gives_less_than_ideal_at_5000_psi():
    # Nitrogen at 15 degC is less compressible than an ideal gas above ~2000 psi
    # (Z ~ 1.19 at 5000 psi vs ~ 1.0 at 2000 psi), so the charged gas takes more room
    # and less fluid is stored: the real-gas usable volume is smaller.
    ideal = usable_volume(bank(2000.0, 5000.0), 2200.0 * PSI)
    real = usable_volume(bank(2000.0, 5000.0, model="real"), 2200.0 * PSI)
    assert real < 0.95 * ideal


def test_real_gas_tends_to_ideal_at_low_pressure():
    # At 50-150 psi nitrogen's Z differs from 1 by well under 0.5 %.
    ideal = usable_volume(bank(50.0, 150.0), 60.0 * PSI)
    real = usable_volume(bank(50.0, 150.0, model="real"), 60.0 * PSI)
    assert real == pytest.approx(ideal, rel=5e-3)


@pytest.mark.parametrize(
    ("isothermal", "adiabatic"), [("isothermal", "adiabatic"), ("real", "real_adiabatic")]
)
@pytest.mark.parametrize(("p0", "pc", "pmin"), [(1000.0, 3000.0, 1200.0), (2000.0, 5000.0, 2200.0)])
def test_adiabatic_gives_less_than_isothermal(isothermal, adiabatic, p0, pc, pmin):
    # Expanding gas that cannot take heat in cools and its pressure falls faster.
    iso = usable_volume(bank(p0, pc, model=isothermal), pmin * PSI)
    adi = usable_volume(bank(p0, pc, model=adiabatic), pmin * PSI)
    assert 0.0 < adi < iso


def test_empty_pressure_and_minimum_below_precharge():
    # Isothermal gas refills V0 exactly at precharge; below that nothing more comes out,
    # so a minimum under precharge gives all the stored fluid, 100 - 33.658 = 66.342 gal.
    assert empty_pressure(SURFACE) == pytest.approx(1000.0 * PSI)
    assert usable_volume(SURFACE, 500.0 * PSI) / GAL == pytest.approx(66.342, abs=1e-3)
    assert usable_volume(SURFACE, 3000.0 * PSI) == 0.0
    # Adiabatic: p at V0 = 3014.696 * (33.658/100)^1.4 psia, below precharge.
    assert empty_pressure(dataclasses.replace(SURFACE, gas_model="adiabatic")) < 1000.0 * PSI


def test_bank_that_empties_reports_none_and_fails():
    assert pressure_after_delivery(SURFACE, 70.0 * GAL) is None  # stores 66.342 gal
    result = check_accumulator(SURFACE, 70.0 * GAL, 1200.0 * PSI)
    assert not result.passed and result.pressure_after is None and "empties" in result.message


def test_check_passes_until_the_required_pressure():
    # Required pressure: max(MOP 1200, precharge 1000 + 200) = 1200 psi -> usable 49.877 gal.
    ok = check_accumulator(SURFACE, 49.8 * GAL, 1200.0 * PSI)
    short = check_accumulator(SURFACE, 49.95 * GAL, 1200.0 * PSI)
    assert ok.passed and not short.passed
    assert ok.required_pressure == pytest.approx(1200.0 * PSI)
    assert ok.volume_margin == pytest.approx((49.877 - 49.8) / 49.877, abs=1e-4)
    d = ok.to_dict()
    assert d["pass"] is True and d["usable_volume_m3"] == pytest.approx(49.877 * GAL, rel=1e-4)


def test_precharge_margin_governs_when_mop_is_low():
    # MOP 1050 psi is below precharge + 200 = 1200 psi: the 200 psi criterion governs.
    # Delivering 45 gal: V = 78.658 gal, p = 101469.6/78.658 = 1290.0 psia = 1275.3 psig.
    assert check_accumulator(SURFACE, 45.0 * GAL, 1050.0 * PSI).passed
    # 52 gal: V = 85.658 gal -> 1184.6 psia = 1169.9 psig, above MOP but below 1200.
    result = check_accumulator(SURFACE, 52.0 * GAL, 1050.0 * PSI)
    assert not result.passed
    assert check_accumulator(SURFACE, 52.0 * GAL, 1050.0 * PSI, precharge_margin=0.0).passed


def test_required_volume_sequences():
    assert required_volume(10.0) == 10.0
    assert required_volume(10.0, 9.0, "close_open_close") == 29.0  # 2 x close + open
    assert required_volume(10.0, 9.0, "close_open_close", safety_factor=1.5) == 43.5
    with pytest.raises(ValueError):
        required_volume(10.0, sequence="close_open_close")
    with pytest.raises(ValueError):
        required_volume(10.0, safety_factor=0.9)


def test_precharge_temperature_correction():
    # To read 1000 psig at a 4 degC seabed, fill at 20 degC to
    # (1000 + 14.696) * 293.15 / 277.15 - 14.696 = 1058.58 psig.
    # (The thesis eq. 45 on gauge values with +273 gives 1000 * 293 / 277 = 1057.76.)
    fill = precharge_at_temperature(1000.0 * PSI, 277.15, 293.15)
    assert fill / PSI == pytest.approx(1058.58, abs=0.01)
    back = precharge_at_temperature(fill, 293.15, 277.15)
    assert back / PSI == pytest.approx(1000.0, abs=1e-9)
    # Real nitrogen at constant density: p = rho R T (1 + B(T) rho) with the second virial
    # coefficient B < 0 and rising with T below the Boyle temperature (~327 K), so the
    # pressure climbs faster than the ideal p ~ T; the difference stays a few percent.
    real = precharge_at_temperature(1000.0 * PSI, 277.15, 293.15, real_gas=True)
    assert fill < real < 1.02 * fill
    with pytest.raises(ValueError):
        precharge_at_temperature(1000.0 * PSI, 4.0, 20.0 - 273.15)


def test_bank_from_supply():
    supply = Supply(
        mode="accumulator",
        regulator_pressure=1500.0 * PSI,
        accumulator_charge_pressure=3000.0 * PSI,
        accumulator_precharge_pressure=1000.0 * PSI,
        bottle_volume=10.0 * GAL,
        bottle_count=10,
        gas_model="adiabatic",
    )
    b = bank_from_supply(supply, temperature=288.15)
    assert b.gas_volume == pytest.approx(100.0 * GAL) and b.exponent == 1.4
    with pytest.raises(ValueError, match="precharge_temperature"):
        bank_from_supply(supply)
    with pytest.raises(ValueError, match="bottle_volume"):
        bank_from_supply(dataclasses.replace(supply, bottle_volume=None), temperature=288.15)


def test_bank_validation():
    with pytest.raises(ValueError, match="must exceed precharge"):
        bank(3000.0, 1000.0)
    with pytest.raises(ValueError, match="gas_model"):
        bank(1000.0, 3000.0, model="vdw")
    with pytest.raises(ValueError, match="exponent"):
        bank(1000.0, 3000.0, model="adiabatic", polytropic_exponent=0.5)
