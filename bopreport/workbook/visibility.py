"""What a reviewer of the workbook does not see: a formula whose stored result is used,
and hidden rows and columns whose values are read. Hidden sheets and
external links are reported by sheets.match_sheets and validate.validate_raw."""

from __future__ import annotations

from typing import Any

from bopreport.errors import Issue
from bopreport.workbook.cells import short, text
from bopreport.workbook.reader import RawSheet, cell_ref


def formula_issue(raw: RawSheet, rc: tuple[int, int], label: str, value: Any) -> Issue | None:
    """A formula cell whose stored result would be used: a warning naming the formula and
    the value; an error when the file says its stored results were never computed."""
    formula = raw.formulas.get(rc)
    if formula is None:
        return None
    cell = cell_ref(*rc)
    shown = short(f"{label} is the formula {formula}", 200)
    if not raw.values_computed:
        return Issue(
            "error",
            f"{shown}, and the file says its stored results were never computed (it was "
            "written by a program that does not calculate, such as XlsxWriter or openpyxl), "
            f"so the stored {text(value)!r} cannot be trusted; open and save the file in a "
            "spreadsheet program, or enter the value itself",
            raw.name,
            cell,
            label,
        )
    return Issue(
        "warning",
        f"{shown}: the result stored when the file was last saved, {text(value)!r}, is "
        "used (bopreport does not recalculate; a value that depends on another file or "
        "on a changed cell may be stale)",
        raw.name,
        cell,
        label,
    )


def hidden_issues(raw: RawSheet, used_columns: set[int]) -> list[Issue]:
    """Hidden rows and columns that hold values that are read: a reviewer cannot see them."""
    out = []
    for r in sorted(raw.hidden_rows):
        if any(raw.get(r, c) is not None for c in used_columns):
            out.append(
                Issue(
                    "warning",
                    f"row {r} is hidden, and its values are read; unhide it so that a "
                    "reviewer of the workbook sees what is used",
                    raw.name,
                    f"A{r}",
                )
            )
    for c in sorted(raw.hidden_columns & used_columns):
        if any(col == c for _r, col in raw.values):
            letter = cell_ref(1, c)[:-1]
            out.append(
                Issue(
                    "warning",
                    f"column {letter} is hidden, and its values are read; unhide it",
                    raw.name,
                    f"{letter}1",
                )
            )
    return out
