"""The stack sizing's per-function pressures and bank checks: a worked example per check,
each expected value derived here (closed form or the gas law evaluated directly), never
copied from the tool's output."""

from __future__ import annotations

import dataclasses

import pytest

from bopreport.compliance.sizing import (
    Bottles,
    high_temperature_precharge,
    minimum_pressures,
    pump_recharge,
    size_stack,
)
from bopreport.constants import P_ATM, PSI, US_GAL
from bopreport.hydraulics.gas import nitrogen_property
from bopreport.text.findings import reason_text
from tests.test_standards_validation import EXAMPLE_6_FUNCTIONS, fahrenheit, fn

ATM = P_ATM / PSI


def _bank(precharge_psig: float = 1700.0, **kw) -> Bottles:
    base = {
        "charge_pressure": 3000 * PSI,
        "precharge_pressure": precharge_psig * PSI,
        "bottle_volume": 11 * US_GAL,
        "installed": 20,
        "temperatures": tuple(fahrenheit(f) for f in (70.0, 85.0, 100.0)),
    }
    base.update(kw)
    return Bottles(**base)  # type: ignore[arg-type]


# ------------------------------------------------------------------ per-function pressures


def test_a_5k_function_on_a_10k_stack_uses_its_own_rating():
    # A ram of closing ratio 7 rated 5000 psi on a 10,000 psi stack: its Annex C Method B
    # floor is 5000 / 7 = 714 psi, not 10000 / 7 = 1429 psi.
    own = fn("5K ram", 10.0, closing_ratio=7.0, rated_pressure=5000 * PSI)
    stack = fn("10K ram", 10.0, closing_ratio=7.0)
    floors, _ = minimum_pressures((own,), 10000 * PSI, {})
    assert floors["16d3_b"] / PSI == pytest.approx(5000 / 7, rel=1e-12)
    floors, _ = minimum_pressures((stack,), 10000 * PSI, {})
    assert floors["16d3_b"] / PSI == pytest.approx(10000 / 7, rel=1e-12)


def test_the_closing_pressure_raises_the_2nd_edition_floor():
    # An annular that needs 1,500 psi to close: the bank must still supply 1,500 psi,
    # whatever the minimum operating pressure the workbook gives (1,200 psi here).
    annular = fn("annular", 9.81, kind="annular", closing_pressure=1500 * PSI)
    ram = fn("ram", 12.2)
    sizing = size_stack((annular, ram), _bank(1000.0), 5000 * PSI, {"MOP given": 1200 * PSI})
    second = [r for r in sizing.rows if r.method in ("rp53", "16d2_a", "16d2_b")]
    assert all(r.minimum_pressure / PSI == pytest.approx(1500.0) for r in second)
    floors, basis = minimum_pressures((annular, ram), 5000 * PSI, {"MOP given": 1200 * PSI})
    assert basis == "annular: pressure to close"
    # an annular outside the well-control sequence does not enter Method C's floor
    off = dataclasses.replace(annular, well_control=False)
    floors, _ = minimum_pressures((off, ram), 5000 * PSI, {"MOP given": 1200 * PSI})
    assert floors["16d3_c"] / PSI == pytest.approx(1200.0)
    assert floors["rp53"] / PSI == pytest.approx(1500.0)


# ------------------------------------------------------------------ precharge, high temperature


def test_precharge_at_the_high_temperature_must_stay_below_the_rwp():
    # 2800 psig precharged at 20 degC, heated to 60 degC in the sealed bottle: Gay-Lussac
    # on absolute pressure gives (2800 + 14.7) 333.15 / 293.15 - 14.7 = 3184 psig, above
    # the 3000 psi RWP; real nitrogen at the same density (evaluated here) reads more,
    # 3336 psig: its pressure rises faster than the ideal gas's at this density (Z > 1).
    b = _bank(2800.0, temperatures=(273.15, 293.15, 333.15))
    ideal = (2800 + ATM) * 333.15 / 293.15 - ATM
    rho = nitrogen_property("Dmass", "P", (2800 + ATM) * PSI, "T", 293.15)
    real = nitrogen_property("P", "Dmass", rho, "T", 333.15) / PSI - ATM
    check = high_temperature_precharge(b)
    assert check.value / PSI == pytest.approx(real, rel=1e-9)
    assert 3000 < ideal < real < 1.06 * ideal
    assert check.passed is False and "NOT below" in check.message
    # 1700 psig at 85 F heated to 100 F: (1714.7) 310.93 / 302.59 - 14.7 = 1747 psig
    ok = high_temperature_precharge(_bank(1700.0))
    assert ok.passed is True
    assert ok.value / PSI == pytest.approx(
        1714.7 * fahrenheit(100) / fahrenheit(85) - ATM, rel=0.01
    )
    missing = high_temperature_precharge(_bank(temperatures=(None, 293.15, None)))
    assert missing.passed is None and "Supply.sizing_temperature_high" in missing.message


