"""What a run (or a later stage) found, as a typed record, never as a sentence.

A :class:`Finding` carries a code, the place it is about and its numbers in SI; the
:mod:`bopreport.text` package is the one place that turns it into words, in SI for
results.json and in the user's units for the report and the terminal, so no layer reads
a sentence back. A :class:`Notice` is one line of a build's warning list: a finding, or
(for the stages not yet typed) a finished sentence, with the scope it is said under.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal

# every code the text package knows how to say (text.findings.SENTENCES holds one
# formatter per code; tests/test_findings.py ties the two)
FindingCode = Literal[
    "volume_check",
    "cavitation",
    "friction_roughness",
    "friction_reynolds_high",
    "friction_transitional",
    "drag_reynolds",
    "bank_emptied",
    "bank_below_mop",
    "lugre_deflection",
    "regulator_choked",
    "seal_assumed",
    "operator_peak",
    "accumulator_check",
    # how a sequence step ended (studies.sequences)
    "step_reached",
    "step_not_opened",
    "step_surge",
    "step_no_seal",
    "step_stalled",
    "step_timeout",
    # how a run ended (simulation.diagnostics.outcome, simulation.credit.finding)
    "run_sealed",
    "run_opened",
    "run_no_seal",
    "run_cannot_shear",
    "run_does_not_move",
    "run_too_slow",
    "shear_surge",
]


@dataclass(frozen=True)
class Finding:
    """One thing a run found: ``code`` says what, ``where`` about which node, line or
    function (its name, no unit-bearing numbers), ``parts`` the names within it,
    ``t0``..``t1`` when [s], ``values``
    its numbers in SI (Pa, m, m^3, s, dimensionless)."""

    code: FindingCode
    where: str = ""
    parts: tuple[str, ...] = ()  # names within ``where`` (a line's segments)
    t0: float | None = None
    t1: float | None = None
    values: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        # frozen in depth: a finding handed on cannot be edited on the way
        object.__setattr__(self, "values", MappingProxyType(dict(self.values)))

    def _key(self) -> tuple:
        return (
            self.code,
            self.where,
            self.parts,
            self.t0,
            self.t1,
            tuple(sorted(self.values.items())),
        )

    def __hash__(self) -> int:
        return hash(self._key())

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Finding):
            return NotImplemented
        return self._key() == other._key()


@dataclass(frozen=True)
class Quantity:
    """A number inside a sentence a stage composes, in SI (``value``: Pa gauge for a
    pressure, K for a temperature); ``kind`` how results.json says it (``psig``,
    ``psi``, ``degC``; ``gal`` for a volume [m^3]). The text package says it in the
    reader's unit."""

    value: float
    kind: Literal["psig", "psi", "degC", "gal"]


# A sentence as the stages compose it (a verdict's reason, a sizing note): words without
# units, and the typed records and quantities the text package says in the reader's
# units (text.findings reason_text), so no layer edits a sentence another wrote
Reason = tuple["str | Finding | Quantity", ...]


@dataclass(frozen=True)
class Notice:
    """One warning of a build: under ``scope`` (a scenario id, ``operator``, ... or ""
    for a workbook issue that names its cell itself), either a typed ``finding`` or a
    finished ``text`` (SI) from a stage that does not yet return findings."""

    scope: str = ""
    finding: Finding | None = None
    text: str = ""
