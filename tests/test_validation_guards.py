"""Validation that catches slips and reads field-style entries (issue 11 items 2-5 and 11,
issue 12 items 4-5). Workbooks come from tests/validation_cases.py and tests/conftest.py;
each expected outcome is argued from the physics or the file format, not copied from
the code's output."""

from __future__ import annotations

import hashlib
import math
import re
import subprocess
import zipfile
from pathlib import Path

import pytest
from pypdf import PdfReader

from bopreport import pipeline
from bopreport.constants import INCH, P_ATM, PSI, G
from bopreport.errors import InputError, SimulationError
from bopreport.workbook.cells import MAX_NAME
from bopreport.workbook.reader import read_workbook
from bopreport.workbook.validate import load_workbook
from tests.cli_inprocess import invoke
from tests.conftest import NO_STUDY, THESIS, cli_command, make_edited
from tests.validation_cases import (
    piping_row,
    set_key,
    strict_copy,
    with_external_link,
    xlsxwriter_copy,
)


def issues(path: Path, severity: str | None = None) -> list:
    found = load_workbook(path).issues
    return [i for i in found if severity is None or i.severity == severity]


def only_error(path: Path):
    errors = issues(path, "error")
    assert len(errors) == 1, errors
    return errors[0]


# ------------------------------------------------------------------ 11.2 elevation


def _dz(line: str, dz: float, length: float | None = None):
    def edit(wb):
        ws = wb["Piping"]
        r = piping_row(ws, line)
        ws.cell(r, 6).value = dz
        if length is not None:
            ws.cell(r, 3).value = length

    return edit


def test_close_section_falling_3000_m_in_50_m_is_refused(tmp_path):
    # the case that turned the thesis case from FAIL to PASS: Section B is 50 m long
    err = only_error(make_edited(tmp_path, fn=_dz("close", -3000)))
    assert (err.sheet, err.cell) == ("Piping", "F8")
    assert "Piping!C8" in err.message and "50 m" in err.message


def test_heads_that_close_the_ram_without_supply_are_refused(tmp_path):
    # 3000 m of close line falling, nothing rising back: rho g h = 854 * 9.807 * 3000
    # = 25.1 MPa = 3644 psi, more than the 1500 psi regulator
    err = only_error(make_edited(tmp_path, fn=_dz("close", -3000, 3000)))
    push = 854.0 * G * 3000 / PSI
    assert f"{push:.0f} psi" in err.message and "no supply" in err.message


def test_a_balanced_deep_circuit_is_valid(tmp_path):
    # the close line falls 3000 m and the open line rises 3000 m back to the same valve:
    # the heads cancel across the piston (and the close chamber holds 1500 psi + 25 MPa,
    # under 30,000 psi)
    def edit(wb):
        _dz("close", -3000, 3000)(wb)
        _dz("open", 3000, 3000)(wb)

    assert not issues(make_edited(tmp_path, fn=edit), "error")


@pytest.mark.parametrize(
    ("line", "dz", "chamber"),
    [("close", 2000, "close chamber"), ("vent", -3000, "open chamber")],
)
def test_a_chamber_pulled_below_vacuum_is_refused(tmp_path, line, dz, chamber):
    err = only_error(make_edited(tmp_path, fn=_dz(line, dz, abs(dz))))
    # 854 kg/m^3 over 2000 m is 16.7 MPa against a 10.3 MPa regulator; 3000 m of vent
    # below the reservoir pulls 25 MPa: both far below -1 atm
    assert chamber in err.message and "below vacuum" in err.message
    assert f"{-P_ATM / PSI:.1f} psi" in err.message


def test_a_million_metre_head_is_beyond_what_a_bop_holds(tmp_path):
    err = only_error(make_edited(tmp_path, fn=_dz("close", -1e6, 1e6)))
    assert "30,000 psi" in err.message


# ------------------------------------------------------------------ 11.3 formulas


