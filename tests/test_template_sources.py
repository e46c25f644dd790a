"""A template that records sources (issue 12 item 6): the Source column apart from the
help, note and source columns on every table sheet, header units from a drop-down, the
OEM figures checked against the geometry, the file mode; and the Cameron EB 702 D shear
method's constants (issue 13) as validation sees them.

Expected values are by hand from the thesis workbook's geometry (piston 0.30 m, rod
0.05 m, stroke 0.5 m, one operator) or invariants of the format.
"""

from __future__ import annotations

import math
import os
import stat

import openpyxl
import pytest

from bopreport.constants import US_GAL
from bopreport.inputs import EchoRow
from bopreport.report.echo import _input_row
from bopreport.units import COMMON_UNITS
from bopreport.workbook import schema as S
from bopreport.workbook.sheets import _header_unit, looks_like_help
from bopreport.workbook.template import FREE_TEXT, _note, write_template
from bopreport.workbook.validate import load_workbook
from tests.test_workbook import row_of


def _echo(path, sheet: str, key: str) -> EchoRow:
    loaded = load_workbook(path)
    es = next(s for s in loaded.echo if s.name == sheet)
    return next(r for r in es.rows if r.key == key)


# ---------------------------------------------------------------- Source beside Note


def test_blank_template_has_source_beside_locked_help(tmp_path):
    wb = openpyxl.load_workbook(write_template(tmp_path / "t.xlsx"))
    for spec in S.PARAMETER_SHEETS:
        ws = wb[spec.name]
        assert [ws.cell(1, c).value for c in range(1, 6)] == list(S.PARAMETER_HEADER)
        for k in spec.keys:
            r = row_of(spec.name, k.name)
            help_cell, source_cell = ws.cell(r, S.NOTE_COLUMN), ws.cell(r, S.SOURCE_COLUMN)
            assert help_cell.value == _note(k) and help_cell.protection.locked
            assert looks_like_help(k, help_cell.value)
            # the help never reads "Default: ." (an empty default shown as nothing)
            assert "Default: ." not in help_cell.value
            assert source_cell.value is None and not source_cell.protection.locked


def test_help_is_never_a_source(tmp_path):
    """An unedited template: every echo row has its help as note and no source."""
    loaded = load_workbook(write_template(tmp_path / "t.xlsx"))
    rows = [r for s in loaded.echo for r in s.rows]
    assert rows and all(r.source == "" for r in rows)
    assert all(r.note for r in rows)


def test_source_column_is_what_the_report_prints(tmp_path, thesis_xlsx):
    row = _echo(thesis_xlsx, "Fluid", "kinematic_viscosity")
    assert row.source == "Thesis table 4-3: OB200, 17.7 cSt at 20 degC."
    assert row.note.startswith(S.FLUID.key("kinematic_viscosity").description)
    shown = _input_row(row)
    assert shown.source == row.source and not hasattr(shown, "note")


def _old_format(src, out, help_row: tuple[str, str] | None = None):
    """The thesis workbook in the four-column format: its sources in Note, no Source."""
    wb = openpyxl.load_workbook(src)
    for spec in S.PARAMETER_SHEETS:
        if spec.name not in wb.sheetnames:
            continue
        ws = wb[spec.name]
        for r in range(1, ws.max_row + 1):
            ws.cell(r, S.NOTE_COLUMN).value = ws.cell(r, S.SOURCE_COLUMN).value
            ws.cell(r, S.SOURCE_COLUMN).value = None
        ws.cell(1, S.NOTE_COLUMN).value = "Note"
    if help_row is not None:
        sheet, key = help_row
        wb[sheet].cell(row_of(sheet, key), S.NOTE_COLUMN).value = _note(
            S.parameter_sheet(sheet).key(key)
        )
    wb.save(out)
    return out


def test_old_workbook_without_source_column_still_reads(tmp_path, thesis_xlsx):
    old = _old_format(thesis_xlsx, tmp_path / "old.xlsx", ("Fluid", "bulk_modulus"))
    loaded = load_workbook(old)
    assert loaded.ok and not loaded.errors
    assert loaded.parameters == load_workbook(thesis_xlsx).parameters
    # the Note held the source in that format, and is echoed as one ...
    assert _echo(old, "Fluid", "kinematic_viscosity").source == (
        "Thesis table 4-3: OB200, 17.7 cSt at 20 degC."
    )
    # ... unless it is the template's unedited help
    assert _echo(old, "Fluid", "bulk_modulus").source == ""


# ------------------------------------------------------------------------ table sheets


def test_every_table_sheet_has_note_and_source_columns(tmp_path):
    wb = openpyxl.load_workbook(write_template(tmp_path / "t.xlsx"))
    for spec in S.TABLE_SHEETS:
        ws = wb[spec.name]
        headers = [ws.cell(1, c).value for c in range(1, ws.max_column + 1)]
        for name in FREE_TEXT:
            assert headers.count(name) == 1, (spec.name, name, headers)
        # each data column's header carries its help as a comment
        for c, col in enumerate(spec.columns, start=1):
            assert ws.cell(1, c).comment.text == _note(col)


def _list_values(wb, formula: str) -> list[str]:
    sheet, rng = formula.split("!")
    ws = wb[sheet.strip("'")]
    return [c.value for row in ws[rng.replace("$", "")] for c in row]


