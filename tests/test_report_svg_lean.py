"""report/svg_lean.py: the PDF's copy of a figure loses only groups that carry nothing.

The invariant checked: every element other than a bare group (a ``<g>`` with no attribute
or an ``id`` only) is kept, in document order, with its attributes, and under the same
chain of attribute-carrying ancestors, so WeasyPrint draws the same thing; the node count
that WeasyPrint walks falls by more than half on a real figure (matplotlib wraps every
artist in a bare group).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from bopreport.report.svg_lean import lean_svg

SVG = "{http://www.w3.org/2000/svg}"


def _bare(el: ET.Element) -> bool:
    return el.tag == SVG + "g" and set(el.attrib) <= {"id"}


def _drawn(root: ET.Element) -> list[tuple]:
    """(tag, attributes, text, the attribute-carrying ancestors) of every kept element."""
    out: list[tuple] = []

    def walk(el: ET.Element, chain: tuple) -> None:
        if el.tag == SVG + "metadata":
            return
        if not _bare(el):
            out.append((el.tag, tuple(sorted(el.attrib.items())), (el.text or "").strip(), chain))
            chain = (*chain, (el.tag, tuple(sorted(el.attrib.items()))))
        for child in el:
            walk(child, chain)

    walk(root, ())
    return out


@pytest.fixture(scope="module")
def figure_svg() -> bytes:
    """A real figure of the report: the closing-curve and the response layout's parts."""
    from bopreport.report.plots import to_svg
    from bopreport.report.style import _new_figure, _style

    with _style():
        fig = _new_figure(3.0)
        ax = fig.subplots(1, 1)
        ax.plot([0, 1, 2], [1, 3, 2], marker="o", label="closing time")
        ax.axvline(1.0, linestyle=(0, (4, 2)))
        ax.set_title("a title", loc="left")
        ax.secondary_xaxis("top").set_xlabel("psi")
        ax.legend()
    return to_svg(fig)


def test_same_drawing_fewer_nodes(figure_svg: bytes) -> None:
    lean = lean_svg(figure_svg)
    before, after = ET.fromstring(figure_svg), ET.fromstring(lean)
    assert _drawn(after) == _drawn(before)
    assert not any(_bare(el) for el in after.iter())
    assert after.find(SVG + "metadata") is None
    assert len(list(after.iter())) < 0.6 * len(list(before.iter()))


def test_groups_with_attributes_stay() -> None:
    svg = (
        b'<svg xmlns="http://www.w3.org/2000/svg"><g id="a"><g clip-path="url(#c)">'
        b'<path d="M 0 0"/></g><g/><g id="e"/></g>'
        b'<g transform="scale(2)"><g><text>x</text></g></g></svg>'
    )
    assert lean_svg(svg) == (
        b'<svg xmlns="http://www.w3.org/2000/svg"><g clip-path="url(#c)">'
        b'<path d="M 0 0"/></g><g transform="scale(2)"><text>x</text></g></svg>'
    )


@pytest.mark.parametrize(
    "svg",
    [b"<svg><g id='a'><path/></svg>", b"<svg><path/></g></svg>"],
    ids=["unclosed", "unopened"],
)
def test_unbalanced_left_as_it_was(svg: bytes) -> None:
    assert lean_svg(svg) == svg
