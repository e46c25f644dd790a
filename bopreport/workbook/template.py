"""Write workbooks from the schema: the blank template, and filled examples.

The blank template has every key with its unit and a note (description, default, valid
range: the template's help), a Source column for the user's provenance (what the report
prints), drop-down lists for choices and units (on table sheets the header's unit too),
styled and protected header, key and help cells (values, units and sources stay
editable; rows can be added to table sheets), and an About sheet that explains the format.
"""

from __future__ import annotations

import os
import secrets
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from openpyxl import Workbook
from openpyxl.comments import Comment
from openpyxl.styles import Alignment, Font, PatternFill, Protection
from openpyxl.utils import get_column_letter, quote_sheetname
from openpyxl.worksheet.datavalidation import DataValidation
from openpyxl.worksheet.worksheet import Worksheet

from bopreport import __version__
from bopreport.units import COMMON_UNITS
from bopreport.workbook import schema as S

HEADER_FILL = PatternFill("solid", fgColor="1F3864")
HEADER_FONT = Font(bold=True, color="FFFFFF")
KEY_FILL = PatternFill("solid", fgColor="D9E1F2")
HELP_FONT = Font(italic=True, color="595959")
TABLE_ROWS_EDITABLE = 200
FREE_TEXT = ("note", "source")  # the free-text columns of every table sheet


@dataclass(frozen=True)
class Entry:
    """A filled parameter: value in the unit given (not SI), and its source (the
    provenance the report prints, written to the Source column)."""

    value: object
    unit: str | None = None
    source: str = ""


def _note(item: S.Key | S.Column) -> str:
    parts = [item.description]
    # the default and range in the row's own unit (the unit the template offers)
    default = S.describe_default(item, item.unit)
    parts.append("Required." if default == "required" else f"Default: {default}.")
    rng = S.describe_range(item, item.unit)
    if rng:
        parts.append(f"Valid: {rng}.")
    if isinstance(item, S.Key) and item.required_when:
        parts.append(f"Required when {item.required_when.text}.")
    if item.choices and item.kind in ("choice", "bool"):
        parts.append("Choices: " + ", ".join(item.choices) + ".")
    return " ".join(parts)


def _style_header(ws: Worksheet, ncols: int) -> None:
    for c in range(1, ncols + 1):
        cell = ws.cell(1, c)
        cell.fill, cell.font = HEADER_FILL, HEADER_FONT
        cell.alignment = Alignment(vertical="center")
        cell.protection = Protection(locked=True)
    ws.freeze_panes = "A2"


def _protect(ws: Worksheet, allow_rows: bool) -> None:
    # No password: protection guards against accidental edits of keys and headers,
    # it is not a security boundary.
    ws.protection.sheet = True
    ws.protection.formatColumns = False
    ws.protection.formatCells = False
    ws.protection.autoFilter = False
    if allow_rows:
        ws.protection.insertRows = False
        ws.protection.deleteRows = False


def _units_list_sheet(wb: Workbook) -> dict[str, str]:
    """A hidden sheet holding unit lists; returns dimension -> range formula."""
    ws = wb.create_sheet("_units")
    ranges = {}
    for col, (dim, units) in enumerate(COMMON_UNITS.items(), start=1):
        ws.cell(1, col, dim)
        for r, u in enumerate(units, start=2):
            ws.cell(r, col, u)
        letter = get_column_letter(col)
        ranges[dim] = f"{quote_sheetname('_units')}!${letter}$2:${letter}${len(units) + 1}"
    ws.sheet_state = "hidden"
    return ranges


