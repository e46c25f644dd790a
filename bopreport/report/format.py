"""Numbers, units and times as the report prints them; scenario names and order.

One unit system per report (:class:`UnitPrefs`): oilfield (psi, in, ft for pipe runs,
US gal, gpm, lbf) or SI (bar, MPa or kPa as entered; mm, m for pipe runs, L, L/min, kN),
in the text, the tables and the figure axes alike (:func:`axis_unit`). The system is
``Project.units``, or when it is blank the one of the pressure unit entered
(:func:`report_prefs`). The other system's figure is written beside a value only where
the contract asks for it (the command line's answers: ``UnitPrefs.beside``). Times are
given to 3 significant figures, pressures to 4. Every function raises ValueError on a
non-finite number, so a NaN fails the report instead of printing as text.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import datetime as _dt
import math
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

from bopreport.constants import BAR, FOOT, INCH, LBF, PSI, US_GAL
from bopreport.simulation.scenarios import SCENARIOS
from bopreport.text.numbers import (
    CELSIUS as CELSIUS,  # re-exported: the report's one degree sign
)
from bopreport.text.numbers import (
    FORCE_UNITS,
    LENGTH_UNITS,
    PRESSURE_UNITS,
    fmt_sig,
)
from bopreport.text.numbers import (
    fmt_time as fmt_time,  # re-exported: the report formats times with it
)

DASH = "\u2014"  # shown where a value does not exist
SECONDARY_MARK = "\u2020"  # dagger beside a limit from a secondary source

# scenario id -> (label in titles, short form in the checks table)
_SCENARIO_LABELS = {
    "scenario_1": ("Scenario 1", "1"),
    "scenario_2": ("Scenario 2", "2"),
    "opening": ("Opening", "open"),
}


def fmt_limit(seconds: float) -> str:
    """A limit as the standard writes it: ``30 s``, ``45 s`` (shortest exact form)."""
    if not math.isfinite(seconds):
        raise ValueError(f"cannot format {seconds!r} as a limit")
    return f"{seconds:g} s"


def fmt_datetime(iso: str) -> str:
    """An ISO 8601 date-time as ``2026-12-12 10:00`` (with its UTC offset when given)."""
    if not iso:
        return ""
    try:
        when = _dt.datetime.fromisoformat(iso)
    except ValueError:
        return iso
    text = when.strftime("%Y-%m-%d %H:%M")
    offset = when.strftime("%z")
    if offset:
        text += " UTC" if offset == "+0000" else f" UTC{offset[:3]}:{offset[3:]}"
    return text


# ----------------------------------------------------------------- the user's units
# each quantity in the unit the user entered, the other field unit beside it.
# The report and the CLI set the preference once (:func:`user_units`) from the workbook;
# the formatters below read it, so a table, a caption and a message agree.

# the unit tables and fmt_sig are the text package's, shared with the finding sentences


@dataclass(frozen=True)
class UnitPrefs:
    """The unit each kind of quantity is shown in (one system: see :func:`prefs_for`);
    ``beside``: the other system's figure in brackets after it (the command line)."""

    pressure: str = "bar"  # bar | psi | MPa | kPa
    length: str = "mm"  # mm | in
    volume: str = "L"  # L | gal
    force: str = "kN"  # kN | lbf | klbf
    beside: bool = False

    @property
    def field(self) -> bool:
        """True when the user works in US field units (psi)."""
        return self.pressure == "psi"

    @property
    def system(self) -> str:
        """``oilfield`` or ``SI``."""
        return "oilfield" if self.field else "SI"


_SI_FIRST = UnitPrefs()
_PREFS: contextvars.ContextVar[UnitPrefs | None] = contextvars.ContextVar(
    "bopreport_unit_prefs", default=None
)


def prefs() -> UnitPrefs:
    """The unit preference in force (SI-first unless :func:`user_units` set another)."""
    return _PREFS.get() or _SI_FIRST


@contextlib.contextmanager
def user_units(p: UnitPrefs) -> Iterator[UnitPrefs]:
    """Format every quantity inside the block in ``p``'s units."""
    token = _PREFS.set(p)
    try:
        yield p
    finally:
        _PREFS.reset(token)


_UNIT_ALIASES = {
    "psi": ("pressure", "psi"),
    "psig": ("pressure", "psi"),
    "ksi": ("pressure", "psi"),
    "bar": ("pressure", "bar"),
    "barg": ("pressure", "bar"),
    "mpa": ("pressure", "MPa"),
    "kpa": ("pressure", "kPa"),
    "pa": ("pressure", "MPa"),
    "in": ("length", "in"),
    "inch": ("length", "in"),
    '"': ("length", "in"),
    "ft": ("length", "in"),
    "mm": ("length", "mm"),
    "cm": ("length", "mm"),
    "m": ("length", "mm"),
    "gal": ("volume", "gal"),
    "gal (us)": ("volume", "gal"),
    "bbl": ("volume", "gal"),
    "l": ("volume", "L"),
    "m^3": ("volume", "L"),
    "kn": ("force", "kN"),
    "n": ("force", "kN"),
    "lbf": ("force", "lbf"),
    "klbf": ("force", "klbf"),
}


