"""The report's copy of a matplotlib SVG with the structure WeasyPrint need not walk.

WeasyPrint draws an SVG node by node, each with its own graphics state save and
restore and a style cascade into its children; matplotlib wraps every artist in a group
that carries only an ``id`` (``<g id="xtick_3">``, ``<g id="line2d_7">``) or nothing, about
half of a figure's nodes. :func:`lean_svg` unwraps those groups (their children take their
place) and drops the ``<metadata>`` block (creator and format, never drawn). A group with
any other attribute (a style, a transform, a clip path) stays, so the drawing is the same;
ids that anything refers to (clip paths, markers) sit on other elements and are kept. The
SVG files in ``plots/`` stay matplotlib's own.

Why regular expressions and not an XML parser: the input is matplotlib's own output
(no entities, text escaped, no ``<g`` inside a text or its style block), only the group
tags are touched, so every other byte stays as matplotlib wrote it (a parser would
serialise the document anew); an unbalanced input is passed through unchanged.
"""

from __future__ import annotations

import re

# every group tag, opening (attributes in group 2), closing (group 1 = "/") or empty
_GROUP_TAG = re.compile(rb"<(/?)g\b([^>]*)>")
# a group whose only attribute is its id (or that has none): nothing for its children
_BARE = re.compile(rb'\s*(id="[^"]*")?\s*')
_METADATA = re.compile(rb"\s*<metadata>.*?</metadata>", re.DOTALL)


def lean_svg(data: bytes) -> bytes:
    """``data`` (SVG bytes) with bare groups unwrapped and the metadata dropped."""
    data = _METADATA.sub(b"", data, count=1)
    out: list[bytes] = []
    unwrapped: list[bool] = []  # per open group: was its opening tag dropped
    last = 0
    for tag in _GROUP_TAG.finditer(data):
        closing, attrs = tag.group(1), tag.group(2)
        if attrs.endswith(b"/"):  # <g .../>: an empty group draws nothing
            drop = _BARE.fullmatch(attrs[:-1]) is not None
        elif closing:
            if not unwrapped:  # unbalanced: leave it as it was
                return data
            drop = unwrapped.pop()
        else:
            drop = _BARE.fullmatch(attrs) is not None
            unwrapped.append(drop)
        if drop:
            out.append(data[last : tag.start()])
            last = tag.end()
    if unwrapped:  # unbalanced: leave it as it was
        return data
    out.append(data[last:])
    return b"".join(out)