def _about(wb: Workbook, title: str) -> None:
    ws = wb.create_sheet("About", 0)
    lines = [
        (title, True),
        (
            f"Written by bopreport {__version__}. One workbook per BOP function (a ram "
            "preventer and its control circuit).",
            False,
        ),
        ("", False),
        ("How to fill it", True),
        (
            "Parameter sheets (Project, Fluid, Supply, Cylinder, Friction, Well, DrillPipe, "
            "Solver): one parameter per row, columns Parameter | Value | Unit | Note | Source. "
            "Enter the number in Value and its unit in Unit; any unit of the right dimension "
            "works (psi, bar, MPa; in, mm, m; cSt, mm^2/s; gal, L; degC, K; ppg; ppf ...). "
            "Leave a Value blank to take its documented default; the report lists every "
            "default used. Note is the template's help (description, default, valid range).",
            False,
        ),
        (
            "Table sheets (Piping, Components, Limits, Functions, Uncertainty and the others "
            "below): one row per "
            "item below a header row whose units sit in brackets, e.g. 'length [m]'; pick "
            "another unit from the header cell's drop-down (every row of the column is in "
            "it). Hover over a header for its help. Add rows as needed; the note and source "
            "columns are free text.",
            False,
        ),
        (
            "Piping lines: supply = regulator to SPM close valve; close = SPM valve to close "
            "chamber; open = open chamber to SPM open valve; vent = SPM valve to the vent. "
            "close and open need at least one row; supply and vent may be empty.",
            False,
        ),
        (
            "Components: a loss coefficient K (referred to the component's inner_diameter) or "
            "a Cv in US gpm/psi^0.5. Mark the SPM valve with role spm_valve: its loss ramps "
            "down while it opens.",
            False,
        ),
        (
            "Limits (optional): extra or overriding response-time limits. A row with the same "
            "standard, edition, stack type, preventer and quantity replaces the shipped one.",
            False,
        ),
        (
            "Uncertainty (optional): one row per uncertain input, Sheet.key (e.g. "
            "Friction.coulomb_force) or a factor (Components.loss_factor, Piping.length_factor, "
            "Piping.roughness_factor), with its distribution, low and high in the row's unit "
            "and the source of the range; build then also runs a sensitivity and "
            "Latin-hypercube study. Study (optional): samples, seed, confidence, verdict_on.",
            False,
        ),
        (
            "The stack (optional): Banks (accumulator banks and regulated sources, surface "
            "or subsea; a subsea precharge as set on deck), Regulators (each on a bank, with "
            "a Cv where the data sheet gives one) and Sequences (eds, autoshear, "
            "close_open_close ...: one step a row, starting at a time, after or with another "
            "step). With any of them every Functions row names its supply (a regulator or a "
            "bank) and the operator data its kind needs (a ram: piston and rod diameter and "
            "stroke; an annular: closing pressure and close and open volumes; a valve or "
            "connector: close volume and closing pressure), or a one-function workbook in "
            "this folder or below. Sequences whose steps run one after another on rams "
            "with their own workbook are simulated; the rest of the stack simulation is "
            "not built yet, and the report says so.",
            False,
        ),
        (
            "Use the Source column (on table sheets the source column) to say where each "
            "value comes from (data sheet, drawing, test, assumption): the report prints it "
            "beside the value. It never prints the Note column's help.",
            False,
        ),
        ("", False),
        ("Commands", True),
        ("bopreport validate FILE   lists every problem with its cell", False),
        ("bopreport simulate FILE   runs both scenarios and prints the closing times", False),
        (
            "bopreport build FILE      writes output/<name>/report.pdf, results.json, CSVs and "
            "plots",
            False,
        ),
        ("", False),
        (
            "Cells: header, key and help cells are protected (no password) against accidental "
            "edits; values, units, sources and table header units are free. The hidden sheet "
            "_units holds the unit drop-down lists.",
            False,
        ),
    ]
    for r, (text, bold) in enumerate(lines, start=1):
        cell = ws.cell(r, 1, text)
        cell.font = Font(bold=bold, size=14 if r == 1 else 11)
        cell.alignment = Alignment(wrap_text=True, vertical="top")
    ws.column_dimensions["A"].width = 110


def _unit_list(formula: str, error: bool = False) -> DataValidation:
    """A unit drop-down; other units of the right dimension are read too, so the box
    warns (it does not stop) on a unit not in the list."""
    return DataValidation(
        type="list",
        formula1=formula,
        allow_blank=True,
        showErrorMessage=error,
        errorStyle="warning",
        errorTitle="bopreport",
        error="Not in the list: any unit of the column's dimension is read; check the spelling.",
    )


