"""The only place where units are parsed and converted (pint).

Inside bopreport every number is SI. A workbook value arrives with a unit string
(``psi``, ``bar``, ``in``, ``cSt``, ``degC`` ...); :func:`to_si` checks that the unit
has the dimension the schema asks for and returns the SI magnitude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import pint

# Dimension name -> SI unit it converts to. Names are used by the schema.
SI_UNITS: dict[str, str] = {
    "dimensionless": "dimensionless",
    "length": "m",
    "area": "m**2",
    "volume": "m**3",
    "mass": "kg",
    "time": "s",
    "force": "N",
    "pressure": "Pa",
    "density": "kg/m**3",
    "kinematic_viscosity": "m**2/s",
    "dynamic_viscosity": "Pa*s",
    "temperature": "K",
    "velocity": "m/s",
    "linear_density": "kg/m",
    "damping": "N*s/m",
    "stiffness": "N/m",
    # issue 10.2: a hose's volumetric expansion per unit pressure and length
    "volume_expansion": "m**2/Pa",
    "volume_flow": "m**3/s",
}

# How each SI unit is written for people (workbook, report).
SI_DISPLAY: dict[str, str] = {
    "dimensionless": "-",
    "length": "m",
    "area": "m^2",
    "volume": "m^3",
    "mass": "kg",
    "time": "s",
    "force": "N",
    "pressure": "Pa",
    "density": "kg/m^3",
    "kinematic_viscosity": "m^2/s",
    "dynamic_viscosity": "Pa s",
    "temperature": "K",
    "velocity": "m/s",
    "linear_density": "kg/m",
    "damping": "N s/m",
    "stiffness": "N/m",
    "volume_expansion": "m^2/Pa",
    "volume_flow": "m^3/s",
}

# Units offered in the template's drop-downs, per dimension (any other unit of the
# right dimension is accepted too).
COMMON_UNITS: dict[str, tuple[str, ...]] = {
    "dimensionless": ("-",),
    "length": ("m", "mm", "in", "ft"),
    "area": ("m^2", "mm^2", "in^2", "ft^2"),
    "volume": ("m^3", "L", "gal", "in^3", "bbl"),
    "mass": ("kg", "lb", "t"),
    "time": ("s", "ms", "min"),
    "force": ("N", "kN", "lbf", "kip"),
    "pressure": ("Pa", "kPa", "MPa", "bar", "psi", "ksi"),
    "density": ("kg/m^3", "g/cm^3", "ppg", "lb/ft^3", "SG"),
    "kinematic_viscosity": ("cSt", "mm^2/s", "m^2/s"),
    "dynamic_viscosity": ("Pa s", "mPa s", "cP"),
    "temperature": ("degC", "K", "degF"),
    "velocity": ("m/s", "mm/s", "in/s", "ft/s"),
    "linear_density": ("kg/m", "lb/ft", "ppf"),
    "damping": ("N s/m", "kN s/m", "lbf s/in"),
    "stiffness": ("N/m", "kN/m", "N/mm", "lbf/in"),
    "volume_expansion": ("cm^3/(m MPa)", "cm^3/(ft kpsi)", "in^3/(ft psi)"),
    "volume_flow": ("gal/min", "L/min", "m^3/s"),
}

# Spellings people type that pint does not know, or reads otherwise.
_ALIASES: dict[str, str] = {
    "-": "dimensionless",
    "": "dimensionless",
    "1": "dimensionless",
    "°c": "degC",
    "°f": "degF",
    "deg c": "degC",
    "deg f": "degF",
    "c": "degC",
    "f": "degF",
    "sg": "SG",
    "cst": "cSt",
    "cp": "cP",
    "psig": "psi",
    "barg": "bar",
    "ppg": "ppg",
    "ppf": "ppf",
    "lpm": "L/min",
    "gpm": "gal/min",
    "bbl": "oil_barrel",  # oilfield barrel, 42 US gal (pint reads bbl as 31.5 gal)
    # Field spellings of data sheets: pound-mass, and the US gallon written out.
    "lbm": "pound",
    "lbs": "pound",
    "gal (us)": "gallon",
    "gal(us)": "gallon",
    "us gal": "gallon",
    "usgal": "gallon",
    "gallon (us)": "gallon",
    "gal (uk)": "imperial_gallon",
    "gal(uk)": "imperial_gallon",
}


class UnitError(ValueError):
    """A unit string that is unknown, or not of the dimension required."""


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    # Oilfield units. SG: specific gravity against water at 4 degC (1000 kg/m^3),
    # the convention of fluid data sheets such as the thesis's OB200 sheet.
    ureg.define("ppg = pound / gallon")
    ureg.define("ppf = pound / foot")
    ureg.define("SG = 1000 * kilogram / meter ** 3")
    ureg.define("kip = 1000 * force_pound")
    return ureg


def _normalise(unit: str) -> str:
    text = unit.strip()
    alias = _ALIASES.get(text.lower())
    if alias is not None:
        return alias
    # "N s/m", "Pa s", "mPa s": pint reads a space as multiplication already;
    # "^" is accepted by pint's parser as power.
    return text.replace("²", "^2").replace("³", "^3").replace("·", "*")


@dataclass(frozen=True)
class Converted:
    si: float
    unit: str  # the unit as understood, for messages


def parse_unit(unit: str) -> pint.Unit:
    """Parse a unit string; raise UnitError when pint does not know it."""
    ureg = registry()
    text = _normalise(unit)
    try:
        return ureg.parse_units(text)
    except Exception as exc:  # pint raises several types for bad strings
        raise UnitError(f"unit '{unit}' is not a unit bopreport knows") from exc


def to_si(value: float, unit: str | None, dimension: str) -> float:
    """Convert ``value`` in ``unit`` to the SI unit of ``dimension``.

    Raises UnitError when the unit is unknown or has another dimension.
    Temperatures convert with their offset (``degC`` -> K).
    """
    if dimension not in SI_UNITS:
        raise KeyError(f"unknown dimension {dimension!r}")
    if dimension == "dimensionless":
        if unit is not None and _normalise(unit) not in ("dimensionless", "percent", "%"):
            raise UnitError(f"unit '{unit}' given for a number without unit (use '-')")
        if unit is not None and _normalise(unit) in ("percent", "%"):
            return float(value) / 100.0
        return float(value)
    if unit is None or not unit.strip():
        raise UnitError("unit missing")
    ureg = registry()
    parsed = parse_unit(unit)
    target = ureg.parse_units(SI_UNITS[dimension])
    if parsed.dimensionality != target.dimensionality:
        raise UnitError(f"unit '{unit}' is not a {dimension.replace('_', ' ')}")
    q = ureg.Quantity(float(value), parsed)
    out = float(q.to(target).magnitude)
    if not math.isfinite(out):
        raise UnitError(f"{value} {unit} is not a finite number in SI")
    return out


def from_si(value: float, unit: str, dimension: str) -> float:
    """Convert an SI magnitude of ``dimension`` to ``unit`` (for messages and reports)."""
    if dimension == "dimensionless":
        return float(value)
    ureg = registry()
    q = ureg.Quantity(float(value), ureg.parse_units(SI_UNITS[dimension]))
    return float(q.to(parse_unit(unit)).magnitude)


def is_unit_of(unit: str, dimension: str) -> bool:
    try:
        to_si(1.0, unit, dimension)
    except UnitError:
        return False
    return True


# ----------------------------------------------------------------- display (issue 12.3)
# The one formatter of a number shown with a unit in a message, a template note or a
# valid/usual range: in the unit the user (or the row) uses, never in exponent form for
# ordinary magnitudes, trailing zeros dropped ("0.7874 in", "30000 psi", "-50 degC").


def plain(value: float, sig: int = 4) -> str:
    """``value`` to ``sig`` significant figures, without an exponent when
    1e-6 <= |value| < 1e12 (beyond that, exponent form), trailing zeros dropped."""
    if not math.isfinite(value):
        return str(value)
    if value == 0.0:
        return "0"
    mag = math.floor(math.log10(abs(value)))
    if mag < -6 or mag >= 12:  # exponent form, mantissa zeros dropped: 1e-07, 2.5e+12
        mantissa, _, exponent = f"{value:.{sig - 1}e}".partition("e")
        if "." in mantissa:
            mantissa = mantissa.rstrip("0").rstrip(".")
        return f"{mantissa}e{exponent}"
    decimals = sig - 1 - mag
    if decimals < 0:  # more integer digits than figures: round them (20684272 -> 20684300)
        return f"{round(value, decimals):.0f}"
    text = f"{round(value, decimals):.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def quantity_text(si: float, unit: str | None, dimension: str, sig: int = 4) -> str:
    """An SI value shown in ``unit``: ``0.7874 in``; in SI when ``unit`` is blank, '-' or
    not a unit of ``dimension``."""
    if dimension == "dimensionless" or not unit or unit.strip() in ("", "-"):
        si_unit = SI_DISPLAY.get(dimension, "")
        shown = "" if si_unit in ("", "-") else f" {si_unit}"
        return f"{plain(si, sig)}{shown}"
    try:
        value = from_si(si, unit, dimension)
    except (UnitError, pint.errors.PintError):
        si_unit = SI_DISPLAY.get(dimension, "")
        return f"{plain(si, sig)} {si_unit}".rstrip()
    return f"{plain(value, sig)} {unit}"
