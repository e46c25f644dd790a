"""What was entered, with its cells: the echo of the workbook that the report prints.

The workbook package fills these; the report reads them and never the workbook package
itself (the layers of the README's Layout).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from bopreport.errors import HasIssues, Issue
from bopreport.parameters import Parameters


@dataclass(frozen=True)
class EchoRow:
    """One input as entered and as understood, for the report's input tables."""

    key: str
    entered: str  # value as entered ("" when blank)
    unit: str  # unit as entered (or the SI unit of a default)
    si: str  # SI value as text
    si_unit: str
    note: str
    default_used: bool
    cell: str
    # the user's provenance (the Source column); ``note`` is the Note column,
    # the template's help, which the report never prints as a source. A workbook without
    # a Source column (older format) gives its Note here unless it is the template's help.
    source: str = ""


@dataclass(frozen=True)
class EchoTable:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class EchoSheet:
    name: str
    description: str
    rows: tuple[EchoRow, ...] = ()
    table: EchoTable | None = None
    present: bool = True


@dataclass(frozen=True)
class LoadedWorkbook(HasIssues):
    path: Path
    sha256: str
    parameters: Parameters | None
    issues: tuple[Issue, ...]
    echo: tuple[EchoSheet, ...]
    has_macros: bool = False
    # The workbook's bytes as read once: the SHA-256 is theirs, and the report attaches
    # them (a file saved again during the build does not change what the report carries).
    data: bytes = field(default=b"", repr=False)

    @property
    def ok(self) -> bool:
        return self.parameters is not None and not self.errors
