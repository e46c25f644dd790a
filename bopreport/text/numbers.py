"""Numbers and the display units sentences use: significant figures, and the unit
tables of the quantities shown in a user's units (pressure, length, volume, force).

SI values in, text out; the tables are the one definition the report's formatters and
the finding sentences share.
"""

from __future__ import annotations

import math
from typing import Protocol

from bopreport.constants import BAR, INCH, LBF, PSI, US_GAL

PRESSURE_UNITS = {"psi": PSI, "bar": BAR, "MPa": 1.0e6, "kPa": 1.0e3}
LENGTH_UNITS = {"in": INCH, "mm": 1.0e-3}
VOLUME_UNITS = {"gal": US_GAL, "L": 1.0e-3}
# degrees Celsius: one spelling in the report and the terminal (results.json: "degC")
CELSIUS = "\u00b0C"
FORCE_UNITS = {"kN": 1.0e3, "lbf": LBF, "klbf": 1.0e3 * LBF}


class Display(Protocol):
    """The unit each kind of quantity is said in (report.format.UnitPrefs is one)."""

    @property
    def pressure(self) -> str: ...

    @property
    def length(self) -> str: ...

    @property
    def volume(self) -> str: ...

    @property
    def force(self) -> str: ...


def fmt_sig(value: float, sig: int = 3) -> str:
    """``value`` to ``sig`` significant figures, without an exponent for 1e-4 <= |v| < 1e7.

    Trailing zeros that are significant are kept (``7.10`` for 7.1 at 3 figures);
    integers beyond the figures are rounded (``1234`` -> ``1230``).
    """
    if not math.isfinite(value):
        raise ValueError(f"cannot format {value!r} as a number for the report")
    if value == 0.0:
        return "0" if sig <= 1 else "0." + "0" * (sig - 1)
    mag = math.floor(math.log10(abs(value)))
    if mag < -4 or mag >= 7:
        return f"{value:.{sig - 1}e}"
    decimals = sig - 1 - mag
    rounded = round(value, decimals)
    # rounding may carry into a new decade (9.996 -> 10.0): recompute the decimals
    if rounded != 0.0 and math.floor(math.log10(abs(rounded))) != mag:
        mag += 1
        decimals = sig - 1 - mag
        rounded = round(value, decimals)
    if decimals <= 0:
        return f"{rounded:.0f}"
    return f"{rounded:.{decimals}f}"


def fmt_time(seconds: float) -> str:
    """A time in s to 3 significant figures: ``7.18 s``."""
    return f"{fmt_sig(seconds, 3)} s"


def in_unit(si: float, unit: str, table: dict[str, float], sig: int = 3) -> str:
    """``si`` in ``unit`` of ``table`` to ``sig`` figures: ``1.91 psi``."""
    return f"{fmt_sig(si / table[unit], sig)} {unit}"