# ------------------------------------------------------------------ optimum precharge


def test_optimum_precharge_method_a_closed_form():
    # Method A, ideal gas: p0 (1/p2 - 1/p1) = (1 - p0/p1) / 1.5 at the optimum, so
    # p0 = 1 / (1.5/p2 - 0.5/p1) absolute: 1682.0 psia = 1667.3 psig for 3000 / 1958 psig.
    p1, p2 = 3000 + ATM, 1958 + ATM
    expected = 1.0 / (1.5 / p2 - 0.5 / p1) - ATM
    assert expected == pytest.approx(1667.3, abs=0.1)
    sizing = size_stack(EXAMPLE_6_FUNCTIONS, _bank(), 5000 * PSI, {"MOP given": 1958 * PSI})
    optima = {o.method: o for o in sizing.precharge_optima}
    assert optima["16d2_a"].precharge / PSI == pytest.approx(expected, abs=0.05)
    assert not optima["16d2_a"].capped
    # RP 53's pressure-limited fluid rises with the precharge up to the minimum pressure,
    # and Method C's optimum (pressure-limited = volume-limited) lies at or above it:
    # both, and so the combined optimum, sit at the cap, the minimum operating pressure
    for m in ("rp53", "16d3_c", "combined"):
        assert optima[m].capped and optima[m].precharge / PSI == pytest.approx(1958.0, rel=1e-6)
    # the combined optimum needs no more bottles than the governing method at 1700 psig
    governing = max(r.bottles_needed for r in sizing.rows if r.bottles_needed is not None)
    assert optima["combined"].bottles_needed <= governing


# ------------------------------------------------------------------ pump recharge


def test_pump_recharge_time_15_and_30_min():
    # 20 bottles of 11 gal, precharge 1700 psig at 85 F, charged to 3000 psig: each takes
    # 11 (1 - rho0 / rho1) gal of fluid (real N2, isothermal): 4.43 gal, 88.5 gal in all.
    t = fahrenheit(85.0)
    rho0 = nitrogen_property("Dmass", "P", (1700 + ATM) * PSI, "T", t)
    rho1 = nitrogen_property("Dmass", "P", (3000 + ATM) * PSI, "T", t)
    volume = 20 * 11.0 * (1.0 - rho0 / rho1)
    boyle = 20 * 11.0 * (1 - 1714.7 / 3014.7)  # 94.9 gal: real N2 stores 7 % less (Z > 1)
    assert 0.9 * boyle < volume < boyle
    b = _bank(pump_flow_all=6.5 * US_GAL / 60, pump_flow_one_lost=2.8 * US_GAL / 60)
    all_pumps, one_lost = pump_recharge(b)
    assert all_pumps.value / 60 == pytest.approx(volume / 6.5, rel=1e-6)  # 13.6 min
    assert all_pumps.passed is True and all_pumps.limit == 15 * 60
    assert one_lost.value / 60 == pytest.approx(volume / 2.8, rel=1e-6)  # 31.6 min
    assert one_lost.passed is False and one_lost.limit == 30 * 60
    assert "not confirmed" in all_pumps.source
    none = pump_recharge(_bank())
    assert all(c.passed is None and "Supply.pump_flow" in c.message for c in none)


# ------------------------------------------------------------------ subsea, at depth


