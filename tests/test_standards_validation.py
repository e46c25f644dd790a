"""Validation against published worked examples (issue 13): each case cites its source and
argues its tolerance. Nothing here compares the code with its own earlier output.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import math

import pytest

from bopreport.compliance.accumulator import usable_volume
from bopreport.compliance.checks import shear_check
from bopreport.compliance.sizing import (
    Bottles,
    annex_c_efficiency,
    bottles_for,
    rp53_required_volume,
    size_stack,
)
from bopreport.constants import INCH, LB_PER_FT, LBF, P_ATM, PSI, US_GAL
from bopreport.hydraulics.gas import Bank, nitrogen_property
from bopreport.hydraulics.shear import (
    C3_TABLE,
    cameron_c3,
    cameron_eb702d_pressure,
    cameron_eb702d_psi,
    oem_nominal_weight_psi,
    shear_force_distortion_energy,
)
from bopreport.hydraulics.shear_methods import peak_shear_force
from bopreport.outcome import SizingFunction
from bopreport.parameters import DrillPipe, Well
from bopreport.workbook.template import build_workbook, save_atomic
from bopreport.workbook.validate import load_workbook
from tests.conftest import ROOT
from tests.simcases import simple_case


def fahrenheit(f: float) -> float:
    return (f - 32.0) / 1.8 + 273.15


def fn(name: str, close_gal: float, count: int = 1, **kw) -> SizingFunction:
    base = {
        "kind": "ram",
        "open_volume": None,
        "closing_ratio": None,
        "mopflps": None,
        "well_control": True,
        "simulated": False,
        "source": "test",
    }
    base.update(kw)
    return SizingFunction(name=name, count=count, close_volume=close_gal * US_GAL, **base)


# =========================================================================== one bottle
# Source: the usual Koomey example (oilandgasdrilling blog 2011; petrolengineering.com):
# a 10 gal bottle precharged to 1000 psi, charged to 3000 psi, minimum 1200 psi, 80 F.


def bottle(model: str, atmosphere: float | None = None) -> Bank:
    kw = {} if atmosphere is None else {"atmospheric_pressure": atmosphere}
    return Bank(1000 * PSI, 3000 * PSI, 10 * US_GAL, fahrenheit(80.0), model, **kw)


def test_one_bottle_ideal_gas_is_5_gal():
    # The textbook's Boyle arithmetic on gauge pressures: 10 (1000/1200 - 1000/3000) = 5
    # exactly, so 1e-12 relative (rounding only).
    assert usable_volume(bottle("isothermal", 0.0), 1200 * PSI) / US_GAL == pytest.approx(5.0)
    # With absolute pressures (+14.696 psi) it is 4.988 gal: the textbook's 5.0 is gauge
    # arithmetic, 0.25 % optimistic. Expected from the same closed form, by hand.
    atm = P_ATM / PSI  # 14.696 psi
    p0, p1, p2 = 1000 + atm, 1200 + atm, 3000 + atm
    by_hand = 10.0 * p0 * (1.0 / p1 - 1.0 / p2)
    got = usable_volume(bottle("isothermal"), 1200 * PSI) / US_GAL
    assert got == pytest.approx(by_hand, rel=1e-9)


def test_one_bottle_real_nitrogen_is_4_79_gal():
    # Real nitrogen (Span et al. 2000 through CoolProp) at 80 F, absolute pressures:
    # about 4.79 gal (issue 13). Tolerance 0.005 gal: the figure is given to 0.01 gal.
    got = usable_volume(bottle("real"), 1200 * PSI) / US_GAL
    assert got == pytest.approx(4.79, abs=0.005)


def test_the_books_4_91_comes_from_rounded_z_factors():
    """A published book gives 4.91 gal with Z factors read from a chart to two decimals.

    The book's exact Z values were not seen; Z = 1.00, 1.01 and 1.05 at 1000, 1200 and
    3000 psi with its gauge arithmetic reproduce 4.91 to 0.01 gal. CoolProp's Z at 80 F
    are 0.998, 1.001 and 1.062: the charged-state Z of 1.05 instead of 1.062 understates
    the gas left at charge and so overstates the usable fluid by about 0.1 gal. This test
    checks both halves of that explanation, not the book's number against the code.
    """
    book = 10.0 * 1000.0 * (1.01 / 1200.0 - 1.05 / 3000.0) / 1.00
    assert book == pytest.approx(4.91, abs=0.01)
    t = fahrenheit(80.0)
    z = [nitrogen_property("Z", "P", (p + 14.696) * PSI, "T", t) for p in (1000.0, 1200.0, 3000.0)]
    assert z[2] == pytest.approx(1.062, abs=0.001) and abs(z[2] - 1.05) > 0.01
    assert abs(z[0] - 1.00) < 0.005 and abs(z[1] - 1.01) < 0.01


# =========================================================================== a stack, RP 53
# Source: the classic surface sizing example (drilling handbooks, e.g. Lapeyrouse): one
# annular 24.1 gal, three rams 11.8 gal, two valves 0.46 gal, close all + 50 %: 90.63 gal,
# 19 bottles of 5 gal usable each.


def test_rp53_stack_90_63_gal_19_bottles():
    stack = (
        fn("annular", 24.1, kind="annular"),
        fn("ram", 11.8, count=3),
        fn("valve", 0.46, count=2, kind="valve"),
    )
    need = rp53_required_volume(stack) / US_GAL
    assert need == pytest.approx(90.63, abs=1e-9)  # exact decimal arithmetic
    assert bottles_for(need, 5.0) == 19  # 18.13 bottles, rounded up


# =========================================================================== Annex C Example 6
# Source: the public reproduction of API 16D 3rd ed. Annex C Example 6 (surface stack,
# 85 F +/- 15 F, RWP 3000 psig, precharge 1624 psig given; Method B functions annular
# 9.81, shear ram 12.2, pipe ram 3.5, valve 0.85 gal; Method C annular 9.81 and shear ram
# 12.2 gal (CR 21.1, MOPFLPS 1500); MOP 1958 psig): about 213 gal, Method C governing.


def example_6(precharge_psig: float) -> tuple[float, float]:
    """(Method B, Method C) gas volume [gal] at the worst temperature of each."""
    stack = (
        fn("annular", 9.81, kind="annular"),
        fn("shear ram", 12.2, closing_ratio=21.1, mopflps=1500 * PSI),
        fn("pipe ram", 3.5, well_control=False),
        fn("valve", 0.85, kind="valve", well_control=False),
    )
    bank = Bottles(
        3000 * PSI,
        precharge_psig * PSI,
        10 * US_GAL,
        None,
        tuple(fahrenheit(f) for f in (70.0, 85.0, 100.0)),  # type: ignore[arg-type]
    )
    # the stack's RWP (5000 psi) only enters MOPFLPS + RWP/CR = 1737 psi < 1958
    sizing = size_stack(stack, bank, 5000 * PSI, {"MOP given": 1958 * PSI})
    worst = {}
    for r in sizing.rows:
        if r.method in ("16d3_b", "16d3_c"):
            worst[r.method] = max(worst.get(r.method, 0.0), r.required_gas_volume / US_GAL)
    assert sizing.minimum_pressure == pytest.approx(1958 * PSI)
    return worst["16d3_b"], worst["16d3_c"]


def test_example_6_211_gal_governed_by_method_c():
    # Precharge 1624 psig taken as gauge (+14.696 psi): 211 gal. Tolerance 1 gal: the
    # reproduction gives whole gallons and reads NIST tables rather than CoolProp.
    b, c = example_6(1624.0)
    assert c == pytest.approx(211.1, abs=1.0)
    assert c > b  # Method C governs (B needs about 103 gal)


def test_example_6_213_gal_when_the_precharge_is_read_as_absolute():
    # The reproduction looks up the given precharge density at 1624 "psia" (its
    # workbook's quirk): a precharge 14.7 psi lower, less gas, more volume: 213 gal.
    # Entering 1624 - 14.696 psig here is the same state, and gives its 213 gal.
    _, c = example_6(1624.0 - 14.696)
    assert c == pytest.approx(213.0, abs=1.0)


def test_annex_c_efficiency_is_boyle_for_ideal_conditions():
    # Invariant: at low pressure nitrogen is nearly ideal, and the isothermal pressure-
    # limited efficiency tends to Boyle's p0 (1/p2 - 1/p1) (to 0.2 % at 2-10 bar).
    t = 300.0
    p0, p1, p2 = 2e5, 10e5, 4e5
    rho0 = nitrogen_property("Dmass", "P", p0, "T", t)
    pl, vl = annex_c_efficiency(rho0, p1, p2, t, isentropic=False)
    assert pl == pytest.approx(p0 * (1 / p2 - 1 / p1), rel=2e-3)
    assert vl == pytest.approx(1 - p0 / p1, rel=2e-3)


# =========================================================================== shear, Cameron
# Source: a public shear verification package for a Cameron U 13-5/8 in ISR: closing
# area 224.5 in^2, closing ratio 17.9, 6,800 psi well, C3 0.18 (Cameron EB 702 D).
# Tolerance 0.5 psi: the package prints whole psi, so its figure is the exact value
# rounded, at most half a psi away (the exact values are 2,490.6, 2,232.0 and 1,755.8).

ISR_CASES = pytest.mark.parametrize(
    ("weight", "yield_ksi", "expected"),
    [(19.5, 135.0, 2491.0), (14.0, 165.0, 2232.0), (10.4, 165.0, 1756.0)],
    ids=["5in-19.5-S135-135ksi", "4in-14.0-S135-165ksi", "2-7/8in-10.4-S135-165ksi"],
)


@ISR_CASES
def test_cameron_u_isr_shear_pressures(weight, yield_ksi, expected):
    c3 = 0.18  # the package's C3 (the table refuses ISR S-135: 0.18 vs 0.19, see below)
    entry = next(e for e in C3_TABLE if e.source.startswith("public shear verification"))
    assert (entry.ram_type, entry.grade, entry.c3) == ("ISR", "S-135", c3)
    p = cameron_eb702d_psi(weight, yield_ksi * 1e3, 6800.0, 224.5, 17.9, c3)
    assert p == pytest.approx(expected, abs=0.5)
    # The same in SI, and the thesis form with C1 = A_close, C2 = A_close / CR.
    si = cameron_eb702d_pressure(
        weight * LB_PER_FT, yield_ksi * 1e3 * PSI, 6800 * PSI, 224.5 * INCH**2, 17.9, c3
    )
    assert si / PSI == pytest.approx(p, rel=1e-12)
    thesis = oem_nominal_weight_psi(weight, yield_ksi * 1e3, 6800.0, 224.5, 224.5 / 17.9, c3)
    assert thesis == pytest.approx(p, rel=1e-12)


def _isr_case(weight: float, yield_ksi: float):
    """The package's operator as the model sees it: no tail rod, so the close area is the
    piston's (224.5 in^2) and the rod's is 224.5 / 17.9 in^2; no friction, no lines' heads:
    the quasi-static requirement is then the package's closing pressure."""
    piston = math.sqrt(4.0 * 224.5 / math.pi) * INCH
    rod = math.sqrt(4.0 * 224.5 / 17.9 / math.pi) * INCH
    base = simple_case(piston_diameter=piston, rod_diameter=rod, stroke=0.2, mass=100.0)
    pipe = DrillPipe(
        True,
        outer_diameter=5.0 * INCH,
        inner_diameter=4.276 * INCH,
        nominal_weight=weight * LB_PER_FT,
        grade="S-135",
        yield_strength=yield_ksi * 1e3 * PSI,
        shear_method="cameron_eb702d",
        oem_ram_type="ISR",
        oem_c3=0.18,  # entered from the package, with its bulletin
        shear_bulletin_revision="EB 702 D",
    )
    return dataclasses.replace(base, drill_pipe=pipe, well=Well(well_pressure=6800 * PSI))


