"""Every table cell of the report holds its text: measured on WeasyPrint's layout boxes
(the boxes the PDF is drawn from) of the three shipped examples.

What a reader saw before: "not reached (seal time)" running into the Margin column, the
accumulator pressures overlapping, the sizing table's headers broken into "Bottle s
neede d", the solver statistics past the right margin. Checked here, for every cell of
every table on every page:

- each line of text lies within its cell's border box (nothing runs into the neighbour);
- each cell lies within the page's content box (no table past the margin);
- no header breaks inside a word (a break between words, after a hyphen or at a
  hyphenation point is fine).

The figures are replaced by blank SVGs of one size: they move page breaks, not the width
of a table's columns.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ("thesis_case", "surface_13_5_8_10k", "subsea_18_3_4_15k")
TOL = 0.5  # CSS px (1/96 in): rounding of the layout
BLANK = b'<svg xmlns="http://www.w3.org/2000/svg" width="400" height="300"/>'


def _walk(box: Any) -> Iterator[Any]:
    yield box
    for child in getattr(box, "children", ()):
        yield from _walk(child)


def _render(html: str, css: str = "") -> Any:
    import weasyprint

    from bopreport.report.render import data_only_url_fetcher, templates_dir

    fetcher = data_only_url_fetcher()
    sheets = [
        weasyprint.CSS(string=(templates_dir() / "report.css").read_text(encoding="utf-8")),
        *([weasyprint.CSS(string=css)] if css else []),
    ]
    return weasyprint.HTML(string=html, url_fetcher=fetcher).render(stylesheets=sheets)


def table_problems(document: Any) -> list[str]:
    """What overflows, one line each: page, kind, the text and the numbers."""
    from weasyprint.formatting_structure import boxes

    found = []
    for n, page in enumerate(document.pages, 1):
        page_box = page._page_box
        right = page_box.content_box_x() + page_box.width
        for cell in _walk(page_box):
            if not isinstance(cell, boxes.TableCellBox):
                continue
            x0 = cell.border_box_x()
            x1 = x0 + cell.border_width()
            texts = [t for t in _walk(cell) if isinstance(t, boxes.TextBox)]
            whole = "".join(t.text for t in texts)[:60]
            if x1 > right + TOL:
                found.append(f"p{n} cell past the margin ({x1:.1f} > {right:.1f} px): {whole!r}")
            # a cell that cuts its text with an ellipsis by design (the running header's
            # left cell, report.css) holds a line longer than itself, clipped
            clipped = (
                cell.style["overflow"] == "hidden" and cell.style["text_overflow"] == "ellipsis"
            )
            for t in texts if not clipped else ():
                if t.position_x < x0 - TOL or t.position_x + t.width > x1 + TOL:
                    found.append(
                        f"p{n} text past its cell ({t.position_x:.1f} + {t.width:.1f} px "
                        f"outside {x0:.1f}..{x1:.1f}): {t.text!r}"
                    )
            if cell.element_tag == "th":
                found += [f"p{n} header word broken: {b}" for b in _broken_words(cell)]
    return found


def _broken_words(cell: Any) -> list[str]:
    """Line breaks of a header that fall inside a word of its source text."""
    from weasyprint.formatting_structure import boxes

    source = " ".join("".join(cell.element.itertext()).replace("\u200b", "").split())
    lines = [
        "".join(t.text for t in _walk(line) if isinstance(t, boxes.TextBox)).replace("\u200b", "")
        for line in _walk(cell)
        if isinstance(line, boxes.LineBox)
    ]
    out = []
    for a, b in itertools.pairwise(lines):
        if not (a.strip() and b.strip()):
            continue
        left, right = a.split()[-1], b.split()[0]
        if left[-1].isalnum() and right[0].isalnum() and f"{left} {right}" not in source:
            out.append(f"{left!r} | {right!r} in {source!r}")
    return out


# The surface example with every optional Functions column filled (sixteen columns in
# its "As entered" table, as a template-filled workbook has: that table once ran past the
# right margin) and a document number beside a long project name (the running header
# once wrapped onto two lines on every page).
WIDE = "surface_functions_filled"
PROJECT = "Review rig 7: land rig, 13-5/8 in 10K stack, a project name long enough to cut"
DOCUMENT = "RIG7-CALC-BOP-0042"
# function -> {column: value}, in the sheet's own units (psi, in, s)
FILLED = {
    "Blind rams": {"rated_pressure": 10000, "piston_diameter": 11.14, "rod_diameter": 4.03},
    "Annular 13-5/8 in": {"rated_pressure": 5000, "closing_pressure": 1200},
    "HCR valves (choke, kill)": {"closing_pressure": 1500, "closing_time": 2},
}


def _wide_workbook(folder: Path) -> Path:
    import openpyxl

    wb = openpyxl.load_workbook(ROOT / "input_sheets" / "surface_13_5_8_10k.xlsx")
    ws = wb["Functions"]
    header = [str(c.value or "").split(" [")[0] for c in ws[1]]
    for row in ws.iter_rows(min_row=2):
        for column, value in FILLED.get(str(row[0].value), {}).items():
            row[header.index(column)].value = value
    for ws in (wb["Project"],):
        for row in ws.iter_rows(min_row=1):
            if row[0].value == "project_name":
                row[1].value = PROJECT
            elif row[0].value == "document_number":
                row[1].value = DOCUMENT
    out = folder / f"{WIDE}.xlsx"
    wb.save(out)
    return out


# a stack (Banks, Regulators and Sequences sheets): page 1 is its table of every function
# and sequence (report.stack.stack_page)
STACK = "subsea_stack_15k"


@pytest.fixture(scope="module", params=(*EXAMPLES, WIDE, STACK))
def laid_out(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Any:
    from bopreport import pipeline, report
    from bopreport.report.render import render_html

    if request.param == WIDE:
        source = _wide_workbook(tmp_path_factory.mktemp("wide"))
    else:
        source = ROOT / "input_sheets" / f"{request.param}.xlsx"
    build = pipeline.build(source, samples=4)
    context = report.build_context(build)
    document = _render(render_html(context, dict.fromkeys(context.figure_keys, BLANK)))
    return request.param, context, document


def test_every_table_cell_holds_its_text(laid_out: Any) -> None:
    _, _, document = laid_out
    problems = table_problems(document)
    assert not problems, "\n".join(problems)


def _header_lines(page: Any) -> list[list[str]]:
    """The running header's cells on a page, each as its lines of text."""
    from weasyprint.formatting_structure import boxes

    out = []
    for cell in _walk(page._page_box):
        # the header's two cells, td.l and td.r (templates/report.html.j2: only there)
        if isinstance(cell, boxes.TableCellBox) and cell.element.get("class") in ("l", "r"):
            lines = [
                "".join(t.text for t in _walk(line) if isinstance(t, boxes.TextBox))
                for line in _walk(cell)
                if isinstance(line, boxes.LineBox)
            ]
            out.append([x for x in lines if x.strip()])
    return out


