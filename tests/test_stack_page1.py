"""Page 1 of a stack report (report.stack.stack_page): the verdict and one table, a line
per Functions-sheet row and one per sequence, in the workbook's units; a one-function
workbook keeps its own page (no stack table), also with a Functions sheet of several rows
(the surface example's bank, for its sizing).

Expected values are derived here, not copied: the counts from the workbook's Functions
and Sequences sheets read with openpyxl, the times and volumes from results.json's
functions[] and sequences[] rounded to three figures, the volume unit from the
Functions sheet's header, the results from the checks' ``pass`` fields."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from types import SimpleNamespace

import openpyxl
import pytest

from tests.conftest import ROOT

SHEETS = ROOT / "input_sheets"
STACK = SHEETS / "subsea_stack_15k.xlsx"
SURFACE = SHEETS / "surface_13_5_8_10k.xlsx"  # four Functions rows, no Banks/Sequences
# the US gallon is 231 cubic inches, the inch 0.0254 m
US_GAL = 231 * 0.0254**3  # [m^3]
UNIT_M3 = {"gal": US_GAL, "L": 1.0e-3}
BLANK = b'<svg xmlns="http://www.w3.org/2000/svg" width="400" height="300"/>'
DASH = "\u2014"


def _sheet_rows(path: Path, sheet: str) -> tuple[list[str], list[tuple]]:
    """(header, the rows that name something in column A) of a sheet."""
    ws = openpyxl.load_workbook(path, read_only=True)[sheet]
    rows = list(ws.iter_rows(values_only=True))
    header = [str(h or "") for h in rows[0]]
    return header, [r for r in rows[1:] if r and r[0] not in (None, "")]


def _three_figures(cell: str, value: float) -> None:
    """``cell`` is ``value`` to three significant figures (half a unit of the third)."""
    step = 10.0 ** (math.floor(math.log10(abs(value))) - 2)
    assert abs(float(cell) - value) <= 0.5 * step * (1 + 1e-9), (cell, value)
    assert len(cell.replace(".", "").lstrip("0")) == 3, cell  # three figures shown


@pytest.fixture(scope="module")
def stack() -> SimpleNamespace:
    from bopreport import pipeline
    from bopreport.report.context import build_context
    from bopreport.results_json import results_json

    build = pipeline.build(STACK)
    doc = json.loads(json.dumps(results_json(build)))
    return SimpleNamespace(build=build, doc=doc, context=build_context(build))


@pytest.mark.slow
def test_one_line_per_function_and_per_sequence_of_the_workbook(stack) -> None:
    _, functions = _sheet_rows(STACK, "Functions")
    header, steps = _sheet_rows(STACK, "Sequences")
    names = list(dict.fromkeys(r[header.index("sequence")] for r in steps))
    page = stack.context.stack
    assert page is not None
    assert len(page.functions) == len(functions) > 1
    assert len(page.sequences) == len(names) > 1
    # in the sheets' order, the simulated function marked
    shown = [f.name.removesuffix(" (simulated)") for f in page.functions]
    assert shown == [str(r[0]) for r in functions]
    assert [s.name for s in page.sequences] == names
    # each sequence's steps counted from the sheet
    for line in page.sequences:
        assert int(line.steps) == sum(r[header.index("sequence")] == line.name for r in steps)


@pytest.mark.slow
def test_the_times_are_results_json_functions_in_seconds(stack) -> None:
    page = stack.context.stack
    assert [h for h in page.function_header[2:5]] == ["Close [s]", "Seal [s]", "Open [s]"]
    rows = {r["id"]: r for r in stack.doc["functions"]}
    timed = 0
    for line in page.functions:
        row = rows[line.name.removesuffix(" (simulated)")]
        for cell, key in (
            (line.close, "closing_time_s"),
            (line.seal, "seal_time_s"),
            (line.open, "opening_time_s"),
        ):
            if row[key] is None:
                assert cell == DASH
            else:
                _three_figures(cell, row[key])
                timed += 1
    assert timed >= 4  # the simulated function and the ones its sequences ran


@pytest.mark.slow
def test_the_volumes_are_in_the_unit_the_functions_sheet_was_filled_in(stack) -> None:
    header, _ = _sheet_rows(STACK, "Functions")
    (unit,) = re.findall(r"close_volume \[(\w+)\]", " ".join(header))
    page = stack.context.stack
    assert page.function_header[5:7] == (f"Close volume [{unit}]", f"Open volume [{unit}]")
    rows = {r["id"]: r for r in stack.doc["functions"]}
    for line in page.functions:
        row = rows[line.name.removesuffix(" (simulated)")]
        for cell, key in (
            (line.close_volume, "close_volume_m3"),
            (line.open_volume, "open_volume_m3"),
        ):
            if row[key] is None:
                assert cell == DASH
            else:
                _three_figures(cell, row[key] / UNIT_M3[unit])


@pytest.mark.slow
def test_each_result_is_read_from_the_checks(stack) -> None:
    """FAIL where a check fails, PASS where one passes and none fails, else not checked;
    the simulated function's checks are its scenarios' (results.json checks[])."""
    rows = {r["id"]: r for r in stack.doc["functions"]}
    scenario = [c["pass"] for c in stack.doc["checks"]]
    for line in stack.context.stack.functions:
        row = rows[line.name.removesuffix(" (simulated)")]
        passed = [c["pass"] for c in row["checks"]] + (scenario if row["simulated"] else [])
        expected = "FAIL" if False in passed else "PASS" if True in passed else "not checked"
        assert line.result == expected, line
        if row["checks"] or (row["simulated"] and scenario):
            assert line.limit != DASH
        else:
            assert line.limit == DASH


@pytest.mark.slow
def test_a_sequence_that_ran_to_its_end_is_not_called_a_pass(stack) -> None:
    seqs = {s["id"]: s for s in stack.doc["sequences"]}
    outcomes = set()
    for line in stack.context.stack.sequences:
        seq = seqs[line.name]
        outcomes.add(seq["outcome"])
        if seq["total_time_s"] is None:
            assert line.total == DASH
        else:
            _three_figures(line.total, seq["total_time_s"])
        if seq["outcome"] == "PASS":
            assert "PASS" not in line.result and "no limit names this sequence" in line.result
            assert line.result_class == ""
        elif seq["outcome"] == "NOT RUN":
            assert line.result.startswith("NOT RUN") and seq["message"] in line.result
        else:
            assert line.result.startswith(f"FAIL at step {seq['first_failed_step']}")
    assert {"PASS", "NOT RUN"} <= outcomes  # the example shows both


@pytest.mark.slow
def test_the_sequences_leave_the_conditions_for_the_table(stack) -> None:
    """A sequence is said once on page 1 (its table line), and every flagged condition
    stays on page 1 while the simulated function's others move to section 1.2."""
    from bopreport.report import summary

    context = stack.context
    every = summary.conditions(stack.build)  # SI: the labels and flags are compared
    flagged = [c.label for c in every if c.css == "fail" and not c.label.startswith("Sequence ")]
    assert [c.label for c in context.attention] == flagged and flagged
    assert not any(c.css == "fail" for c in context.conditions)
    assert not any(c.label.startswith("Sequence ") for c in context.conditions)


