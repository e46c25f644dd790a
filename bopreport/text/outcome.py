"""How a run ended, in words: one formatter per outcome code of
:func:`bopreport.simulation.diagnostics.outcome` and
:func:`bopreport.simulation.credit.finding`.

With ``display`` None the sentence is results.json's ``scenarios[].message`` (pressures
in MPa with psi beside them, forces in kN, travel in mm: docs/contract.md); with a
display it is the same sentence in the user's units, for the report and the terminal.
"""

from __future__ import annotations

from bopreport.constants import PSI
from bopreport.simulation.findings import Finding
from bopreport.simulation.results import Result
from bopreport.text.numbers import (
    FORCE_UNITS,
    LENGTH_UNITS,
    PRESSURE_UNITS,
    VOLUME_UNITS,
    Display,
    in_unit,
)


def pressure_text(pa: float, d: Display | None = None) -> str:
    """``10.34 MPa (1,500 psi)`` (results.json: the simulation's sentences give psi
    beside MPa), or the pressure in the user's unit to 4 figures."""
    if d is None:
        return f"{pa / 1e6:.2f} MPa ({pa / PSI:,.0f} psi)"
    return in_unit(pa, d.pressure, PRESSURE_UNITS, 4)


def _mpa(pa: float, d: Display | None) -> str:
    """A pressure of a static balance: MPa to 3 places, never '-0.000' (a bank run dry
    reads a hair below 0), or the user's unit to 3 figures."""
    if d is None:
        return f"{round(pa / 1e6, 3) + 0.0:.3f} MPa"
    return in_unit(pa, d.pressure, PRESSURE_UNITS, 3)


def _mpa2(pa: float, d: Display | None) -> str:
    return f"{pa / 1e6:.2f} MPa" if d is None else in_unit(pa, d.pressure, PRESSURE_UNITS, 4)


def _kn(n: float, d: Display | None) -> str:
    return f"{n / 1e3:.1f} kN" if d is None else in_unit(n, d.force, FORCE_UNITS, 4)


def _mm(m: float, d: Display | None, decimals: int = 1) -> str:
    return f"{m * 1e3:.{decimals}f} mm" if d is None else in_unit(m, d.length, LENGTH_UNITS, 3)


def _litres(m3: float, d: Display | None) -> str:
    return f"{m3 * 1e3:.1f} L" if d is None else in_unit(m3, d.volume, VOLUME_UNITS, 3)


def _where(f: Finding, d: Display | None) -> str:
    v = f.values
    return f"at {_mm(v['travel'], d)} of {_mm(v['stroke'], d, 0)}"


def _each(f: Finding) -> str:
    # forces are per operator: with N > 1 each ram must exert them
    n = int(f.values["operators"])
    return f" per operator ({n} operators)" if n > 1 else ""


def _sealed(f: Finding, d: Display | None) -> str:
    return (
        f"closed in {f.t0:.2f} s, sealed at {f.t1:.2f} s (close-chamber pressure "
        f"{pressure_text(f.values['seal_pressure'], d)})"
    )


def _opened(f: Finding, d: Display | None) -> str:
    return f"opened in {f.t0:.2f} s"


def _no_seal(f: Finding, d: Display | None) -> str:
    """Why a closed ram has no seal time, in words with the numbers."""
    v = f.values
    reached, need = pressure_text(v["reached"], d), pressure_text(v["needed"], d)
    if "bank_at_close" in v:
        text = (
            f"no seal time: the bank fell to {pressure_text(v['bank_at_close'], d)} by the "
            f"end of stroke and the close-chamber pressure reached only {reached}; sealing "
            f"needs {need} at the chamber: the bank cannot hold the seal pressure"
        )
    else:
        text = (
            f"no seal time: the close-chamber pressure reached only {reached}; sealing "
            f"needs {need} at the chamber"
        )
    held = v.get("static_at_set_point")
    if held is not None and v["needed"] > held:
        text += f" (the supply holds at most {pressure_text(held, d)} there, at its set point)"
    return f"closed in {f.t0:.2f} s; {text}"