@ISR_CASES
def test_cameron_u_isr_through_the_shear_check(weight, yield_ksi, expected):
    """The selectable shear_method: the force the model applies (C3 w sigma_y) and the
    regulator pressure the shear check asks (well on the rod added) give the package's
    closing pressure; the row names C3, its bulletin and the revision."""
    params = _isr_case(weight, yield_ksi)
    force = peak_shear_force(params.drill_pipe, params.cylinder.close_area)
    assert force / LBF == pytest.approx(0.18 * weight * yield_ksi * 1e3, rel=1e-12)
    row = next(r for r in shear_check(params).rows if r.method == "cameron_eb702d")
    assert row.selected
    assert row.regulator_pressure_needed / PSI == pytest.approx(expected, abs=0.5)
    assert "C3 = 0.18 (ISR S-135; EB 702 D" in row.constants
    assert "entered (DrillPipe.oem_c3)" in row.constants


def test_distortion_energy_beside_cameron_for_the_5_in_pipe():
    # 5 in 19.5 lb/ft, wall 0.362 in (API 5DP): distortion energy at 135 ksi gives a
    # smaller force than Cameron's C3 w sigma (0.18 x 19.5 x 135,000 = 473,850 lbf):
    # sigma A / sqrt(3) = 411,000 lbf. Both by hand from the same data.
    area = 3.14159265358979 / 4 * (5.0**2 - (5.0 - 2 * 0.362) ** 2) * INCH**2
    de = shear_force_distortion_energy(area, 135e3 * PSI) / 4.4482216152605
    assert de == pytest.approx(411_060, rel=1e-3)
    assert de < 0.18 * 19.5 * 135e3


