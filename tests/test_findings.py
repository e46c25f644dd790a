"""Typed findings and the one formatter per code (bopreport.text.findings).

Expected texts: the SI sentences are the ones results.json has carried since the
simulation first wrote them (docs/contract.md section 3, ``scenarios[].warnings``), so a
formatter that drifts is a contract change; the user-unit figures are derived here from
the exact unit definitions of bopreport.constants (1 psi = 6894.757 Pa, 1 in = 25.4 mm,
1 US gal = 3.785411784 L).
"""

from __future__ import annotations

import typing

import pytest

from bopreport.constants import P_ATM
from bopreport.report.format import prefs_from_units
from bopreport.simulation.findings import Finding, FindingCode, Notice
from bopreport.text.findings import SENTENCES, sentence
from bopreport.text.warnings import si_text, user_text

FIELD = prefs_from_units({"pressure": "psi", "length": "in", "volume": "gal"})


def test_every_code_has_one_formatter() -> None:
    """The Literal of codes and the formatter table are one list: a code added to one
    and not the other fails here."""
    assert set(typing.get_args(FindingCode)) == set(SENTENCES)


def _line(code: FindingCode, **values: float) -> Finding:
    return Finding(code, "close line", ("hydraulic hose", "steel pipe"), values=values)


CASES = [
    (
        Finding("volume_check", values={"delivered": 1.2345e-3, "expected": 1.2e-3, "error": 0.01}),
        "volume check: 1.234 L delivered to the chamber against 1.200 L swept plus "
        "compression (+1.00% of A S)",
    ),
    (
        _line("friction_roughness", relative_roughness=0.0787, range_high=0.05, diameter=0.0254),
        "friction factor: relative roughness 0.0787 in the close line (hydraulic hose, steel "
        "pipe, ID 25.4 mm) is beyond the Colebrook/Moody range 0..0.05",
    ),
    (
        _line(
            "friction_reynolds_high", reynolds=2.5e8, range_low=4e3, range_high=1e8, diameter=0.0254
        ),
        "friction factor: Re up to 2.5e+08 in the close line (hydraulic hose, steel pipe, ID "
        "25.4 mm) is beyond the Colebrook range 4e+03..1e+08",
    ),
    (
        _line("friction_transitional", reynolds=2500.0, diameter=0.0254),
        "friction factor: peak Re 2500 in the close line (hydraulic hose, steel pipe, ID 25.4 "
        "mm) is transitional (2000..4000); the factor there is a smooth interpolation between "
        "64/Re and Colebrook",
    ),
    (
        Finding("drag_reynolds", "ram", values={"reynolds": 3.1e5, "range_high": 2e5}),
        "ram drag: Re up to 3.1e+05, beyond the Haider-Levenspiel range Re <= 2e+05",
    ),
    (
        Finding("bank_emptied", "accumulator bank", values={"asked": 0.0312, "stored": 0.0276}),
        "accumulator bank emptied: 31.2 L asked of the 27.6 L of control fluid (liquid) it "
        "held at charge pressure",
    ),
    (
        Finding("bank_below_mop", values={"lowest": 8.0e6, "minimum_operating": 8.274e6}),
        "accumulator bank fell to 8.00 MPa, below the minimum operating pressure 8.27 MPa",
    ),
    (
        Finding("lugre_deflection", values={"deflection": 0.0123}),
        "LuGre: bristle deflection at break-away F_s/sigma0 = 12.3 mm, far above the "
        "micro-scale the model describes (thesis: 0-40 um); sigma0 is probably too low for "
        "this force",
    ),
    (
        Finding(
            "cavitation",
            "open chamber",
            t0=4.97,
            t1=5.0,
            values={"limit_absolute": 30e3, "lowest": 22.3e3 - P_ATM, "t_lowest": 4.99, "air": 0.0},
        ),
        "cavitation: the open chamber fell below 30 kPa absolute between t = 4.97 s and 5.00 s, "
        "to 22.3 kPa absolute (-0.079 MPa gauge) at t = 4.99 s: air and vapour come out of "
        "the fluid there; with no entrained air (Fluid.entrained_air_fraction = 0) the model "
        "lets it fall below vacuum, which is not physical",
    ),
    (
        Finding("regulator_choked", "regulator", values={"drop": 1.8e7, "inlet": 2.0e7, "fl": 0.9}),
        "regulator: the orifice loss of its cv reached 18.00 MPa with the bank at 20.00 MPa, "
        "beyond the non-choked range F_L^2 (p_1 abs) with F_L = 0.9 (ISA-75.01.01): the flow "
        "is choked there and the orifice law passes more than the valve does (the close is "
        "then faster than the regulator allows)",
    ),
]


@pytest.mark.parametrize(("finding", "expected"), CASES, ids=[c[0].code for c in CASES])
def test_si_sentence(finding: Finding, expected: str) -> None:
    assert sentence(finding) == expected