def test_xlsxwriter_formula_is_an_error_naming_cell_formula_and_value(tmp_path):
    pytest.importorskip("xlsxwriter")
    path = xlsxwriter_copy(tmp_path / "xw.xlsx", {("Supply", "B3"): "=1500*1"})
    with zipfile.ZipFile(path) as z:  # what the writer says of its stored results
        assert b'fullCalcOnLoad="1"' in z.read("xl/workbook.xml")
    err = only_error(path)
    assert (err.sheet, err.cell) == ("Supply", "B3")
    assert "=1500*1" in err.message and "'0'" in err.message  # XlsxWriter stores 0


def test_a_computed_formula_is_a_warning_with_its_stored_value(tmp_path):
    # a formula with its result, as a spreadsheet program saves it (no fullCalcOnLoad):
    # the stored result is used, and said with the formula
    src = make_edited(tmp_path, name="src.xlsx")
    out = tmp_path / "calc.xlsx"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(out, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info)
            if info.filename == "xl/workbook.xml":
                data = data.replace(b'fullCalcOnLoad="1"', b"")
            if info.filename == "xl/worksheets/sheet4.xml":  # Supply; B3 regulator_pressure
                data = re.sub(rb'(<c r="B3"[^>]*?) t="n">', rb"\1><f>750*2</f>", data, count=1)
            zout.writestr(info, data)
    (w,) = [i for i in issues(out) if (i.sheet, i.cell) == ("Supply", "B3")]
    assert w.severity == "warning" and "=750*2" in w.message and "'1500'" in w.message


def test_hidden_rows_sheets_and_external_links_are_warnings(tmp_path):
    def edit(wb):
        wb["Solver"].sheet_state = "hidden"
        wb["Piping"].row_dimensions[3].hidden = True

    found = issues(make_edited(tmp_path, fn=edit, name="h.xlsx"), "warning")
    assert any(i.sheet == "Solver" and "hidden" in i.message for i in found)
    assert any((i.sheet, i.cell) == ("Piping", "A3") and "hidden" in i.message for i in found)
    link = issues(with_external_link(tmp_path / "link.xlsx"), "warning")
    assert any("bank_sizing.xlsx" in i.message for i in link)


# ------------------------------------------------------------------ 11.4 text and time


def test_a_long_name_is_refused_with_its_length(tmp_path):
    path = make_edited(tmp_path, {"Project": {"project_name": "x" * (MAX_NAME + 1)}})
    err = only_error(path)
    assert (err.sheet, err.cell) == ("Project", "B2") and f"{MAX_NAME + 1:,}" in err.message