def _parameter_sheet(
    wb: Workbook, spec: S.ParameterSheet, filled: Mapping[str, Entry], unit_ranges: dict[str, str]
) -> None:
    """One parameter sheet: every key with its unit, help and source, drop-downs, locked
    keys and help."""
    ws = wb.create_sheet(spec.name)
    for c, text in enumerate(S.PARAMETER_HEADER, start=1):
        ws.cell(1, c, text)
    _style_header(ws, len(S.PARAMETER_HEADER))
    for r, key in enumerate(spec.keys, start=2):
        kc = ws.cell(r, 1, key.name)
        kc.fill, kc.protection = KEY_FILL, Protection(locked=True)
        entry = filled.get(key.name)
        vc = ws.cell(r, 2, None if entry is None else entry.value)
        unit = entry.unit if entry is not None and entry.unit else key.unit
        uc = ws.cell(r, 3, unit if key.kind == "float" else "-")
        nc = ws.cell(r, S.NOTE_COLUMN, _note(key))
        nc.font, nc.protection = HELP_FONT, Protection(locked=True)
        nc.alignment = Alignment(wrap_text=True, vertical="top")
        sc = ws.cell(
            r, S.SOURCE_COLUMN, entry.source if entry is not None and entry.source else None
        )
        sc.alignment = Alignment(wrap_text=True, vertical="top")
        for cell in (vc, uc, sc):
            cell.protection = Protection(locked=False)
        if key.kind in ("choice", "bool"):
            dv = DataValidation(
                type="list",
                formula1='"' + ",".join(key.choices) + '"',
                allow_blank=True,
                showErrorMessage=True,
                errorTitle="bopreport",
                error="Pick one of the list.",
            )
            ws.add_data_validation(dv)
            dv.add(vc)
        if key.kind == "float" and key.dimension != "dimensionless":
            dv = _unit_list(unit_ranges[key.dimension])
            ws.add_data_validation(dv)
            dv.add(uc)
    ws.column_dimensions["A"].width = 34
    ws.column_dimensions["B"].width = 18
    ws.column_dimensions["C"].width = 10
    ws.column_dimensions["D"].width = 70
    ws.column_dimensions["E"].width = 60
    _protect(ws, allow_rows=False)


# (sheet, column) -> the sheet whose first column lists the names the column may hold
NAME_LISTS = {("Regulators", "bank"): "Banks", ("Sequences", "function"): "Functions"}


def _header(col: S.Column, unit: str | None = None) -> str:
    if col.kind != "float" or col.dimension == "dimensionless":
        return col.name
    return f"{col.name} [{unit or col.unit}]"


def _free_columns(spec: S.TableSheet) -> tuple[str, ...]:
    """The note and source columns a table sheet gains (a schema column is not doubled)."""
    names = {c.name for c in spec.columns}
    return tuple(n for n in FREE_TEXT if n not in names)


def _header_lists(wb: Workbook) -> dict[tuple[str, str], str]:
    """(sheet, column) -> range formula of the header choices 'name [unit]' of every
    dimensioned float column, held on the hidden _units sheet after the unit lists."""
    ws = wb["_units"]
    col = ws.max_column + 1
    ranges = {}
    for spec in S.TABLE_SHEETS:
        for c in spec.columns:
            if c.kind != "float" or c.dimension == "dimensionless":
                continue
            units = COMMON_UNITS[c.dimension]
            ws.cell(1, col, f"{spec.name}.{c.name}")
            for r, u in enumerate(units, start=2):
                ws.cell(r, col, _header(c, u))
            letter = get_column_letter(col)
            ranges[(spec.name, c.name)] = (
                f"{quote_sheetname('_units')}!${letter}$2:${letter}${len(units) + 1}"
            )
            col += 1
    return ranges


