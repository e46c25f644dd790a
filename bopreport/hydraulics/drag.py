"""Drag of the ram face moving through the mud in the bore (thesis section 3.3.2)."""

from __future__ import annotations

import math

from bopreport.hydraulics.correlation import Correlation, Range
from bopreport.hydraulics.scalar import (  # the laws, written once (scalar.py)
    Haider_Levenspiel,
    drag_force,
)

__all__ = [
    "HAIDER_LEVENSPIEL",
    "HAIDER_LEVENSPIEL_RE_MAX",
    "Haider_Levenspiel",
    "drag_force",
    "drag_reynolds",
    "equivalent_length",
]

HAIDER_LEVENSPIEL_RE_MAX = 2.0e5  # upper validity limit (smooth sphere) [-]
HAIDER_LEVENSPIEL = Correlation(
    "Haider_Levenspiel_1989",
    "Drag coefficient of a smooth sphere, for the ram face moving through the mud: "
    "F = 1/2 rho C_D A v|v|",
    "Haider, A., Levenspiel, O. (1989), Powder Technology 58(1) 63-70; thesis eq. 36",
    (Range("Re", 0.0, HAIDER_LEVENSPIEL_RE_MAX),),
    "a ram is not a sphere: order-of-magnitude estimate of a small term",
)


def drag_reynolds(v: float, density: float, viscosity: float, length: float) -> float:
    """Reynolds number of the moving ram, rho |v| L / mu [-]."""
    return density * abs(v) * length / viscosity


def equivalent_length(area: float, width: float) -> float:
    """Characteristic length: the ram width, or the equivalent circle diameter [m]."""
    if width > 0.0:
        return width
    return math.sqrt(4.0 * area / math.pi) if area > 0.0 else 0.0