def prefs_from_units(entered: dict[str, str]) -> UnitPrefs:
    """The preference from units as entered, ``{"pressure": "psi", "length": "in", ...}``
    given per kind by the caller (the first key of each kind the user filled in).

    A kind the user never entered follows the pressure: US field units with psi, SI else.
    """
    chosen: dict[str, str] = {}
    for kind, unit in entered.items():
        hit = _UNIT_ALIASES.get(unit.strip().lower())
        if hit is not None and hit[0] == kind:
            chosen[kind] = hit[1]
    field_units = chosen.get("pressure") == "psi"
    return UnitPrefs(
        pressure=chosen.get("pressure", "bar"),
        length=chosen.get("length", "in" if field_units else "mm"),
        volume=chosen.get("volume", "gal" if field_units else "L"),
        force=chosen.get("force", "lbf" if field_units else "kN"),
    )


UNIT_SYSTEMS = ("oilfield", "SI")  # Project.units (blank: as entered)
# the key whose unit, as entered, sets each kind's unit (the first one filled in)
_UNIT_KEYS = {
    "pressure": ("Supply.regulator_pressure", "Project.rated_working_pressure"),
    "length": ("Cylinder.piston_diameter", "Cylinder.stroke", "DrillPipe.outer_diameter"),
    "volume": ("Supply.bottle_volume", "Cylinder.dead_volume_close"),
    "force": ("Friction.coulomb_force", "DrillPipe.shear_force"),
}


def report_prefs(loaded: Any, beside: bool = False) -> UnitPrefs:
    """The report's unit system for a loaded workbook (``bopreport.inputs.LoadedWorkbook``):
    ``Project.units`` when given, else the system of the units entered (blank cells do
    not count); ``beside`` as :class:`UnitPrefs`."""
    units = {
        f"{sheet.name}.{row.key}": row.unit
        for sheet in getattr(loaded, "echo", ())  # a stand-in workbook may have none
        for row in sheet.rows
        if row.entered != "" and row.unit
    }
    entered = {}
    for kind, keys in _UNIT_KEYS.items():
        for key in keys:
            if key in units:
                entered[kind] = units[key]
                break
    project = getattr(getattr(loaded, "parameters", None), "project", None)
    system = getattr(project, "units", "") or ""
    return dataclasses.replace(prefs_for(system, entered), beside=beside)


def prefs_for(system: str, entered: dict[str, str] | None = None) -> UnitPrefs:
    """One unit system for the whole report: ``oilfield`` (psi, in, gal, lbf) or ``SI``
    (bar, mm, L, kN), or ``""``/``as_entered``: the system of the pressure unit entered
    (psi: oilfield, else SI), so that a workbook mixing systems still gets one.

    Within the system a unit the user entered is kept where it belongs to it (MPa or
    kPa rather than bar, klbf rather than lbf); one of the other system is not.
    """
    chosen = prefs_from_units(entered or {})
    if system not in UNIT_SYSTEMS:  # as entered: the pressure decides
        system = "oilfield" if chosen.pressure == "psi" else "SI"
    if system == "oilfield":
        force = chosen.force if chosen.force in ("lbf", "klbf") else "lbf"
        return UnitPrefs(pressure="psi", length="in", volume="gal", force=force)
    pressure = chosen.pressure if chosen.pressure in ("bar", "MPa", "kPa") else "bar"
    return UnitPrefs(pressure=pressure, length="mm", volume="L", force="kN")


def axis_unit(kind: str) -> tuple[str, float]:
    """(unit label, SI value of one unit) of a figure axis of ``kind`` in the report's
    system: pressure, length, velocity, flow, force, volume or run (a pipe run)."""
    p = prefs()
    field = p.field
    if kind == "pressure":
        return p.pressure, PRESSURE_UNITS[p.pressure]
    if kind == "length":
        return ("in", INCH) if field else ("mm", 1.0e-3)
    if kind == "velocity":
        return ("in/s", INCH) if field else ("mm/s", 1.0e-3)
    if kind == "flow":
        return ("gpm", US_GAL / 60.0) if field else ("L/min", 1.0e-3 / 60.0)
    if kind == "force":
        # an axis of several hundred thousand lbf reads better in klbf (the same system)
        return ("klbf", 1.0e3 * LBF) if field else ("kN", 1.0e3)
    if kind == "volume":
        return ("gal", US_GAL) if field else ("L", 1.0e-3)
    if kind == "run":
        return ("ft", FOOT) if field else ("m", 1.0)
    raise ValueError(f"no display unit for {kind!r}")