def _table_sheet(
    wb: Workbook,
    spec: S.TableSheet,
    rows: Sequence[Sequence[object]] | None,
    free: Mapping[str, Sequence[str]],
    header_lists: Mapping[tuple[str, str], str],
) -> None:
    """One table sheet: the header with units in brackets (a drop-down of the units on
    each dimensioned column, the help as a comment), the rows, the note and source
    columns, drop-downs."""
    ws = wb.create_sheet(spec.name)
    extra = _free_columns(spec)
    headers = [_header(c) for c in spec.columns] + list(extra)
    for c, text in enumerate(headers, start=1):
        ws.cell(1, c, text)
        ws.column_dimensions[get_column_letter(c)].width = max(14, len(text) + 4)
    _style_header(ws, len(headers))
    for c, col in enumerate(spec.columns, start=1):
        ws.cell(1, c).comment = Comment(_note(col), "bopreport", width=300, height=160)
    for r, row in enumerate(rows or [], start=2):
        for c, value in enumerate(row, start=1):
            ws.cell(r, c, value)
        for i, name in enumerate(extra):
            texts = free.get(name)
            if texts is not None:
                ws.cell(r, len(spec.columns) + 1 + i, texts[r - 2] or None)
    for r in range(2, TABLE_ROWS_EDITABLE + 2):
        for c in range(1, len(headers) + 1):
            ws.cell(r, c).protection = Protection(locked=False)
    for c, col in enumerate(spec.columns, start=1):
        letter = get_column_letter(c)
        if col.kind == "choice":
            dv = DataValidation(
                type="list", formula1='"' + ",".join(col.choices) + '"', allow_blank=True
            )
            ws.add_data_validation(dv)
            dv.add(f"{letter}2:{letter}{TABLE_ROWS_EDITABLE + 1}")
        if (spec.name, col.name) in NAME_LISTS:
            # a drop-down of the names entered on the sheet the column refers to; any
            # text is still accepted (the validation rules check the name)
            rows = f"$A$2:$A${TABLE_ROWS_EDITABLE + 1}"
            dv = DataValidation(
                type="list",
                formula1=f"{quote_sheetname(NAME_LISTS[(spec.name, col.name)])}!{rows}",
                allow_blank=True,
                showErrorMessage=False,
            )
            ws.add_data_validation(dv)
            dv.add(f"{letter}2:{letter}{TABLE_ROWS_EDITABLE + 1}")
        if (spec.name, col.name) in header_lists:
            # the header's unit is the user's to choose: unlocked, from the list
            ws.cell(1, c).protection = Protection(locked=False)
            dv = _unit_list(header_lists[(spec.name, col.name)], error=True)
            ws.add_data_validation(dv)
            dv.add(ws.cell(1, c))
    for i, _name in enumerate(extra):
        ws.column_dimensions[get_column_letter(len(spec.columns) + 1 + i)].width = 50
    _protect(ws, allow_rows=True)


def build_workbook(
    values: Mapping[str, Mapping[str, Entry]] | None = None,
    tables: Mapping[str, Sequence[Sequence[object]]] | None = None,
    table_notes: Mapping[str, Sequence[str]] | None = None,
    title: str = "bopreport input workbook",
    include_optional_tables: bool = True,
    table_sources: Mapping[str, Sequence[str]] | None = None,
) -> Workbook:
    """A workbook with every sheet of the schema, optionally filled.

    ``values[sheet][key]`` fills a parameter row (value, unit, source); ``tables[sheet]``
    holds data rows in the column order of the schema, in the header units; optional
    ``table_sources[sheet]`` and ``table_notes[sheet]`` fill the source and note columns,
    one text per row (a sheet whose schema has a source column takes it in its rows).
    """
    values = values or {}
    tables = tables or {}
    table_notes = table_notes or {}
    table_sources = table_sources or {}
    wb = Workbook()
    wb.remove(wb.active)
    unit_ranges = _units_list_sheet(wb)
    header_lists = _header_lists(wb)
    for spec in S.PARAMETER_SHEETS:
        _parameter_sheet(wb, spec, values.get(spec.name, {}), unit_ranges)
    for spec in S.TABLE_SHEETS:
        rows = tables.get(spec.name)
        if rows is None and not include_optional_tables and not spec.required:
            continue
        if spec.name in table_sources and "source" not in _free_columns(spec):
            raise ValueError(f"{spec.name} has a source column of its own: give it in the rows")
        free = {
            name: texts
            for name, texts in (
                ("note", table_notes.get(spec.name)),
                ("source", table_sources.get(spec.name)),
            )
            if texts is not None
        }
        _table_sheet(wb, spec, rows, free, header_lists)
    _about(wb, title)
    units = wb["_units"]
    wb.move_sheet(units, offset=len(wb.sheetnames) - 1 - wb.sheetnames.index("_units"))
    wb.active = 0
    return wb


def save_atomic(wb: Workbook, path: str | Path) -> Path:
    """Save to a temporary file beside ``path``, then rename: the file appears whole.

    The temporary file is created with mode 0666 less the umask, as any program's new
    file is (tempfile.mkstemp would make it 0600, a file others cannot read).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    while True:
        tmp = path.parent / f".{path.name}.{secrets.token_hex(6)}.tmp"
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
            break
        except FileExistsError:
            continue
    try:
        with os.fdopen(fd, "wb") as fh:
            wb.save(fh)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def write_template(path: str | Path) -> Path:
    """Write the blank template workbook."""
    return save_atomic(build_workbook(title="bopreport input workbook (blank template)"), path)
