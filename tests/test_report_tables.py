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
            for t in texts:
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


@pytest.fixture(scope="module", params=EXAMPLES)
def laid_out(request: pytest.FixtureRequest) -> Any:
    from bopreport import pipeline, report
    from bopreport.report.render import render_html

    build = pipeline.build(ROOT / "input_sheets" / f"{request.param}.xlsx", samples=4)
    context = report.build_context(build)
    return _render(render_html(context, dict.fromkeys(context.figure_keys, BLANK)))


def test_every_table_cell_holds_its_text(laid_out: Any) -> None:
    problems = table_problems(laid_out)
    assert not problems, "\n".join(problems)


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
