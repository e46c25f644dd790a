"""What the Supply pressures are measured from (workbook.references), and the slip rule's
way to confirm an unusual value (workbook.cells.slip_confirmed).

The sea head is derived here, independently of the code: 1025 kg/m^3 (the subsea
example's Fluid.seawater_density, 'standard sea water') x 9.80665 m/s^2 (standard
gravity, exact) x 1500 m (its Project.water_depth) = 15,077,724 Pa = 2186.84 psi.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import openpyxl
import pytest

from bopreport.pipeline import check_workbook
from bopreport.workbook import cells
from bopreport.workbook import schema as S
from tests.conftest import ROOT, find_row, make_edited

SUBSEA = ROOT / "input_sheets" / "subsea_18_3_4_15k.xlsx"
PSI = 6894.757293168361  # Pa: 0.45359237 kg x 9.80665 m/s^2 / (0.0254 m)^2
SEA_HEAD = 1025.0 * 9.80665 * 1500.0  # [Pa] see the module docstring
SOURCE = 5  # column E of a parameter sheet


def subsea(folder: Path, name: str = "case.xlsx", **supply: tuple) -> Path:
    """The shipped subsea example with Supply rows set to (value, unit[, source])."""
    wb = openpyxl.load_workbook(SUBSEA)
    ws = wb["Supply"]
    for key, entry in supply.items():
        row = find_row(ws, key)
        ws.cell(row, 2).value, ws.cell(row, 3).value = entry[0], entry[1]
        if len(entry) > 2:
            ws.cell(row, SOURCE).value = entry[2]
    out = folder / name
    wb.save(out)
    return out


def _supply_issues(path: Path) -> list:
    return [i for i in check_workbook(path).issues if i.sheet == "Supply"]


def test_the_shipped_subsea_example_states_its_reference_and_has_no_usual_warning() -> None:
    # its regulator is 3000 psi above ambient entered as 5187 psi gauge to the surface:
    # a usual set point, which the usual range (500-5000 psi above ambient) must not flag
    loaded = check_workbook(SUBSEA)
    assert not loaded.issues, loaded.issues
    assert abs(loaded.parameters.supply.regulator_pressure / PSI - 5187) < 1e-9


@pytest.mark.slow  # runs several simulations or reads workbooks
def test_above_ambient_at_1500_m_is_the_surface_gauge_entry_plus_the_sea_head(
    tmp_path: Path,
) -> None:
    above = {"regulator_pressure": (3000, "psi"), "accumulator_charge_pressure": (5000, "psi")}
    above |= {"accumulator_precharge_pressure": (1500, "psi")}
    above |= {"minimum_operating_pressure": (1700, "psi")}
    gauge = {k: ((v + SEA_HEAD / PSI), u) for k, (v, u) in above.items()}
    a = check_workbook(
        subsea(tmp_path, "above.xlsx", pressure_reference=("above_ambient_at_bop", None), **above)
    )
    g = check_workbook(
        subsea(tmp_path, "gauge.xlsx", pressure_reference=("surface_gauge", None), **gauge)
    )
    assert not a.errors and not g.errors
    pa, pg = a.parameters.supply, g.parameters.supply
    for key in above:
        assert getattr(pa, key) == pytest.approx(getattr(pg, key), rel=1e-14), key
    # everything else the model takes is the same: the same simulation (it is a function
    # of the Parameters alone), the same checks
    same = {k: getattr(pg, k) for k in above}
    assert replace(a.parameters, supply=replace(pa, **same)) == g.parameters
    # the echo keeps the entry and says what the model used
    echo = {r.key: r for s in a.echo if s.name == "Supply" for r in s.rows}
    row = echo["regulator_pressure"]
    assert (row.entered, row.unit) == ("3000", "psi above ambient")
    assert float(row.si) == pytest.approx(3000 * PSI + SEA_HEAD, rel=1e-6)


def test_above_ambient_on_a_surface_stack_adds_nothing(tmp_path: Path) -> None:
    # a surface BOP's ambient is the atmosphere (its water_depth puts no sea on it)
    path = make_edited(
        tmp_path,
        {
            "Project": {"stack_type": "surface"},
            "Supply": {"pressure_reference": "above ambient at BOP"},
        },
    )
    loaded = check_workbook(path)
    assert loaded.parameters.supply.regulator_pressure == pytest.approx(1500 * PSI)


def test_a_regulator_below_the_sea_head_is_an_error_at_its_cell(tmp_path: Path, run_cli) -> None:
    # 2000 psi gauge to the surface at 1500 m: 187 psi below the sea at the BOP; the
    # supply line rises 2 m (subsea example Piping), which lowers it by 1040 g 2 = 3 psi
    path = subsea(
        tmp_path, regulator_pressure=(2000, "psi"), pressure_reference=("surface_gauge", None)
    )
    errors = [i for i in _supply_issues(path) if i.severity == "error"]
    assert [(e.cell, e.key) for e in errors] == [("B3", "regulator_pressure")]
    assert f"{SEA_HEAD / PSI:.1f} psi" in errors[0].message
    assert "above_ambient_at_bop" in errors[0].message
    proc = run_cli("validate", path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "Supply!B3" in proc.stdout + proc.stderr


def test_the_same_regulator_stated_above_ambient_is_read(tmp_path: Path) -> None:
    path = subsea(
        tmp_path,
        regulator_pressure=(2000, "psi"),
        pressure_reference=("above_ambient_at_bop", None),
    )
    assert not [i for i in _supply_issues(path) if i.severity == "error"]


def test_a_blank_reference_on_a_subsea_stack_is_a_warning_saying_what_is_assumed(
    tmp_path: Path,
) -> None:
    # the issue's entry: the pod regulator as its panel shows it, 3000 psi, no reference
    path = subsea(tmp_path, regulator_pressure=(3000, "psi"), pressure_reference=(None, None))
    loaded = check_workbook(path)
    assert not loaded.errors  # 3000 psi gauge is above the 2187 psi sea: valid, but said
    warned = [i for i in loaded.warnings if i.key == "pressure_reference"]
    assert len(warned) == 1
    assert "surface_gauge" in warned[0].message and "2187 psi" in warned[0].message
    # today's reading: the value as entered, gauge to the surface
    assert loaded.parameters.supply.regulator_pressure == pytest.approx(3000 * PSI)


@pytest.mark.slow  # runs several simulations or reads workbooks
def test_the_usual_range_of_a_set_point_is_above_the_ambient(tmp_path: Path) -> None:
    # 6500 psi gauge at 1500 m is 4313 psi above the sea: usual; 7200 psi is 5013: not
    # (the bank's own warnings on such a set point are not the point here)
    ok = subsea(tmp_path, "ok.xlsx", regulator_pressure=(6500, "psi"))
    assert not [i for i in _supply_issues(ok) if "usual range" in i.message]
    high = subsea(tmp_path, "high.xlsx", regulator_pressure=(7200, "psi"))
    warned = [i for i in _supply_issues(high) if "usual range" in i.message]
    assert len(warned) == 1 and warned[0].severity == "warning"
    assert f"{7200 - SEA_HEAD / PSI:.1f} psi above the sea" in warned[0].message


# -------------------------------------------------------- a slip confirmed, not refused


@pytest.mark.slow  # runs several simulations or reads workbooks
def test_a_10_ms_spm_valve_is_refused_only_until_confirmed(tmp_path: Path) -> None:
    # 0.01 s is 5 x below the usual 0.05 s and usual as 0.01 min: a suspected slip, but a
    # fast electro-hydraulic SPM valve can shift in 10 ms
    refused = check_workbook(make_edited(tmp_path, {"Supply": {"spm_opening_time": (0.01, "s")}}))
    assert [(e.cell, e.key) for e in refused.errors] == [("B5", "spm_opening_time")]
    assert "0.01 min" in refused.errors[0].message and "confirmed" in refused.errors[0].message

    def confirm(wb) -> None:
        ws = wb["Supply"]
        ws.cell(find_row(ws, "spm_opening_time"), SOURCE).value = "Confirmed: OEM data, 10 ms"

    loaded = check_workbook(
        make_edited(tmp_path, {"Supply": {"spm_opening_time": (0.01, "s")}}, fn=confirm)
    )
    assert not loaded.errors
    warned = [w for w in loaded.warnings if w.key == "spm_opening_time"]
    assert len(warned) == 1 and "Source says it is confirmed" in warned[0].message
    assert loaded.parameters.supply.spm_opening_time == 0.01


def test_a_150_mpa_bulk_modulus_written_in_mpa_is_read_with_a_warning(tmp_path: Path) -> None:
    # 150 MPa is 3.3 x below the usual 0.5 GPa and usual as 150 ksi (1.03 GPa); the
    # template offers Pa and 150 is not usual in Pa either, so MPa was chosen: a hose's
    # compliance can bring the effective modulus that low (docs/model.md)
    loaded = check_workbook(make_edited(tmp_path, {"Fluid": {"bulk_modulus": (150, "MPa")}}))
    assert not loaded.errors
    warned = [w for w in loaded.warnings if w.key == "bulk_modulus"]
    assert len(warned) == 1 and "150 ksi" in warned[0].message
    assert loaded.parameters.fluid.bulk_modulus == pytest.approx(150e6)


def test_a_unit_confirms_nothing_where_the_value_is_usual_in_the_templates_unit() -> None:
    # 2180 N where the template offers kN, 1500 bar where it offers psi: the number is
    # usual in the template's own unit, the classic slip (tests/test_false_pass.py and
    # tests/test_validation_guards.py keep both refused)
    force = S.parameter_sheet("DrillPipe").key("shear_force")
    assert cells.slip_confirmed(force, "N", ["kN"], "") == ""
    reg = S.parameter_sheet("Supply").key("regulator_pressure")
    assert cells.slip_confirmed(reg, "bar", ["psi"], "") == ""
    assert cells.slip_confirmed(reg, "bar", ["psi"], "value CONFIRMED by test") != ""
    assert cells.slip_confirmed(reg, "psi", ["bar"], "unconfirmed") == ""  # not the word


def test_a_physically_impossible_value_stays_an_error_even_confirmed(tmp_path: Path) -> None:
    # 14 m of piston is above the 10 m valid bound (schema.CYLINDER_SIZE): no Source helps
    def confirm(wb) -> None:
        ws = wb["Cylinder"]
        ws.cell(find_row(ws, "piston_diameter"), SOURCE).value = "confirmed"

    path = make_edited(tmp_path, {"Cylinder": {"piston_diameter": (14, "m")}}, fn=confirm)
    assert [e.key for e in check_workbook(path).errors] == ["piston_diameter"]


# Keys that enter a verdict and now have a usual range (a slip of their unit is caught)
VERDICT_KEYS = {
    "Friction": ("coulomb_force", "static_force", "viscous_coefficient", "lugre_sigma1"),
    "Supply": (
        "accumulator_precharge_pressure",
        "minimum_operating_pressure",
        "regulator_drop",
        "seal_pressure",
        "mopflps",
    ),
}
VERDICT_COLUMNS = {
    "Limits": ("bore_min", "bore_max", "limit"),
    "Measurements": (
        "regulator_pressure",
        "well_pressure",
        "fluid_temperature",
        "closing_time",
        "seal_time",
        "close_volume",
    ),
    "Banks": ("precharge", "minimum_operating_pressure"),
}


def test_keys_that_enter_a_verdict_have_a_usual_range() -> None:
    for sheet, keys in VERDICT_KEYS.items():
        for key in keys:
            assert S.parameter_sheet(sheet).key(key).usual != (None, None), (sheet, key)
    for sheet, columns in VERDICT_COLUMNS.items():
        for col in columns:
            assert S.table_sheet(sheet).column(col).usual != (None, None), (sheet, col)
    # and every usual range lies inside the valid one
    for spec in S.PARAMETER_SHEETS:
        for k in spec.keys:
            lo, hi = k.usual
            vlo, vhi = k.valid
            assert lo is None or vlo is None or lo >= vlo, k.name
            assert hi is None or vhi is None or hi <= vhi, k.name


def test_a_seal_friction_in_newton_for_kilonewton_is_refused(tmp_path: Path) -> None:
    # the thesis's 5 kN a side entered as 5 N: 200 x below the usual 1 kN, usual as 5 kN
    path = make_edited(
        tmp_path, {"Friction": {"coulomb_force": (5, "N"), "static_force": (7.5, "N")}}
    )
    errors = check_workbook(path).errors
    assert {e.key for e in errors} == {"coulomb_force", "static_force"}
    assert any("5 kN" in e.message for e in errors)


@pytest.mark.slow  # runs several simulations or reads workbooks
def test_uncertainty_bounds_of_a_supply_pressure_follow_its_reference(tmp_path: Path) -> None:
    """An Uncertainty row on Supply.regulator_pressure is in the reference its value is:
    2900..3100 psi above ambient at 1500 m is 2900..3100 psi plus the sea head gauge to
    the surface, around the value the model uses (3000 psi + the head), never the bare
    2900..3100 psi, which would sit ~2200 psi below it."""
    path = subsea(
        tmp_path,
        pressure_reference=("above_ambient_at_bop", None),
        regulator_pressure=(3000, "psi"),
    )
    wb = openpyxl.load_workbook(path)
    ws = wb["Uncertainty"] if "Uncertainty" in wb.sheetnames else wb.create_sheet("Uncertainty")
    header = [c.value for c in ws[1]]
    if not any(header):
        header = ["parameter", "distribution", "low", "high", "unit", "source"]
        for j, name in enumerate(header, start=1):
            ws.cell(1, j).value = name
    row = {"parameter": "Supply.regulator_pressure", "distribution": "uniform", "low": 2900}
    row |= {"high": 3100, "unit": "psi", "source": "panel gauge reading"}
    r = ws.max_row + 1
    for j, name in enumerate(header, start=1):
        key = str(name or "").split(" [")[0]
        if key in row:
            ws.cell(r, j).value = row[key]
    wb.save(path)
    loaded = check_workbook(path)
    assert not loaded.errors, loaded.errors
    (varied,) = [u for u in loaded.parameters.study.inputs if u.parameter == row["parameter"]]
    assert varied.low == pytest.approx(2900 * PSI + SEA_HEAD, rel=1e-12)
    assert varied.high == pytest.approx(3100 * PSI + SEA_HEAD, rel=1e-12)
    assert varied.low < varied.nominal < varied.high