@pytest.mark.slow
@pytest.mark.pdf
def test_page_one_holds_the_table_and_the_warnings(stack) -> None:
    """Rendered, page 1 has every function and sequence, the flagged conditions and the
    table's notes; section 1.1 starts after it."""
    import io

    import pypdf

    from bopreport.report.render import render_pdf_bytes

    context = stack.context
    pdf = render_pdf_bytes(context, dict.fromkeys(context.figure_keys, BLANK))
    pages = [" ".join(p.extract_text().split()) for p in pypdf.PdfReader(io.BytesIO(pdf)).pages]
    first = pages[0]
    for line in context.stack.functions:
        assert line.name.split()[0] in first
    for line in context.stack.sequences:
        assert line.name in first
    for c in context.attention:
        assert c.label in first
    assert "Operator pressure" in first
    tail = " ".join(context.stack.notes[-1].split()[-6:])
    assert tail in first, "the table's notes run onto page 2"
    assert "1.1 Compliance checks" not in first


@pytest.mark.slow
def test_a_one_function_workbook_has_no_stack_table() -> None:
    """The surface example names four functions on its Functions sheet (its bank's, for
    the sizing) but no Banks, Regulators or Sequences rows: its page 1 stays the
    function's (conditions with every flag in place, answers)."""
    from bopreport import pipeline
    from bopreport.report.context import build_context
    from bopreport.report.render import render_html

    _, functions = _sheet_rows(SURFACE, "Functions")
    for sheet in ("Banks", "Regulators", "Sequences"):
        assert _sheet_rows(SURFACE, sheet)[1] == []
    assert len(functions) > 1
    build = pipeline.build(SURFACE, samples=4)
    context = build_context(build)
    assert context.stack is None and context.attention == () and context.operator_brief == ""
    assert context.answers and any(c.label == "Function" for c in context.conditions)
    html = render_html(context, dict.fromkeys(context.figure_keys, BLANK))
    assert 'class="stack' not in html and "The simulated function:" not in html