def test_32000_character_project_name_ends_in_exit_2_not_a_hang(tmp_path):
    # before: did not finish in 600 s (the PDF layout grows with the square of the
    # length). The subprocess timeout is the budget, not a measured time.
    path = make_edited(tmp_path, {"Project": {"project_name": "x" * 32000}})
    out = subprocess.run(
        [*cli_command(), "build", str(path), "-o", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2, out.stderr
    assert "Project!B2" in out.stderr and "32,000 characters" in out.stderr


def test_build_time_budget_names_the_stage_and_writes_nothing(tmp_path):
    path = make_edited(tmp_path, fn=lambda wb: set_key(wb, "Solver", "max_build_time", 1e-9, "s"))
    with pytest.raises(
        SimulationError, match=r"max_build_time.*stage 'reading and validating the workbook'"
    ):
        pipeline.build(path)


@pytest.mark.parametrize(("key", "value"), [("max_build_time", 7200), ("max_wall_time", 3600)])
def test_time_budgets_have_upper_bounds(tmp_path, key, value):
    err = only_error(make_edited(tmp_path, fn=lambda wb: set_key(wb, "Solver", key, value, "s")))
    assert err.key == key and "at most" in err.message


# ------------------------------------------------------------------ 11.5 bytes once


def test_attachment_is_the_bytes_that_were_hashed_not_the_file_now(tmp_path):
    path = make_edited(tmp_path, {"DrillPipe": {"present": "no"}}, drop=NO_STUDY)  # speed
    before = path.read_bytes()
    result = pipeline.build(path)
    path.write_bytes(THESIS.read_bytes())  # saved again during the build
    pipeline.write_outputs(result, tmp_path / "out")
    attached = PdfReader(tmp_path / "out" / "report.pdf").attachments[path.name][0]
    assert attached == before
    assert hashlib.sha256(attached).hexdigest() == result.loaded.sha256
    assert read_workbook(THESIS).data == THESIS.read_bytes()


# ------------------------------------------------------------------ 11.11 messages


def test_strict_open_xml_is_named_as_such(tmp_path):
    with pytest.raises(InputError) as exc:
        load_workbook(strict_copy(tmp_path / "strict.xlsx"))
    assert "Strict Open XML" in exc.value.message
    assert len(exc.value.issues) == 1  # not eight missing sheets


def test_underscore_digit_separator_is_named(tmp_path):
    err = only_error(make_edited(tmp_path, {"Supply": {"regulator_pressure": ("1_500", "psi")}}))
    assert (
        "underscore" in err.message and "1500" in err.message and "as the unit" not in err.message
    )


def test_lugre_bristle_stiffness_that_freezes_the_ram_is_refused(tmp_path):
    # 1e15 N/m froze the thesis ram at 0.0 mm for 30 s (found by hand, issue 11.11)
    path = make_edited(tmp_path, {"Friction": {"model": "lugre", "lugre_sigma0": (1e15, "N/m")}})
    assert only_error(path).key == "lugre_sigma0"


# ------------------------------------------------------------------ 12.4 slips


@pytest.mark.parametrize(
    ("sheet", "key", "value", "unit", "meant"),
    [
        ("Cylinder", "piston_diameter", 14, "m", "14 in"),  # 14 in = 0.356 m is usual
        ("Supply", "regulator_pressure", 1500, "bar", "1500 psi"),  # 1500 bar = 21,756 psi
        ("Fluid", "temperature", 20, "K", "20 degC"),
    ],
)
def test_a_value_usual_only_in_another_unit_is_an_error_with_the_suggestion(
    tmp_path, sheet, key, value, unit, meant
):
    err = only_error(make_edited(tmp_path, {sheet: {key: (value, unit)}}))
    assert err.key == key and f"did you mean {meant}" in err.message


def test_an_unusual_but_plausible_value_stays_a_warning(tmp_path):
    # 3000 kg is 1.5 x the usual 2000 kg: an unusual ram, not a slip of the unit
    path = make_edited(tmp_path, {"Cylinder": {"moving_mass": (3000, "kg")}})
    assert not issues(path, "error")
    assert any(i.key == "moving_mass" for i in issues(path, "warning"))


def test_blank_friction_is_a_warning_that_0_n_is_not_conservative(tmp_path):
    path = make_edited(tmp_path, {"Friction": {"coulomb_force": None, "static_force": None}})
    (w,) = [i for i in issues(path, "warning") if i.key == "coulomb_force"]
    assert "0 N" in w.message and "not conservative" in w.message


def test_shear_ram_without_pipe_is_a_warning_in_results_json(tmp_path):
    path = make_edited(
        tmp_path, {"Project": {"ram_type": "blind_shear"}, "DrillPipe": {"present": "no"}}
    )
    doc = pipeline.simulate_json(path)
    assert any("Project!B7" in w and "shearing" in w for w in doc["warnings"])


def test_warnings_print_on_the_terminal_for_simulate(tmp_path):
    path = make_edited(
        tmp_path, {"Project": {"ram_type": "blind_shear"}, "DrillPipe": {"present": "no"}}
    )
    out = invoke(["simulate", path])  # in process: tests/cli_inprocess.py
    assert out.returncode == 0, out.stderr
    assert "warning" in out.stderr and "Project" in out.stderr and "B7 ram_type" in out.stderr


# ------------------------------------------------------------------ 12.5 field entries


@pytest.mark.parametrize(
    ("entered", "inches"),
    [("13-5/8", 13.625), ("7-1/16", 7.0625), ("18 3/4", 18.75), ("13 - 5/8", 13.625)],
)
def test_fractional_inches_are_numbers_in_a_length_cell(tmp_path, entered, inches):
    path = make_edited(tmp_path, {"Project": {"bore_size": (entered, "in")}})
    loaded = load_workbook(path)
    assert loaded.ok, loaded.errors
    assert math.isclose(loaded.parameters.project.bore_size, inches * INCH, rel_tol=1e-12)


def test_a_fraction_outside_a_length_cell_is_refused(tmp_path):
    err = only_error(make_edited(tmp_path, {"Supply": {"regulator_pressure": ("1-1/2", "psi")}}))
    assert "fraction" in err.message


@pytest.mark.parametrize("entered", ["blind shear", "Blind-Shear", "BLIND_SHEAR"])
def test_choices_with_spaces_hyphens_or_case_are_the_canonical_choice(tmp_path, entered):
    loaded = load_workbook(make_edited(tmp_path, {"Project": {"ram_type": entered}}))
    assert loaded.ok and loaded.parameters.project.ram_type == "blind_shear"


def test_field_units_lbm_and_gal_us(tmp_path):
    path = make_edited(
        tmp_path,
        {
            "Cylinder": {"moving_mass": (100, "lbm")},
            "Supply": {
                "supply_mode": "accumulator",
                "accumulator_charge_pressure": (3000, "psi"),
                "accumulator_precharge_pressure": (1000, "psi"),
                "bottle_volume": (10, "gal (US)"),
                "bottle_count": 16,
            },
        },
    )
    loaded = load_workbook(path)
    assert loaded.ok, loaded.errors
    assert math.isclose(loaded.parameters.cylinder.moving_mass, 100 * 0.45359237)
    assert math.isclose(loaded.parameters.supply.bottle_volume, 10 * 3.785411784e-3)


def test_a_table_cell_with_its_unit_is_read_and_a_foreign_unit_said(tmp_path):
    def edit(wb):
        ws = wb["Piping"]
        r = piping_row(ws, "close", "Hydraulic hose")
        ws.cell(r, 3).value = "31 m"  # the header's unit: read as is
        ws.cell(r + 1, 3).value = "1 ft"  # another length unit: read, and said

    path = make_edited(tmp_path, fn=edit)
    loaded = load_workbook(path)
    assert loaded.ok, loaded.errors
    lengths = [s.length for s in loaded.parameters.circuit.close.segments]
    assert 31.0 in lengths and any(math.isclose(x, 0.3048) for x in lengths)
    (w,) = [i for i in loaded.warnings if i.key == "length"]
    assert "ft" in w.message


def test_a_table_cell_with_a_unit_of_another_dimension_is_refused(tmp_path):
    def edit(wb):
        wb["Piping"].cell(piping_row(wb["Piping"], "close", "Hydraulic hose"), 4).value = "1 kg"

    err = only_error(make_edited(tmp_path, fn=edit))
    assert "not a length unit" in err.message and "as the unit" not in err.message


@pytest.mark.parametrize("count", ["ten", -1, 0, 1.5, None])
def test_a_bad_bottle_count_gives_one_error(tmp_path, count):
    def edit(wb):
        set_key(wb, "Supply", "supply_mode", "accumulator")
        set_key(wb, "Supply", "accumulator_charge_pressure", 3000, "psi")
        set_key(wb, "Supply", "accumulator_precharge_pressure", 1000, "psi")
        set_key(wb, "Supply", "bottle_volume", 10, "gal")
        set_key(wb, "Supply", "bottle_count", count)

    err = only_error(make_edited(tmp_path, fn=edit))
    assert err.key == "bottle_count"


def test_a_huge_value_has_no_slip_reading_and_no_crash():
    # Found by the hypothesis single-cell test of test_hostile_files: 2.6e301 read in
    # ksi is not finite in SI; the unit-slip search must skip that unit (no plausible
    # reading there) instead of raising, so the cell keeps its ordinary range error.
    from bopreport.workbook import schema as S
    from bopreport.workbook.cells import slip_units

    key = S.FLUID.key("bulk_modulus")
    assert slip_units(key, -2.6073334541355815e301, "Pa") == []
    assert slip_units(key, 2.6073334541355815e301, "Pa") == []
