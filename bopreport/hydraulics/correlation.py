"""A correlation as data: its name, what it gives, its reference and its validity range.

Each hydraulics module declares the records of the laws it implements next to them
(one source and range per correlation, as data); the simulation lists the ones a run used in
``Result.correlations``, the diagnostics ask them for their ranges, and the report
renders the list instead of retyping the citations.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Range:
    """Validity interval of one input of a correlation; ``None`` is an open end."""

    quantity: str  # e.g. "Re", "relative roughness"
    low: float | None
    high: float | None
    unit: str = "-"

    def contains(self, value: float) -> bool:
        """``low <= value <= high`` (an open end admits anything)."""
        return (self.low is None or value >= self.low) and (self.high is None or value <= self.high)

    def to_dict(self) -> dict[str, Any]:
        return {"quantity": self.quantity, "low": self.low, "high": self.high, "unit": self.unit}


@dataclass(frozen=True)
class Correlation:
    """One law the model uses, with where it comes from and where it holds.

    ``name`` follows the Author_Year style (``Colebrook_1939``); ``ranges`` are the
    numeric validity limits, ``note`` the ones that are not numbers.
    """

    name: str
    description: str
    source: str
    ranges: tuple[Range, ...] = ()
    note: str = ""

    def range(self, quantity: str) -> Range:
        """The :class:`Range` of ``quantity``; KeyError when the record has none."""
        for r in self.ranges:
            if r.quantity == quantity:
                return r
        raise KeyError(f"{self.name} has no range for {quantity!r}")

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "description": self.description,
            "source": self.source,
            "ranges": [r.to_dict() for r in self.ranges],
            "note": self.note,
        }