def _cannot_shear(f: Finding, d: Display | None) -> str:
    v = f.values
    other = v["resisting"]
    return (
        f"cannot shear: needs {_kn(v['peak_shear'] + other, d)}{_each(f)} "
        f"(peak shear {_kn(v['peak_shear'], d)}"
        f" plus {_kn(other, d)} friction, well and back-pressure), can give "
        f"{_kn(v['available'], d)} at the regulator pressure {_mpa2(v['supply'], d)}; the "
        f"ram stopped {_where(f, d)}; shearing needs at least {_mpa2(v['required'], d)} at "
        "the regulator"
    )


def _does_not_move(f: Finding, d: Display | None) -> str:
    v = f.values
    text = (
        f"does not {f.where}: the ram stopped {_where(f, d)}. Moving it needs "
        f"{_kn(v['resisting'], d)}{_each(f)} against break-away friction, well pressure "
        f"and back-pressure, {_mpa(v['required'], d)} at the regulator (quasi-static, "
        f"thesis eq. 48); the supply gives {_mpa(v['supply'], d)}, short by "
        f"{_mpa(v['required'] - v['supply'], d)} "
        f"({_kn(v['resisting'] - v['available'], d)})"
    )
    if "bank" in v:
        how = (
            f"it has delivered all {_litres(v['usable'], d)} it holds above its precharge"
            if v["drawn"] >= v["usable"]
            else f"after delivering {_litres(v['drawn'], d)}"
        )
        text += f"; the bank has run down to {_mpa(v['bank'], d)}: {how}"
    return text


def _too_slow(f: Finding, d: Display | None) -> str:
    v = f.values
    verb = "closed" if f.where == "close" else "opened"
    speed = f"{v['speed'] * 1e3:.2f} mm/s" if d is None else _speed(v["speed"], d)
    return (
        f"not {verb} within {f.t1:.0f} s: the ram reached {_where(f, d)}, moving at "
        f"{speed}; the static force suffices ({_kn(v['available'], d)} against "
        f"{_kn(v['resisting'], d)}) but the travel is too slow"
    )


def _speed(m_s: float, d: Display) -> str:
    unit = d.length
    return f"{in_unit(m_s, unit, LENGTH_UNITS, 3)}/s"


def _shear_surge(f: Finding, d: Display | None) -> str:
    """A shear the quasi-static pressure does not hold (simulation.credit)."""
    v = f.values
    if v["surge"] > 0.0:
        how = f"sheared only by a transient surge of {pressure_text(v['surge'], d)} above the"
    else:
        how = "sheared only by the momentum of the moving ram and fluid, not by the"
    sim = f"closed in {f.t0:.2f} s"
    if f.t1 is not None:
        sim += f", sealed at {f.t1:.2f} s"
    credited = v["credited"] > 0.0
    verdict = (
        "credited only because Solver.credit_dynamic_shear = yes" if credited else "not credited"
    )
    why = (
        f"{how} quasi-static chamber pressure; {verdict}: during the shear the supply "
        f"({pressure_text(v['supply'], d)} at the regulator) holds "
        f"{pressure_text(v['available'], d)} at the close chamber, the peak shear force "
        f"with friction, well and back pressure needs {pressure_text(v['needed'], d)} "
        f"there, short by {pressure_text(v['shortfall'], d)}; shearing without the surge "
        f"needs {pressure_text(v['required'], d)} at the regulator"
    )
    if credited:
        return f"{sim} (research option): {why}"
    return f"{why}. The simulation, carried through by the surge, {sim}"


OUTCOMES = {
    "run_sealed": _sealed,
    "run_opened": _opened,
    "run_no_seal": _no_seal,
    "run_cannot_shear": _cannot_shear,
    "run_does_not_move": _does_not_move,
    "run_too_slow": _too_slow,
    "shear_surge": _shear_surge,
}


def message(result: Result, display: Display | None = None) -> str:
    """The run's outcome in words: results.json ``scenarios[].message`` when ``display``
    is None, else in the user's units."""
    f = result.outcome
    return OUTCOMES[f.code](f, display)