def test_the_running_header_is_one_line_on_every_page(laid_out: Any) -> None:
    """Each header cell holds one line, on every page; beside a document number the
    header names the project (cut with an ellipsis where longer than its column)."""
    name, context, document = laid_out
    for n, page in enumerate(document.pages, 1):
        cells = _header_lines(page)
        assert len(cells) == 2, (n, cells)
        assert all(len(lines) == 1 for lines in cells), (n, cells)
    if name == WIDE:
        assert context.doc.header_left == PROJECT
        assert context.doc.header_right.startswith(f"{DOCUMENT} Rev.")


def test_the_wide_workbook_has_the_many_column_functions_table(laid_out: Any) -> None:
    """The case above is the one it is there for: its Functions table as entered has
    more than ten columns (the Functions sheet's optional columns filled)."""
    name, context, _ = laid_out
    if name != WIDE:
        pytest.skip("the filled workbook only")
    functions = next(sh for sh in context.inputs if sh.name == "Functions")
    assert max(len(t.header) for t in functions.tables) > 10


def test_the_stack_table_is_on_page_one_and_measured(laid_out: Any) -> None:
    """The stack's page-1 table is laid out on page 1, one row per function and per
    sequence and a header row for each, every cell of it measured above."""
    from weasyprint.formatting_structure import boxes

    name, context, document = laid_out
    if name != STACK:
        assert context.stack is None
        return
    tables = [
        box
        for box in _walk(document.pages[0]._page_box)
        if isinstance(box, boxes.TableBox) and "stack" in (box.element.get("class") or "").split()
    ]
    rows = [r for t in tables for r in _walk(t) if isinstance(r, boxes.TableRowBox)]
    assert len(rows) == len(context.stack.functions) + len(context.stack.sequences) + 2
    assert not [p for p in table_problems(document) if p.startswith("p1 ")]


# ------------------------------------------------------------------ the check itself


def _page(body: str) -> str:
    return f'<html lang="en"><head><meta charset="utf-8"></head><body>{body}</body></html>'


def test_the_check_finds_a_value_past_its_column() -> None:
    """A number cell that may not wrap, in a fixed column narrower than it: found."""
    html = _page(
        '<table style="table-layout: fixed; width: 60mm"><tr>'
        '<td style="width: 10mm; white-space: nowrap">not reached (seal time)</td>'
        "<td>Margin</td></tr></table>"
    )
    problems = table_problems(_render(html))
    assert any("text past its cell" in p and "not reached" in p for p in problems), problems


def test_the_check_finds_a_table_past_the_margin() -> None:
    html = _page('<table style="width: 120%"><tr><td>wide</td></tr></table>')
    assert any("past the margin" in p for p in table_problems(_render(html)))


def test_the_check_finds_a_header_broken_inside_a_word() -> None:
    """'Bottles needed' in a column too narrow for 'Bottles', wrapping anywhere."""
    html = _page(
        '<table style="table-layout: fixed; width: 60mm"><tr>'
        '<th style="width: 5mm; overflow-wrap: anywhere">Bottles needed</th><th>x</th></tr>'
        "</table>"
    )
    problems = table_problems(_render(html))
    assert any("header word broken" in p for p in problems), problems


def test_the_check_passes_a_header_broken_between_words() -> None:
    html = _page(
        '<table style="table-layout: fixed; width: 60mm"><tr>'
        '<th style="width: 16mm">Bottles needed</th><th>x</th></tr></table>'
    )
    assert table_problems(_render(html)) == []


def test_the_check_passes_a_cell_that_cuts_its_text_with_an_ellipsis() -> None:
    """The running header's left cell clips a long project name by design (report.css):
    not a text past its cell."""
    html = _page(
        '<table style="table-layout: fixed; width: 60mm"><tr>'
        '<td style="width: 10mm; white-space: nowrap; overflow: hidden; '
        'text-overflow: ellipsis">a project name far longer than its cell</td>'
        "<td>x</td></tr></table>"
    )
    assert table_problems(_render(html)) == []