# Source for the C3 rows: the public lookup of an open-source shear tool (secondary,
# docs/standards.md), grades E-75, L-80, X-95, G-105, P-110, Q-125, S-135.
SBR_LOOKUP = (0.33, 0.31, 0.30, 0.24, 0.24, 0.24, 0.23)
TYPE_B_LOOKUP = (0.28, 0.26, 0.25, 0.22, 0.22, 0.22, 0.19)
GRADES = ("E-75", "L-80", "X-95", "G-105", "P-110", "Q-125", "S-135")


@pytest.mark.parametrize(
    ("grade", "sbr", "type_b"), list(zip(GRADES, SBR_LOOKUP, TYPE_B_LOOKUP, strict=True))
)
def test_c3_by_ram_group_and_grade(grade, sbr, type_b):
    assert cameron_c3("SBR", grade).c3 == sbr
    for ram in ("DS", "DSI", "DVS", "Super Shear"):
        assert cameron_c3(ram, grade).c3 == type_b
    if grade != "S-135":
        assert cameron_c3("ISR", grade).c3 == type_b


def test_sbr_s135_is_0_23_with_its_source():
    e = cameron_c3("SBR", "S-135")
    assert e.c3 == 0.23 and e.bulletin == "EB 702 D" and "public C3 lookup" in e.source
    # the shearing blind ram takes more force than the other group on every grade
    assert all(s > b for s, b in zip(SBR_LOOKUP, TYPE_B_LOOKUP, strict=True))