def fmt_run(m: float) -> str:
    """A pipe run in the report's system, 3 figures: ``1660 ft`` or ``505 m``."""
    if not math.isfinite(m):
        raise ValueError(f"cannot format {m!r} as a length")
    unit, k = axis_unit("run")
    return f"{fmt_sig(m / k, 3)} {unit}"


def _in_unit(si: float, unit: str, table: dict[str, float], sig: int) -> str:
    value = si / table[unit]
    if abs(value) >= 1.0e4:  # to ``sig`` figures with thousands separators: 490,000 lbf
        digits = math.floor(math.log10(abs(value))) + 1 - sig
        return f"{round(value, -digits) if digits > 0 else value:,.0f} {unit}"
    return f"{fmt_sig(value, sig)} {unit}"


def _pair(si: float, first: str, other: str, table: dict[str, float], sig: int) -> str:
    if not prefs().beside:
        return _in_unit(si, first, table, sig)
    return f"{_in_unit(si, first, table, sig)} ({_in_unit(si, other, table, sig)})"


def fmt_p(pa: float) -> str:
    """A pressure in the user's unit alone: ``1500 psi`` (no second unit), for prose."""
    if not math.isfinite(pa):
        raise ValueError(f"cannot format {pa!r} as a pressure")
    return _in_unit(pa, prefs().pressure, PRESSURE_UNITS, 4)


def fmt_length(m: float) -> str:
    """A length in the user's unit (the other beside it on the command line:
    ``5.46 in (138.8 mm)``)."""
    if not math.isfinite(m):
        raise ValueError(f"cannot format {m!r} as a length")
    first = prefs().length
    return _pair(m, first, "mm" if first == "in" else "in", LENGTH_UNITS, 4)


def fmt_len(m: float, sig: int = 4) -> str:
    """A length in the user's unit alone: ``5.46 in``."""
    if not math.isfinite(m):
        raise ValueError(f"cannot format {m!r} as a length")
    return _in_unit(m, prefs().length, LENGTH_UNITS, sig)


def fmt_bore(m: float) -> str:
    """A nominal bore or pipe size the way the field writes it: ``13-5/8 in`` when the
    size is a whole number of sixteenths of an inch, else :func:`fmt_length`."""
    inches = m / INCH
    sixteenths = round(inches * 16.0)
    if sixteenths > 0 and abs(inches * 16.0 - sixteenths) < 1.0e-6:
        whole, frac = divmod(sixteenths, 16)
        text = str(whole) if whole else ""
        if frac:
            num, den = frac, 16
            while num % 2 == 0:
                num, den = num // 2, den // 2
            text = f"{text}-{num}/{den}" if text else f"{num}/{den}"
        # a nominal size is named in inches in either system (its name, not a length);
        # an SI report gives its millimetres beside it
        if prefs().field and not prefs().beside:
            return f"{text} in"
        return f"{text} in ({fmt_sig(m * 1e3, 4)} mm)"
    return fmt_length(m)


def fmt_bar(pa: float) -> str:
    """A pressure in bar, 4 significant figures: ``103.4 bar``; below 1 mbar ``< 0.001 bar``."""
    if 0.0 < abs(pa / BAR) < 1.0e-3:
        return "< 0.001 bar" if pa > 0 else "> -0.001 bar"
    return f"{fmt_sig(pa / BAR, 4)} bar"


def fmt_psi(pa: float) -> str:
    """A pressure in psi, 4 significant figures, never in exponent form: ``1500 psi``."""
    psi = pa / PSI
    if 0.0 < abs(psi) < 1.0e-3:
        return "< 0.001 psi" if psi > 0 else "> -0.001 psi"
    return f"{fmt_sig(psi, 4) if abs(psi) < 1.0e4 else f'{psi:,.0f}'} psi"


def fmt_pressure(pa: float) -> str:
    """A pressure in the report's unit, ``1500 psi``; with ``UnitPrefs.beside`` the other
    field unit beside it: ``103.4 bar (1500 psi)`` or ``1500 psi (103.4 bar)``."""
    unit = prefs().pressure
    if not prefs().beside:
        if unit == "psi":
            return fmt_psi(pa)
        if unit == "bar":
            return fmt_bar(pa)
        return fmt_p(pa)
    if unit == "psi":
        return f"{fmt_psi(pa)} ({fmt_bar(pa)})"
    if unit == "bar":
        return f"{fmt_bar(pa)} ({fmt_psi(pa)})"
    if not math.isfinite(pa):
        raise ValueError(f"cannot format {pa!r} as a pressure")
    return f"{_in_unit(pa, unit, PRESSURE_UNITS, 4)} ({fmt_psi(pa)})"