def test_header_units_come_from_a_drop_down_the_reader_accepts(tmp_path):
    """Every dimensioned float column's header is unlocked with a list of 'name [unit]'
    over the column's dimension's units, and the reader takes each of them."""
    wb = openpyxl.load_workbook(write_template(tmp_path / "t.xlsx"))
    for spec in S.TABLE_SHEETS:
        ws = wb[spec.name]
        lists = {
            str(r): dv.formula1
            for dv in ws.data_validations.dataValidation
            for r in dv.sqref.ranges
        }
        for c, col in enumerate(spec.columns, start=1):
            cell = ws.cell(1, c)
            if col.kind != "float" or col.dimension == "dimensionless":
                assert cell.protection.locked
                continue
            assert not cell.protection.locked
            choices = _list_values(wb, lists[cell.coordinate])
            assert choices == [f"{col.name} [{u}]" for u in COMMON_UNITS[col.dimension]]
            for choice in choices:
                unit = choice.split("[")[1].rstrip("]")
                assert _header_unit(col, choice, unit) is None, choice


def test_table_echo_keeps_a_filled_source_and_drops_blank_free_columns(thesis_xlsx):
    es = next(s for s in load_workbook(thesis_xlsx).echo if s.name == "Piping")
    assert "source" in es.table.header and "note" not in es.table.header
    assert any("Thesis table 4-1" in row[es.table.header.index("source")] for row in es.table.rows)


# --------------------------------------------------------------------------- file mode


@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
def test_template_file_mode_follows_the_umask(tmp_path, umask):
    old = os.umask(umask)
    try:
        path = write_template(tmp_path / f"t{umask:o}.xlsx")
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask


# --------------------------------------------------------------- OEM figures vs geometry
# Thesis geometry by hand: closing ratio (0.30 / 0.05)^2 = 36; close volume
# pi/4 0.30^2 0.5 = 0.0353429 m^3 = 9.3366 gal; open pi/4 (0.30^2 - 0.05^2) 0.5 =
# 0.0343612 m^3 = 9.0773 gal.

GEOMETRY = {
    "closing_ratio": 36.0,
    "close_volume": math.pi / 4 * 0.09 * 0.5 / US_GAL,
    "open_volume": math.pi / 4 * (0.09 - 0.0025) * 0.5 / US_GAL,
}


def _oem_warnings(path) -> list[str]:
    keys = set(GEOMETRY)
    return [
        str(i)
        for i in load_workbook(path).issues
        if i.sheet == "Cylinder" and i.key in keys and "(OEM)" in i.message
    ]


def test_oem_figures_that_match_the_geometry_are_quiet(edited):
    within = {
        "closing_ratio": 36.0 * 1.04,
        "close_volume": (9.34, "gal"),
        "open_volume": (9.08, "gal"),
    }
    assert _oem_warnings(edited({"Cylinder": within})) == []


def test_oem_figures_beyond_five_percent_warn_with_both_cells(edited):
    path = edited({"Cylinder": {"closing_ratio": 30.0, "close_volume": (10.0, "gal")}})
    warnings = _oem_warnings(path)
    assert len(warnings) == 2
    ratio = next(w for w in warnings if "closing_ratio" in w)
    # 30 / 36 - 1 = -16.7 %
    assert ratio.startswith(f"Cylinder!B{row_of('Cylinder', 'closing_ratio')}: closing_ratio 30")
    assert "-16.7%" in ratio and "36 (close area / rod area" in ratio
    assert f"Cylinder!B{row_of('Cylinder', 'piston_diameter')}" in ratio
    assert f"Cylinder!B{row_of('Cylinder', 'rod_diameter')}" in ratio
    volume = next(w for w in warnings if "close_volume" in w)
    # 10 / 9.3366 - 1 = +7.1 %, the geometry's figure in the OEM figure's unit
    assert "+7.1%" in volume and "9.33661 gal" in volume
    assert f"Cylinder!B{row_of('Cylinder', 'stroke')}" in volume
    assert load_workbook(path).ok  # a warning: the model uses the geometry


# ------------------------------------------------------------- Cameron EB 702 D (issue 13)

EB702D = {"shear_method": "cameron_eb702d", "grade": "S-135"}


def _drill_pipe_errors(path) -> list[str]:
    return [str(i) for i in load_workbook(path).errors]


def test_eb702d_with_a_table_row_is_valid(edited):
    path = edited({"DrillPipe": {**EB702D, "oem_ram_type": "SBR"}})
    assert _drill_pipe_errors(path) == []
    pipe = load_workbook(path).parameters.drill_pipe
    assert pipe.shear_method == "cameron_eb702d" and pipe.oem_ram_type == "SBR"


def test_eb702d_refuses_an_ambiguous_or_missing_c3(edited):
    errs = _drill_pipe_errors(edited({"DrillPipe": {**EB702D, "oem_ram_type": "ISR"}}))
    cell = f"DrillPipe!B{row_of('DrillPipe', 'oem_ram_type')}"
    assert len(errs) == 1 and errs[0].startswith(cell)
    assert "differs between revisions" in errs[0] and "does not guess" in errs[0]
    errs = _drill_pipe_errors(edited({"DrillPipe": {**EB702D}}))
    assert len(errs) == 1 and "no C3 for ram type (blank) and grade S-135" in errs[0]


def test_eb702d_entered_c3_needs_its_revision(edited):
    given = {**EB702D, "oem_ram_type": "SBR", "oem_c3": 0.19}
    errs = _drill_pipe_errors(edited({"DrillPipe": given}))
    cell = f"DrillPipe!B{row_of('DrillPipe', 'shear_bulletin_revision')}"
    assert len(errs) == 1 and errs[0].startswith(f"{cell}: shear_bulletin_revision is required")
    ok = edited({"DrillPipe": {**given, "shear_bulletin_revision": "EB 702 D rev B"}})
    assert _drill_pipe_errors(ok) == []