def test_user_units_replace_every_si_unit() -> None:
    """In US field units the same findings name no L, mm, kPa or MPa (the bristle
    deflection excepted: a micro-scale length the thesis states in mm and um)."""
    for finding, _ in CASES:
        text = sentence(finding, FIELD)
        if finding.code == "lugre_deflection":
            continue
        for si in (" L ", " mm)", " kPa", " MPa"):
            assert si not in text, (finding.code, text)


def test_user_unit_figures() -> None:
    """8.00 MPa / 6894.757 Pa = 1160.3 psi (4 figures: 1160); 8.274 MPa = 1200.0 psi;
    31.2 L / 3.785411784 L = 8.242 gal (3 figures: 8.24); ID 25.4 mm = 1.00 in."""
    assert "fell to 1160 psi, below the minimum operating pressure 1200 psi" in sentence(
        CASES[6][0], FIELD
    )
    assert sentence(CASES[5][0], FIELD).startswith("accumulator bank emptied: 8.24 gal asked")
    assert "ID 1.00 in)" in sentence(CASES[1][0], FIELD)


def test_notice_scope_and_si_text() -> None:
    """results.json's warning is 'scope: sentence'; a workbook issue has its own cell."""
    f = CASES[6][0]
    assert si_text(Notice("scenario_1", f)) == f"scenario_1: {sentence(f)}"
    assert si_text(Notice(text="Supply!B3: usual range")) == "Supply!B3: usual range"
    assert user_text([Notice("scenario_1", f)], {}, FIELD) == (f"scenario_1: {sentence(f, FIELD)}",)


def test_findings_are_frozen_and_hashable() -> None:
    """A finding handed on cannot be edited, and equal findings dedupe (a run records each
    once: solver keeps dict.fromkeys order)."""
    f = CASES[0][0]
    with pytest.raises(TypeError):
        f.values["delivered"] = 0.0  # type: ignore[index]
    twin = Finding("volume_check", values=dict(f.values))
    assert twin == f and len({f, twin}) == 1


def test_compliance_findings_in_si_and_in_the_users_unit() -> None:
    """The seal-off assumption and the operator peak: results.json keeps the psi text it
    has carried (1,350 psi = 9.308 MPa: 1350 x 6894.757 Pa), an SI report says bar (a
    workbook in bar must not read psi: 9.308 MPa = 93.08 bar)."""
    seal = Finding(
        "seal_assumed",
        "Supply",
        values={
            "pressure": 1350 * 6894.757293168361,
            "fraction": 0.9,
            "reference": 1500 * 6894.757293168361,
            "sea_at_vent": 0.0,
            "reference_base": 1500 * 6894.757293168361,
            "static_at_set_point": 1500 * 6894.757293168361,
        },
    )
    assert sentence(seal).startswith("seal-off is ASSUMED at 1,350 psi (9.31 MPa) at the close")
    bar = prefs_from_units({"pressure": "bar"})
    assert sentence(seal, bar).startswith("seal-off is ASSUMED at 93.08 bar at the close")
    assert "psi" not in sentence(seal, bar)
    peak = Finding("operator_peak", "scenario_1", t0=5.68, values={"peak": 12.5e6, "ambient": 0.0})
    # 12.5 MPa / 6894.757 Pa = 1812.97 psi -> "1,813 psi"; 125.0 bar in an SI report
    assert sentence(peak).startswith(
        "peak close-chamber pressure 1,813 psi in scenario_1 at t = 5.68 s; not checked"
    )
    assert "125.0 bar" in sentence(peak, bar)
    rated = Finding(
        "operator_peak",
        "scenario_1",
        t0=5.68,
        values={"peak": 12.5e6, "ambient": 0.0, "rated": 10e6},
    )
    assert sentence(rated).endswith("above the rated operator pressure 1,450 psi")  # 10 MPa


# ------------------------------------------------------- a run's outcome, the bank check
# SI texts: results.json's scenarios[].message and accumulator_checks[].message as the
# simulation and compliance.accumulator wrote them before they were typed (the golden
# examples hold them byte for byte); user-unit figures derived from the unit definitions.

PSI_PA = 6894.757293168361
SI = prefs_from_units({"pressure": "bar", "length": "mm", "volume": "L"})


def test_a_sealed_run_in_si_and_in_the_users_units() -> None:
    f = Finding("run_sealed", t0=7.184, t1=7.512, values={"seal_pressure": 1500 * PSI_PA})
    assert sentence(f) == (
        "closed in 7.18 s, sealed at 7.51 s (close-chamber pressure 10.34 MPa (1,500 psi))"
    )
    assert sentence(f, FIELD).endswith("(close-chamber pressure 1500 psi)")
    assert sentence(f, SI).endswith("(close-chamber pressure 103.4 bar)")  # 10.342 MPa


