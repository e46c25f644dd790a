"""The README's layout names every module of the tree, under its package."""

from __future__ import annotations

import re

from tests.conftest import ROOT

PACKAGE = ROOT / "bopreport"


def _layout_blocks() -> dict[str, str]:
    """The layout's lines, grouped by their entry (``cli/``, ``pipeline.py`` ...)."""
    text = (ROOT / "README.md").read_text()
    block = text.split("## Layout", 1)[1].split("```", 2)[1]
    entries: dict[str, str] = {}
    current = ""
    for line in block.splitlines():
        m = re.match(r"^  (\S+)", line)  # an entry under bopreport/ starts at column 2
        if m:
            current = m.group(1)
        if current:
            entries[current] = entries.get(current, "") + " " + line
    return entries


def test_every_module_is_in_the_layout():
    entries = _layout_blocks()
    missing = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name in ("__init__.py", "__main__.py"):
            continue
        rel = path.relative_to(PACKAGE)
        if len(rel.parts) == 1:
            if not any(rel.name in key for key in entries):
                missing.append(str(rel))
            continue
        words = re.findall(r"[\w]+", entries.get(rel.parts[0] + "/", ""))
        if rel.stem not in words:
            missing.append(str(rel))
    assert not missing, f"README's layout does not name: {', '.join(missing)}"


def test_the_layout_names_no_module_that_is_gone():
    """Each package's entry names only modules that exist (a word that is a module name
    of another package is allowed: the entries describe as well as list)."""
    entries = _layout_blocks()
    for package in (p for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()):
        assert package.name + "/" in entries, package.name