def fmt_percent(fraction: float) -> str:
    """A fraction as a percentage to one decimal: ``75.9 %`` (negative when short)."""
    return f"{fraction * 100.0:.1f} %"


def fmt_force(newton: float) -> str:
    """A force in the user's unit, 3 significant figures: ``731 kN`` or ``164,000 lbf``."""
    if not math.isfinite(newton):
        raise ValueError(f"cannot format {newton!r} as a force")
    return _in_unit(newton, prefs().force, FORCE_UNITS, 3)


def fmt_force_pair(newton: float) -> str:
    """A force in the user's unit (the other beside it on the command line:
    ``1960 kN (441,000 lbf)``)."""
    first = prefs().force
    if not prefs().beside:
        return fmt_force(newton)
    other = "kN" if first in ("lbf", "klbf") else "lbf"
    return f"{fmt_force(newton)} ({_in_unit(newton, other, FORCE_UNITS, 3)})"


def fmt_volume(m3: float) -> str:
    """A volume in the user's unit, ``35.3 L`` or ``9.33 gal`` (the other beside it on
    the command line: ``9.33 gal (35.3 L)``)."""
    if not math.isfinite(m3):
        raise ValueError(f"cannot format {m3!r} as a volume")
    litres, gal = fmt_sig(m3 * 1.0e3, 3), fmt_sig(m3 / US_GAL, 3)
    beside = prefs().beside
    if prefs().volume == "gal":
        return f"{gal} gal ({litres} L)" if beside else f"{gal} gal"
    return f"{litres} L ({gal} gal)" if beside else f"{litres} L"


def volume_unit() -> str:
    """The unit :func:`fmt_volume` gives a volume in, for a column headed with it: ``gal``."""
    return "gal" if prefs().volume == "gal" else "L"


def fmt_volume_number(m3: float) -> str:
    """A volume in :func:`volume_unit` without the unit, for a column headed with it:
    ``9.33`` (the figures of :func:`fmt_volume`)."""
    if not math.isfinite(m3):
        raise ValueError(f"cannot format {m3!r} as a volume")
    return fmt_sig(m3 / US_GAL, 3) if volume_unit() == "gal" else fmt_sig(m3 * 1.0e3, 3)


def fmt_seconds(seconds: float) -> str:
    """A time in s without the unit, for a column headed [s]: ``7.18`` (the figures of
    :func:`fmt_time`)."""
    return fmt_time(seconds).removesuffix(" s")


def fmt_flow(m3_s: float) -> str:
    """A flow in L/min, or US gpm for a report in oilfield units (L/min beside it on the
    command line), 3 significant figures."""
    lpm = f"{fmt_sig(m3_s * 6.0e4, 3)} L/min"
    if prefs().volume == "gal":
        gpm = f"{fmt_sig(m3_s * 60.0 / US_GAL, 3)} gpm"
        return f"{gpm} ({lpm})" if prefs().beside else gpm
    return lpm


def plural(n: int, word: str, many: str | None = None) -> str:
    """``1 simulation``, ``9 simulations``."""
    return f"{n} {word if n == 1 else (many or word + 's')}"


def or_dash(value: float | None, fmt: Callable[[float], str]) -> str:
    """``fmt(value)``, or a dash where the value does not exist."""
    return DASH if value is None else fmt(value)


def text_or_dash(value: str) -> str:
    """Text as entered, or a dash where it is blank."""
    return value if value.strip() else DASH


def scenario_title(scenario_id: str) -> str:
    """``Scenario 1: close, no pipe in the bore (free ram)``."""
    sc = SCENARIOS.get(scenario_id)
    label = _SCENARIO_LABELS.get(scenario_id, (scenario_id,))[0]
    return f"{label}: {sc.description}" if sc else label


def scenario_short(scenario_id: str) -> str:
    """``1``, ``2``, ``open``: the scenario column of the checks table."""
    return _SCENARIO_LABELS.get(scenario_id, (scenario_id, scenario_id))[1]


def scenario_order(ids: Iterable[str]) -> list[str]:
    """Scenario ids in report order: the known scenarios first, in their order, then the rest."""
    ids = list(ids)
    return [s for s in SCENARIOS if s in ids] + [s for s in ids if s not in SCENARIOS]


def simulated_name(name: str, simulated: bool) -> str:
    """A Functions-sheet row's name, marked when it is the simulated function; once, when
    the workbook's own name already says it (the surface example's 'Pipe rams 5 in
    (simulated)')."""
    if not simulated or name.rstrip().lower().endswith("(simulated)"):
        return name
    return f"{name} (simulated)"