def test_c3_lookup_refuses_ambiguous_or_missing_entries():
    # ISR S-135: 0.18 in the 2018 verification package, 0.19 in the lookup; which revision
    # gives which is not known, so no revision named (or any revision) picks one
    with pytest.raises(ValueError, match="differs between revisions") as err:
        cameron_c3("ISR", "S-135")
    assert "0.19" in str(err.value) and "0.18" in str(err.value)
    assert "shear_bulletin_revision naming its revision" in str(err.value)
    with pytest.raises(ValueError, match="does not guess"):
        cameron_c3("ISR", "S-135", "EB 702 D")
    with pytest.raises(KeyError, match="enter it from the bulletin"):
        cameron_c3("ISR", "V-150")
    # spelling of the designation and grade is not significant
    assert cameron_c3("sbr", "S135").c3 == 0.23
    assert cameron_c3("supershear", "g105").c3 == 0.22


def test_cameron_method_without_a_table_row_is_refused_by_the_model():
    pipe = dataclasses.replace(_isr_case(19.5, 135.0).drill_pipe, oem_c3=None)
    with pytest.raises(ValueError, match="differs between revisions"):
        peak_shear_force(pipe, 224.5 * INCH**2)
    # an entered C3 overrides the table and is what the force uses
    given = dataclasses.replace(pipe, oem_c3=0.19, shear_bulletin_revision="EB 702 D rev X")
    assert peak_shear_force(given, 1.0) / LBF == pytest.approx(0.19 * 19.5 * 135e3, rel=1e-12)


