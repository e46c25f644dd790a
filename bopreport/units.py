"""The only place where units are parsed and converted (pint).

Inside bopreport every number is SI. A workbook value arrives with a unit string
(``psi``, ``bar``, ``in``, ``cSt``, ``degC`` ...); :func:`to_si` checks that the unit
has the dimension the schema asks for and returns the SI magnitude.
"""

from __future__ import annotations

import difflib
import math
import re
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
    # a hose's volumetric expansion per unit pressure and length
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
    "psi(g)": "psi",
    "psi g": "psi",
    "bar(g)": "bar",
    "bar g": "bar",
    # absolute pressure, read as gauge with the stated atmosphere (ABSOLUTE below)
    "psi(a)": "psia",
    "psi a": "psia",
    "psi abs": "psia",
    "psiabs": "psia",
    "bar(a)": "bara",
    "bar a": "bara",
    "bar abs": "bara",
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


# Absolute pressure units of data sheets, read as gauge pressure (what every pressure of
# bopreport is) by subtracting the standard atmosphere, stated in that unit: 14.696 psi,
# 1.01325 bar (ISO 2533: 101325 Pa). Defined in pint as offset units. Only a gauge
# reading may be entered so (workbook/cells.py refuses them for a modulus, a strength, a
# pressure difference).
ABSOLUTE: dict[str, tuple[str, float]] = {"psia": ("psi", 14.696), "bara": ("bar", 1.01325)}

# Spellings of data sheets in capitals or mixed case ("PSI", "Psi", "IN", "FT", "KN",
# "GAL"): a unit token whose exact spelling pint does not read (or reads as another
# dimension: "S" siemens, "T" tesla) is read by its lower-case form, when only one unit of
# bopreport's is spelled so. Exact spellings always win.
_CASE_FOLDED: tuple[str, ...] = (
    "Pa", "kPa", "GPa", "bar", "psi", "psia", "bara", "psig", "barg", "ksi", "kpsi",
    "in", "inch", "inches", "ft", "foot", "feet", "cm", "km", "yd",
    "gal", "gallon", "L", "liter", "litre", "bbl",
    "kg", "lb", "lbs", "lbm", "lbf", "kip", "kips", "t", "tonne",
    "N", "kN", "s", "sec", "min", "h", "hr", "second", "minute", "hour",
    "cSt", "cP", "degC", "degF", "ppg", "ppf", "SG", "gpm", "lpm",
)  # fmt: skip
_FOLD: dict[str, str] = {u.lower(): u for u in _CASE_FOLDED}

# Tokens whose case is their meaning, within one dimension: m metre / M mega or the
# oilfield thousand, mm millimetre / MM the oilfield million, MPa / mPa, mL / ML
# megalitre, MN / mN, ms / Ms megasecond, mbar / Mbar, K kelvin / k kilo. Only the
# spellings listed are read; another case of the same letters is refused with them.
AMBIGUOUS: dict[str, tuple[tuple[str, str], ...]] = {
    "m": (("m", "metre"),),
    "mm": (("mm", "millimetre"),),
    "mpa": (("MPa", "megapascal"), ("mPa", "millipascal")),
    "ml": (("mL", "millilitre"), ("ml", "millilitre")),
    "mn": (("MN", "meganewton"), ("mN", "millinewton")),
    "ms": (("ms", "millisecond"),),
    "mbar": (("mbar", "millibar"),),
    "k": (("K", "kelvin"),),
}
_MEANT: dict[str, str] = {
    "m": "'M' is mega, or a thousand in oilfield use",
    "mm": "'MM' is a million in oilfield use",
    "k": "'k' is kilo; a pressure class such as 10K goes in the value cell as 10000 psi",
}
_TOKEN = re.compile(r"[A-Za-zµ°]+")
# Units whose 'lb' is the pound-force (data sheets write a pressure lb/in^2)
_FORCE_BASED = ("pressure", "force", "damping", "stiffness")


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
    ureg.define("@alias pound = lbm")
    ureg.define("@alias kip = kips")
    for name, (gauge, atmosphere) in ABSOLUTE.items():
        ureg.define(f"{name} = {gauge}; offset: {-atmosphere}")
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


def _check_case(unit: str) -> None:
    """UnitError when a token's case decides between units (AMBIGUOUS) and it is none
    of the spellings read."""
    for token in _TOKEN.findall(unit):
        spellings = AMBIGUOUS.get(token.lower())
        if spellings is None or token in {s for s, _ in spellings}:
            continue
        meanings: dict[str, list[str]] = {}
        for spelling, meaning in spellings:
            meanings.setdefault(meaning, []).append(f"'{spelling}'")
        choices = " or ".join(f"{' or '.join(s)} ({m})" for m, s in meanings.items())
        why = _MEANT.get(token.lower())
        raise UnitError(
            f"unit '{unit}': '{token}' is ambiguous in case; enter {choices}"
            + (f" ({why})" if why else "")
        )


def _folded(text: str) -> str:
    return _TOKEN.sub(lambda m: _FOLD.get(m.group(0).lower(), m.group(0)), text)


