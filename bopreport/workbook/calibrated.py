"""calibrated.xlsx: a copy of the input workbook with the fitted values in place.

The cells are found as validation finds them (the same sheet, key and column readers),
from the bytes that were validated; the input file is never opened for writing. A
parameter's Value cell takes the fitted value in the unit it was entered in, its Note
says what was fitted, to which runs, and what the value was. A table factor is put
into its table: ``Components.loss_factor`` multiplies each row's K (divides a Cv by its
square root), ``Piping.length_factor`` and ``Piping.roughness_factor`` each run's
length or roughness. ``Study.calibration`` records the fit, so a build of the copy says
which inputs are calibrated. Formulas are replaced by their stored results (openpyxl
cannot recompute them, and a formula without a stored result would not validate).
"""

from __future__ import annotations

import io
import math
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import openpyxl

from bopreport.errors import InputError
from bopreport.units import SI_DISPLAY, from_si
from bopreport.workbook import schema as S
from bopreport.workbook.cells import MAX_NAME, MAX_NOTE, fmt
from bopreport.workbook.reader import read_workbook
from bopreport.workbook.sheets import (
    ParameterValues,
    TableValues,
    match_sheets,
    read_parameter_sheet,
    read_table_sheet,
)

# table factor -> (sheet, column, how the factor changes the entered number)
TABLE_COLUMNS = {
    "Components.loss_factor": ("Components", ("loss_coefficient", "cv")),
    "Piping.length_factor": ("Piping", ("length",)),
    "Piping.roughness_factor": ("Piping", ("roughness",)),
}

Fitted = tuple[str, float, float | None]  # (parameter, value [SI], standard error [SI])


class _Sheets:
    """The validated workbook's sheets, read as validation reads them, and the copy."""

    def __init__(self, data: bytes, name: str):
        with tempfile.TemporaryDirectory() as tmp:
            copy = Path(tmp) / name
            copy.write_bytes(data)
            self.raw = read_workbook(copy)
        self.matched = match_sheets(self.raw, [])
        self.book = openpyxl.load_workbook(io.BytesIO(data), data_only=True)

    def worksheet(self, name: str) -> Any:
        for title in self.book.sheetnames:
            if title.lower() == name.lower():
                return self.book[title]
        return None

    def parameters(self, sheet: str) -> ParameterValues:
        return read_parameter_sheet(S.parameter_sheet(sheet), self.matched[sheet], [])

    def table(self, sheet: str) -> TableValues:
        return read_table_sheet(S.table_sheet(sheet), self.matched[sheet], [])


def _shown(value: float, unit: str, dimension: str) -> str:
    if unit and dimension != "dimensionless":
        return f"{fmt(from_si(value, unit, dimension))} {unit}"
    unit_si = SI_DISPLAY[dimension]
    return fmt(value) + ("" if unit_si in ("", "-") else f" {unit_si}")


def _note(old: str, text: str) -> str:
    joined = f"{text}. {old}" if old and text else (text or old)
    return joined[:MAX_NOTE]


def _set_key(
    book: _Sheets, sheet: str, key: str, value: Any, note: str, se: float | None = None
) -> str:
    """Write a parameter sheet's key (a number [SI] or a text), adding its row if absent;
    returns the value as written ('25.3 kN +/- 0.4', blank for a text)."""
    k = S.parameter_sheet(sheet).key(key)
    ws = book.worksheet(sheet)
    if ws is None:
        ws = book.book.create_sheet(sheet)
        ws.append(list(S.PARAMETER_HEADER))
    read = book.parameters(sheet) if book.matched.get(sheet) is not None else ParameterValues()
    cell = read.cells.get(key)
    entered, unit, written = value, "", ""
    if k.kind == "float":
        unit = read.units.get(key, "") if cell else ("" if k.unit == "-" else k.unit)
        entered = from_si(value, unit, k.dimension) if unit else value
        written = _shown(value, unit, k.dimension)
        if se is not None:
            # a difference, so an offset unit (degC) converts right
            step = from_si(value + se, unit, k.dimension) - entered if unit else se
            written += f" +/- {fmt(step)}"
        else:
            written += " (no standard error)"
        note = f"{note}: {_shown(value, unit, k.dimension)}"
        if se is not None:
            note += f" +/- {fmt(step)} (1 standard error)"
        old = read.values.get(key)
        if old is not None:
            note += f"; was {_shown(old, unit, k.dimension)}"
    if cell is None:
        ws.append([key, entered, unit or None, note])
        return written
    row = ws[cell].row
    ws.cell(row, 2).value = entered
    if k.kind == "float":
        ws.cell(row, 3).value = unit or None
    ws.cell(row, 4).value = _note(str(ws.cell(row, 4).value or ""), note)
    return written


def _scaled(value: Any, column: str, f: float, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(
            f"{where} holds '{value}', not a number; enter a number there so that the "
            "fitted factor can be written into it"
        )
    return float(value) / math.sqrt(f) if column == "cv" else float(value) * f


def _set_factor(book: _Sheets, factor: str, f: float, note: str) -> None:
    """Multiply the factor's column in every row of its table (see the module text)."""
    sheet, columns = TABLE_COLUMNS[factor]
    table = book.table(sheet)
    ws = book.worksheet(sheet)
    note_col = None
    for c in range(1, ws.max_column + 1):
        if str(ws.cell(1, c).value or "").strip().lower() in ("note", "notes"):
            note_col = c
    for row, refs in zip(table.rows, table.cells, strict=True):
        for column in columns:
            if row.get(column) is None:
                continue
            cell = ws[refs[column]]
            cell.value = _scaled(cell.value, column, f, f"{sheet}!{refs[column]}")
            if note_col is not None:
                target = ws.cell(cell.row, note_col)
                target.value = _note(str(target.value or ""), f"{column} x {fmt(f)}: {note}")
            break


def calibrated_workbook(
    data: bytes,
    path: Path,
    fitted: Sequence[Fitted],
    fitted_to: str,
    not_fitted: Sequence[str] = (),
) -> bytes:
    """The bytes of calibrated.xlsx from the input's validated ``data``.

    ``not_fitted``: Calibration rows the runs did not inform, left as entered. The fit is
    recorded on the Study sheet for the build's page 1: ``calibration`` (to which runs,
    when), ``calibration_fit`` (each fitted value +/- its standard error, in the unit it
    was entered in) and ``calibration_not_fitted``.
    """
    book = _Sheets(data, Path(path).name)
    record = []
    for parameter, value, se in fitted:
        if parameter in TABLE_COLUMNS:
            error = "" if se is None else f" +/- {fmt(se)} (1 standard error)"
            _set_factor(book, parameter, value, f"{parameter} {fmt(value)}{error}, {fitted_to}")
            shown = f"x {fmt(value)}" + (f" +/- {fmt(se)}" if se is not None else "")
            record.append(f"{parameter} {shown}")
        else:
            sheet, key = parameter.split(".")
            record.append(f"{parameter} = {_set_key(book, sheet, key, value, fitted_to, se)}")
    _set_key(book, S.STUDY.name, "calibration", fitted_to[:MAX_NAME], "")
    _set_key(book, S.STUDY.name, "calibration_fit", "; ".join(record)[:MAX_NOTE], "")
    _set_key(book, S.STUDY.name, "calibration_not_fitted", " ".join(not_fitted)[:MAX_NOTE], "")
    out = io.BytesIO()
    book.book.save(out)
    return out.getvalue()