def test_dimensional_weight_2_92_against_steel_density():
    """w' = 2.92 (OD^2 - ID^2) lb/ft for pipe without a nominal weight. Steel at 7850
    kg/m^3 (0.2836 lb/in^3) over pi/4 (OD^2 - ID^2) in^2 and 12 in of length weighs
    2.67 (OD^2 - ID^2) lb/ft (plain end); 2.92 is that times about 1.09, the nominal-to-
    plain-end ratio of drill pipe: for 5 in 19.5 lb/ft (wall 0.362 in, API 5DP) it gives
    the nominal weight to 1 %."""
    lb_per_in3 = 7850.0 * 0.45359237**-1 * 0.0254**3  # kg/m^3 -> lb/in^3
    assert lb_per_in3 == pytest.approx(0.2836, abs=1e-4)
    plain_end = lb_per_in3 * math.pi / 4.0 * 12.0  # lb/ft per in^2 of OD^2 - ID^2
    assert plain_end == pytest.approx(2.67, abs=0.01)
    od, id_ = 5.0, 5.0 - 2 * 0.362
    assert 2.92 * (od**2 - id_**2) == pytest.approx(19.5, rel=0.01)
    assert 19.5 / (plain_end * (od**2 - id_**2)) == pytest.approx(2.92 / plain_end, rel=0.01)
    # the model takes it when no nominal weight is given, and says so in the row
    base = _isr_case(19.5, 135.0)
    pipe = dataclasses.replace(base.drill_pipe, nominal_weight=0.0)
    w = 2.92 * (od**2 - 4.276**2)  # the case's ID
    assert peak_shear_force(pipe, 1.0) / LBF == pytest.approx(0.18 * w * 135e3, rel=1e-9)
    params = dataclasses.replace(base, drill_pipe=pipe)
    row = next(r for r in shear_check(params).rows if r.method == "cameron_eb702d")
    assert "w' = 2.92 (OD^2 - ID^2)" in row.constants


# =========================================================================== missing inputs


def test_missing_inputs_are_named_not_guessed():
    """Without the low and high temperatures the Annex C rows name them and give no
    number; the 2nd-edition rows, which need only the bank temperature, still size."""
    stack = (fn("annular", 9.81, kind="annular"), fn("ram", 12.2, closing_ratio=7.0))
    bank = Bottles(3000 * PSI, 1000 * PSI, 10 * US_GAL, 8, (None, 293.15, None))
    sizing = size_stack(stack, bank, 5000 * PSI, {"MOP given": 1200 * PSI})
    annex = [r for r in sizing.rows if r.method.startswith("16d3")]
    assert annex and all(r.bottles_needed is None for r in annex)
    assert all("Supply.sizing_temperature_low" in r.missing for r in annex)
    others = [r for r in sizing.rows if not r.method.startswith("16d3")]
    assert all(r.bottles_needed is not None for r in others)
    assert sizing.governing.startswith(next(r.label for r in sizing.rows if r.governs))