def _readings(unit: str, dimension: str | None) -> list[str]:
    """Spellings to try, in order: as typed (aliases applied), case-folded, and for a
    force-based dimension with 'lb' read as the pound-force."""
    first = _normalise(unit)
    out = [first, _folded(first)]
    if dimension in _FORCE_BASED:
        out += [re.sub(r"\blb[sm]?\b", "lbf", t, flags=re.IGNORECASE) for t in out]
    return list(dict.fromkeys(out))


def parse_unit(unit: str, dimension: str | None = None) -> pint.Unit:
    """Parse a unit string; raise UnitError when pint does not know it.

    With ``dimension``, the first reading of that dimension (see _readings): "PSI" in a
    pressure cell is psi, "lb/in^2" is lbf/in^2."""
    ureg = registry()
    _check_case(unit.strip())
    target = ureg.parse_units(SI_UNITS[dimension]) if dimension else None
    first: pint.Unit | None = None
    for reading in _readings(unit, dimension):
        try:
            parsed = ureg.parse_units(reading)
        except Exception:  # pint raises several types for bad strings
            continue
        if target is None or parsed.dimensionality == target.dimensionality:
            return parsed
        first = first or parsed
    if first is not None:
        return first
    raise UnitError(f"unit '{unit}' is not a unit bopreport knows")


def canonical(unit: str, dimension: str | None = None) -> str:
    """The spelling bopreport read ``unit`` as ("PSI" -> "psi", "lbm/gal" -> "lbm/gal"):
    the text as typed when pint read it so, else the first reading that parsed."""
    _check_case(unit.strip())
    for reading in _readings(unit, dimension):
        try:
            parsed = registry().parse_units(reading)
        except Exception:  # pint raises several types for bad strings
            continue
        if dimension is None or parsed.dimensionality == (
            registry().parse_units(SI_UNITS[dimension]).dimensionality
        ):
            return unit.strip() if reading == _normalise(unit) else reading
    return unit.strip()


def absolute(unit: str) -> tuple[str, float] | None:
    """(gauge unit, atmosphere in it) when ``unit`` is an absolute pressure unit."""
    try:
        return ABSOLUTE.get(str(_folded(_normalise(unit))).strip())
    except UnitError:
        return None


def suggestions(unit: str, dimension: str) -> list[str]:
    """Units of ``dimension`` spelled near ``unit`` (a typo: 'pis', 'bbar'), best first."""
    pool = [*COMMON_UNITS.get(dimension, ()), *(_EXTRA_UNITS.get(dimension, ()))]
    lower = {u.lower(): u for u in pool}
    return [lower[m] for m in difflib.get_close_matches(unit.strip().lower(), lower, 3, 0.6)]


_EXTRA_UNITS: dict[str, tuple[str, ...]] = {
    "pressure": ("psia", "bara", "psig", "barg", "kpsi", "GPa"),
    "length": ("cm", "inch", "feet"),
    "volume": ("gallon", "litre", "mL"),
    "density": ("lbm/gal",),
    "force": ("MN", "kips"),
}


def to_si(value: float, unit: str | None, dimension: str) -> float:
    """Convert ``value`` in ``unit`` to the SI unit of ``dimension``.

    Raises UnitError when the unit is unknown or has another dimension.
    Temperatures convert with their offset (``degC`` -> K); an absolute pressure unit
    (``psia``, ``bara``) to gauge with the atmosphere of ABSOLUTE.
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
    dim = dimension.replace("_", " ")
    try:
        parsed = parse_unit(unit, dimension)
    except UnitError as exc:
        near = suggestions(unit, dimension)
        if near and "ambiguous" not in str(exc):
            raise UnitError(f"{exc}; did you mean {' or '.join(repr(u) for u in near)}?") from None
        raise
    target = ureg.parse_units(SI_UNITS[dimension])
    if parsed.dimensionality != target.dimensionality:
        offered = ", ".join(COMMON_UNITS.get(dimension, ())[:4])
        near = [u for u in suggestions(unit, dimension) if u.lower() != unit.strip().lower()]
        meant = f"; did you mean {' or '.join(repr(u) for u in near)}?" if near else ""
        raise UnitError(f"unit '{unit}' is not a {dim} unit (such as {offered}){meant}")
    if absolute(unit) is not None and len(_TOKEN.findall(_normalise(unit))) != 1:
        raise UnitError(f"unit '{unit}': an absolute pressure unit is read on its own only")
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
    return float(q.to(parse_unit(unit, dimension)).magnitude)


def dimension_of(unit: str) -> str | None:
    """The dimension of SI_UNITS a unit belongs to ('K' -> temperature), or None."""
    for dimension in SI_UNITS:
        if dimension != "dimensionless" and is_unit_of(unit, dimension):
            return dimension
    return None


def is_unit_of(unit: str, dimension: str) -> bool:
    try:
        to_si(1.0, unit, dimension)
    except UnitError:
        return False
    return True


# ----------------------------------------------------------------- display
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