def test_a_stall_in_the_users_units_names_travel_force_and_pressure() -> None:
    f = Finding(
        "run_does_not_move",
        where="close",
        values={
            "travel": 0.0254,  # 1 in
            "stroke": 0.1778,  # 7 in
            "available": 4448.2216152605,  # 1,000 lbf
            "resisting": 8896.443230521,  # 2,000 lbf
            "supply": 1000 * PSI_PA,
            "required": 2000 * PSI_PA,
            "operators": 1.0,
        },
    )
    assert sentence(f) == (
        "does not close: the ram stopped at 25.4 mm of 178 mm. Moving it needs 8.9 kN against "
        "break-away friction, well pressure and back-pressure, 13.790 MPa at the regulator "
        "(quasi-static, thesis eq. 48); the supply gives 6.895 MPa, short by 6.895 MPa (4.4 kN)"
    )
    field = sentence(f, prefs_from_units({"pressure": "psi", "length": "in", "force": "lbf"}))
    assert "stopped at 1.00 in of 7.00 in" in field
    assert "needs 2000 lbf" in field and "(1000 lbf)" in field
    assert "2000 psi at the regulator" in field and "short by 1000 psi" in field
    assert "MPa" not in field and "kN" not in field and "mm" not in field


def test_a_surge_only_shear_says_its_pressures_in_the_users_unit() -> None:
    values = {
        "surge": 500 * PSI_PA,
        "credited": 0.0,
        "supply": 1500 * PSI_PA,
        "available": 1400 * PSI_PA,
        "needed": 1600 * PSI_PA,
        "shortfall": 200 * PSI_PA,
        "required": 1700 * PSI_PA,
    }
    f = Finding("shear_surge", t0=10.0, t1=10.5, values=values)
    si = sentence(f)
    assert "transient surge of 3.45 MPa (500 psi)" in si and "not credited" in si
    field = sentence(f, FIELD)
    # 4 significant figures in the user's unit
    for psi in ("500.0", "1500", "1400", "1600", "200.0", "1700"):
        assert f"{psi} psi" in field
    assert "MPa" not in field and field.endswith("closed in 10.00 s, sealed at 10.50 s")


def test_the_bank_check_in_si_and_in_gallons() -> None:
    values = {
        "required": 3 * 3.785411784e-3,  # 3 gal
        "usable": 5 * 3.785411784e-3,
        "stored": 20 * 3.785411784e-3,
        "required_pressure": 1200 * PSI_PA,
        "after": 1350 * PSI_PA,
        "passed": 1.0,
    }
    f = Finding("accumulator_check", where="isothermal", values=values)
    assert sentence(f) == (
        "isothermal: 1350 psi left after 11.36 L, at or above the required 1200 psi "
        "(usable 18.93 L)"
    )
    assert sentence(f, FIELD) == (
        "isothermal: 1350 psi left after 3.000 gal, at or above the required 1200 psi "
        "(usable 5.000 gal)"
    )
    short = Finding(
        "accumulator_check",
        where="isothermal",
        values={**values, "after": 1100 * PSI_PA, "passed": 0.0},
    )
    assert sentence(short, FIELD).startswith(
        "isothermal: 1100 psi left after 3.000 gal, below the required 1200 psi"
    )
    empties = Finding("accumulator_check", where="isothermal", values={**values, "passed": 0.0})
    empties = Finding(
        "accumulator_check",
        where="isothermal",
        values={k: v for k, v in empties.values.items() if k != "after"},
    )
    assert sentence(empties, SI) == (
        "the bank empties: it stores 75.71 L of control fluid (liquid) at charge, the "
        "function needs 11.36 L"
    )


def test_a_verdict_reason_says_its_records_in_the_readers_units() -> None:
    from bopreport.text.findings import reason_text

    f = Finding("run_sealed", t0=1.0, t1=2.0, values={"seal_pressure": 1500 * PSI_PA})
    parts = ("FAIL: the response times pass, but the ", f)
    assert reason_text(parts) == "FAIL: the response times pass, but the " + sentence(f)
    assert reason_text(parts, FIELD).endswith("(close-chamber pressure 1500 psi)")


def test_a_composed_sentences_quantities_in_the_readers_units() -> None:
    """A sizing note's pressures, temperatures and volumes: results.json keeps its psig,
    degC and gal words; the report says them in its own units with the degree sign
    (1 psi = 6894.757 Pa, 1 bar = 1e5 Pa, 1 US gal = 3.785411784 L)."""
    from bopreport.simulation.findings import Quantity
    from bopreport.text.findings import reason_text

    note = (
        "Precharge to set on deck at ",
        Quantity(293.15, "degC"),
        ": ",
        Quantity(1000 * PSI_PA, "psig"),
        ", delivering ",
        Quantity(10 * 3.785411784e-3, "gal"),
        ".",
    )
    assert (
        reason_text(note) == "Precharge to set on deck at 20 degC: 1000 psig, delivering 10.0 gal."
    )
    assert reason_text(note, SI) == (
        "Precharge to set on deck at 20 \u00b0C: 68.95 bar, delivering 37.85 L."
    )
    assert reason_text(note, FIELD) == (
        "Precharge to set on deck at 20 \u00b0C: 1000 psig, delivering 10.00 gal."
    )