def test_functions_sheet_rules(tmp_path):
    """A row without close volume (not simulated) and two simulated rows are errors with
    their cells."""
    spec = importlib.util.spec_from_file_location(
        "surface", ROOT / "input_sheets" / "surface_13_5_8_10k.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    rows = [list(r) for r in mod.FUNCTIONS]
    rows[1][3] = None  # blind rams without close volume
    rows[2][8] = True  # a second simulated row
    wb = build_workbook(
        mod.VALUES,
        tables={"Piping": mod.PIPING, "Components": mod.COMPONENTS, "Functions": rows},
    )
    path = save_atomic(wb, tmp_path / "bad.xlsx")
    issues = [i for i in load_workbook(path).issues if i.sheet == "Functions"]
    text = " | ".join(f"{i.cell} {i.message}" for i in issues)
    assert "close_volume is required for 'Blind rams'" in text
    assert "more than one row says simulated = yes" in text


# =========================================================================== 16D 2nd ed. A, B
# Source: the public port of the API 16D 2nd ed. sizing workbook (secondary; docs/
# standards.md): usable fraction per unit of gas volume min(pressure-limited / 1.0,
# volume-limited / 1.5) for Method A (ideal gas) and / 1.4 for Method B (real nitrogen),
# isothermal. Pressure-limited: the gas law between charge and the minimum pressure,
# p0 (1/p_min - 1/p_charge) for an ideal gas; volume-limited: 1 - V_charge / V_precharge,
# 1 - p0/p_charge for an ideal gas, 1 - rho0/rho_charge for real nitrogen. The port's
# defaults: 85 F, charge 3000 psig, precharge 1700 psig, MOP 1958 psig, 11 gal bottles,
# 26.36 gal required -> 9 and 9 bottles; 16D 3rd ed. Example 6 (precharge 1624 psig,
# 10 gal bottles) -> Method A 10 bottles. The expected counts below come from the
# closed forms evaluated here, not from the tool.

EXAMPLE_6_FUNCTIONS = (
    fn("annular", 9.81, kind="annular"),
    fn("shear ram", 12.2, closing_ratio=21.1, mopflps=1500 * PSI),
    fn("pipe ram", 3.5, well_control=False),
    fn("valve", 0.85, kind="valve", well_control=False),
)  # 26.36 gal in all


def _second_edition(precharge_psig: float, bottle_gal: float):
    bank = Bottles(
        3000 * PSI,
        precharge_psig * PSI,
        bottle_gal * US_GAL,
        None,
        tuple(fahrenheit(f) for f in (70.0, 85.0, 100.0)),  # type: ignore[arg-type]
    )
    sizing = size_stack(EXAMPLE_6_FUNCTIONS, bank, 5000 * PSI, {"MOP given": 1958 * PSI})
    return {r.method: r for r in sizing.rows if r.method in ("16d2_a", "16d2_b", "rp53")}


def _ideal_fractions(precharge_psig: float) -> tuple[float, float]:
    atm = P_ATM / PSI
    p0, p1, p2 = precharge_psig + atm, 3000.0 + atm, 1958.0 + atm
    return p0 * (1.0 / p2 - 1.0 / p1), 1.0 - p0 / p1


def _real_fractions(precharge_psig: float) -> tuple[float, float]:
    t = fahrenheit(85.0)
    rho = [
        nitrogen_property("Dmass", "P", (p + P_ATM / PSI) * PSI, "T", t)
        for p in (precharge_psig, 3000.0, 1958.0)
    ]
    return rho[0] * (1.0 / rho[2] - 1.0 / rho[1]), 1.0 - rho[0] / rho[1]


def test_16d2_port_defaults_9_and_9_bottles():
    rows = _second_edition(1700.0, 11.0)
    assert sum(f.close_volume for f in EXAMPLE_6_FUNCTIONS) / US_GAL == pytest.approx(26.36)
    pl, vl = _ideal_fractions(1700.0)  # 0.3004, 0.4312: volume / 1.5 = 0.2875 governs
    a = min(pl, vl / 1.5)
    assert a == vl / 1.5
    assert math.ceil(26.36 / (11.0 * a)) == 9  # 8.34 bottles
    assert rows["16d2_a"].bottles_needed == 9 and rows["16d2_a"].limited_by == "volume"
    assert rows["16d2_a"].usable_per_bottle / US_GAL == pytest.approx(11.0 * a, rel=1e-9)
    pl, vl = _real_fractions(1700.0)
    b = min(pl, vl / 1.4)
    assert math.ceil(26.36 / (11.0 * b)) == 9
    assert rows["16d2_b"].bottles_needed == 9
    assert rows["16d2_b"].usable_per_bottle / US_GAL == pytest.approx(11.0 * b, rel=1e-6)
    # the slip this replaces, pressure-limited / 1.5, asked 12: the RP 53 rule's count
    assert math.ceil(26.36 / (11.0 * pl_ideal_over(1700.0, 1.5))) == 12
    assert rows["rp53"].bottles_needed == 12


def pl_ideal_over(precharge_psig: float, factor: float) -> float:
    return _ideal_fractions(precharge_psig)[0] / factor


def test_16d2_method_a_on_example_6_is_10_bottles():
    rows = _second_edition(1624.0, 10.0)
    pl, vl = _ideal_fractions(1624.0)  # 0.2871, 0.4564 / 1.5 = 0.3043: pressure governs
    assert pl < vl / 1.5
    assert math.ceil(26.36 / (10.0 * pl)) == 10  # 9.18 bottles
    assert rows["16d2_a"].bottles_needed == 10 and rows["16d2_a"].limited_by == "pressure"
    assert rows["16d2_a"].design_factor == "1.0 pressure / 1.5 volume"


# =========================================================================== shear, West 2004
# Source: the West Engineering Services Shear Ram Capabilities Study (MMS, 2004) regression
# as an open-source shear calculator publishes it (secondary): F [kip] = C + A 0.577
# sigma_eval Area + B elongation + 2 SD, band 135-200 ksi minimum yield: C -35.11,
# A 0.630, B 4.489, SD 76.69, R^2 0.30. Worked here by hand for 5 in 19.5 lb/ft S-135
# (wall 0.362 in, API 5DP), no tensile strength given (sigma_eval = 135 / 0.85 ksi),
# elongation 15 %.


def test_west_2004_by_hand_for_5_in_s135():
    from bopreport.hydraulics.shear import west_2004_shear_force

    area_in2 = math.pi / 4.0 * (5.0**2 - (5.0 - 2 * 0.362) ** 2)  # 5.275 in^2
    sigma_ksi = 135.0 / 0.85  # 158.8 ksi
    mean = -35.11 + 0.630 * 0.577 * sigma_ksi * area_in2 + 4.489 * 15.0  # 336.7 kip
    total = mean + 2 * 76.69  # 490.1 kip
    assert total == pytest.approx(490.1, abs=0.1)
    est = west_2004_shear_force(area_in2 * INCH**2, 135e3 * PSI, 15.0)
    assert est.force / (1e3 * LBF) == pytest.approx(total, rel=1e-9)
    assert est.two_sd / (1e3 * LBF) == pytest.approx(153.38, rel=1e-9)
    assert est.r_squared == 0.30 and est.sigma_basis == "yield / 0.85"
    # a tensile strength given replaces yield / 0.85
    uts = west_2004_shear_force(area_in2 * INCH**2, 135e3 * PSI, 15.0, 150e3 * PSI)
    assert uts.sigma_basis == "tensile strength" and uts.force < est.force
    # outside the one band with published constants it refuses (G-105: 105 ksi)
    with pytest.raises(ValueError, match="not guessed"):
        west_2004_shear_force(area_in2 * INCH**2, 105e3 * PSI, 15.0)