def test_subsea_floors_add_the_sea_head():
    # 1500 m of 1025 kg/m^3 sea: 1025 x 9.80665 x 1500 = 15.08 MPa = 2186.8 psi. A 15K ram
    # of closing ratio 10.8 needs 15000 / 10.8 = 1388.9 psi above the sea it works in:
    # 3575.7 psi at depth; an annular's 1,500 psi to close, 3686.8 psi.
    sea = 1025.0 * 9.80665 * 1500.0
    assert sea / PSI == pytest.approx(2186.8, abs=0.1)
    ram = fn("shear ram", 30.0, closing_ratio=10.8)
    annular = fn("annular", 40.0, kind="annular", closing_pressure=1500 * PSI)
    floors, basis = minimum_pressures((ram, annular), 15000 * PSI, {}, ambient=sea)
    b_floor = max(15000 / 10.8, 1500.0) * PSI + sea
    assert floors["16d3_b"] == pytest.approx(b_floor, rel=1e-12)
    assert floors["rp53"] / PSI == pytest.approx(1500.0 + sea / PSI, rel=1e-12)
    assert "sea head 2187 psi" in basis
    # the workbook's minimum operating pressure is entered at depth: taken as it is
    floors, _ = minimum_pressures((ram,), 15000 * PSI, {"MOP": 4000 * PSI}, ambient=sea)
    assert floors["16d3_c"] / PSI == pytest.approx(4000.0)


def test_deck_precharge_for_a_subsea_bank():
    # 3690 psig at depth and 4 degC; set on deck at 20 degC. Gay-Lussac on absolute
    # pressure: (3690 + 14.7) 293.15 / 277.15 - 14.7 = 3904 psig; real nitrogen at the same
    # density (evaluated here) reads a little more at the warmer deck.
    b = _bank(3690.0, charge_pressure=6100 * PSI, temperatures=(277.15, 277.15, 283.15))
    ideal = (3690 + ATM) * 293.15 / 277.15 - ATM
    rho = nitrogen_property("Dmass", "P", (3690 + ATM) * PSI, "T", 277.15)
    real = nitrogen_property("P", "Dmass", rho, "T", 293.15) / PSI - ATM
    assert ideal == pytest.approx(3904, abs=1)
    assert real > ideal
    sizing = size_stack(
        EXAMPLE_6_FUNCTIONS, b, 15000 * PSI, {"MOP": 3890 * PSI}, 2186.8 * PSI, 293.15
    )
    note = next(
        n for n in map(reason_text, sizing.notes) if n.startswith("Precharge to set on deck")
    )
    assert f"{real:.0f} psig" in note
    assert any("sea head at the stack, 2187 psi" in n for n in map(reason_text, sizing.notes))
    without = size_stack(EXAMPLE_6_FUNCTIONS, b, 15000 * PSI, {"MOP": 3890 * PSI}, 2186.8 * PSI)
    assert any("Supply.deck_temperature not given" in n for n in map(reason_text, without.notes))


def test_a_subsea_build_sizes_with_the_simulations_sea_head():
    """stack_sizing takes the sea at the stack from the simulation's ambient_pressures
    (one definition of the hydrostatics), and the workbook's deck temperature."""
    from bopreport.compliance.sizing import stack_sizing
    from bopreport.parameters import StackFunction
    from bopreport.simulation.requirement import ambient_pressures
    from bopreport.workbook.validate import load_parameters
    from tests.conftest import ROOT

    p = load_parameters(ROOT / "input_sheets" / "subsea_18_3_4_15k.xlsx").parameters
    ram = StackFunction("shear ram", "ram", 2, 30 * US_GAL, 28 * US_GAL, 10.8)
    p = dataclasses.replace(
        p,
        functions=(ram,),
        # a low minimum operating pressure, so that the ram's own floor at depth governs
        supply=dataclasses.replace(
            p.supply, deck_temperature=293.15, minimum_operating_pressure=1000 * PSI
        ),
    )
    sea = ambient_pressures(p)[1]
    expected = p.project.water_depth * p.fluid.seawater_density * 9.80665
    assert sea == pytest.approx(expected, rel=1e-12)
    sizing = stack_sizing(p, {}, None)
    b = next(r for r in sizing.rows if r.method == "16d3_b")
    own = p.project.rated_working_pressure / 10.8 + sea  # 1389 + 2187 psi
    assert own > 1000 * PSI + sea / 2
    assert b.minimum_pressure == pytest.approx(own, rel=1e-12)
    notes = map(reason_text, sizing.notes)
    assert any(n.startswith("Precharge to set on deck at 20 degC") for n in notes)
