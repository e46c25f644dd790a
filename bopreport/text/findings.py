"""A :class:`~bopreport.simulation.findings.Finding` in words: one formatter per code.

``sentence(f)`` is the SI text results.json carries (docs/contract.md: pressures in kPa
and MPa as the simulation states them); ``sentence(f, display)`` is the same sentence in
the user's units (``display.pressure``, ``.length``, ``.volume``), for the report and
the terminal. Both come from one formatter per code, so they cannot say different things.
"""

from __future__ import annotations

from collections.abc import Callable

from bopreport.constants import P_ATM, PSI, US_GAL
from bopreport.outcome.stack import SequenceStepResult
from bopreport.simulation.findings import Finding, Quantity, Reason
from bopreport.text.numbers import (
    CELSIUS,
    LENGTH_UNITS,
    PRESSURE_UNITS,
    VOLUME_UNITS,
    Display,
    in_unit,
)
from bopreport.text.outcome import OUTCOMES
from bopreport.units import quantity_text

Formatter = Callable[[Finding, "Display | None"], str]


def _time(t: float) -> str:
    return f"{t:.2f}"


def _volume(m3: float, d: Display | None) -> str:
    return f"{m3 * 1e3:.3f} L" if d is None else in_unit(m3, d.volume, VOLUME_UNITS, 4)


def _volume_1(m3: float, d: Display | None) -> str:
    return f"{m3 * 1e3:.1f} L" if d is None else in_unit(m3, d.volume, VOLUME_UNITS, 3)


def _diameter(m: float, d: Display | None) -> str:
    return f"{m * 1e3:.1f} mm" if d is None else in_unit(m, d.length, LENGTH_UNITS, 3)


def _mpa(pa: float, d: Display | None) -> str:
    return f"{pa / 1e6:.2f} MPa" if d is None else in_unit(pa, d.pressure, PRESSURE_UNITS, 4)


def _volume_check(f: Finding, d: Display | None) -> str:
    v = f.values
    return (
        f"volume check: {_volume(v['delivered'], d)} delivered to the chamber against "
        f"{_volume(v['expected'], d)} swept plus compression ({v['error']:+.2%} of A S)"
    )


def _cavitation(f: Finding, d: Display | None) -> str:
    return "cavitation: " + cavitation_body(f, d)


def cavitation_body(f: Finding, d: Display | None, explained: bool = True) -> str:
    """The cavitation sentence after its ``cavitation: `` head; with ``explained`` False,
    the explanation (air and vapour, the entrained-air model) is said to be as above."""
    v = f.values
    air = v["air"]
    held = (
        f"the entrained-air model (free air {air:.2g} of the liquid volume at "
        "atmospheric pressure) keeps it above vacuum"
        if air > 0.0
        else "with no entrained air (Fluid.entrained_air_fraction = 0) the "
        "model lets it fall below vacuum, which is not physical"
    )
    t0, t1 = _time(f.t0 or 0.0), _time(f.t1 or 0.0)
    low_abs = v["lowest"] + P_ATM
    if d is None:  # results.json: kPa absolute, MPa gauge
        limit = f"{v['limit_absolute'] / 1e3:.0f} kPa"
        low = f"{low_abs / 1e3:.1f} kPa"
        gauge = f"{v['lowest'] / 1e6:+.3f} MPa"
        when = f"between t = {t0} s and {t1} s"
    else:  # a pressure near vacuum: 3 figures in the user's unit
        limit = in_unit(v["limit_absolute"], d.pressure, PRESSURE_UNITS, 3)
        low = in_unit(low_abs, d.pressure, PRESSURE_UNITS, 3)
        gauge = in_unit(v["lowest"], d.pressure, PRESSURE_UNITS, 3)
        when = f"at t = {t0} s" if t0 == t1 else f"between t = {t0} s and {t1} s"
    at = f"at t = {_time(v['t_lowest'])} s"
    why = f"air and vapour come out of the fluid there; {held}" if explained else ""
    return (
        f"the {f.where} fell below {limit} absolute {when}, to {low} absolute "
        f"({gauge} gauge) {at}: {why}"
        if explained
        else f"the {f.where} fell below {limit} absolute {when}, to {low} absolute "
        f"({gauge} gauge) {at} (air and vapour: as above)"
    )


def _line(f: Finding, d: Display | None) -> str:
    """``close line (hose, pipe, ID 25.4 mm)``: the line, its segments and their bore."""
    return f"{f.where} ({', '.join(f.parts)}, ID {_diameter(f.values['diameter'], d)})"


def _roughness(f: Finding, d: Display | None) -> str:
    v = f.values
    return (
        f"friction factor: relative roughness {v['relative_roughness']:.3g} in the "
        f"{_line(f, d)} is beyond the Colebrook/Moody range 0..{v['range_high']:g}"
    )


def _reynolds_high(f: Finding, d: Display | None) -> str:
    v = f.values
    return (
        f"friction factor: Re up to {v['reynolds']:.3g} in the {_line(f, d)} is beyond the "
        f"Colebrook range {v['range_low']:.0e}..{v['range_high']:.0e}"
    )


def _transitional(f: Finding, d: Display | None) -> str:
    return (
        f"friction factor: peak Re {f.values['reynolds']:.0f} in the {_line(f, d)} is "
        "transitional (2000..4000); the factor there is a smooth interpolation between "
        "64/Re and Colebrook"
    )


def _drag(f: Finding, d: Display | None) -> str:
    v = f.values
    return (
        f"ram drag: Re up to {v['reynolds']:.3g}, beyond the Haider-Levenspiel range "
        f"Re <= {v['range_high']:.0e}"
    )


def _bank_emptied(f: Finding, d: Display | None) -> str:
    v = f.values
    return (
        f"accumulator bank emptied: {_volume_1(v['asked'], d)} asked of the "
        f"{_volume_1(v['stored'], d)} of control fluid (liquid) it held at charge pressure"
    )


def _bank_below_mop(f: Finding, d: Display | None) -> str:
    v = f.values
    return (
        f"accumulator bank fell to {_mpa(v['lowest'], d)}, below the minimum "
        f"operating pressure {_mpa(v['minimum_operating'], d)}"
    )


def _lugre(f: Finding, d: Display | None) -> str:
    # the bristle deflection is a micro-scale length: mm in every unit system, as the
    # thesis states its range (0-40 um)
    return (
        f"LuGre: bristle deflection at break-away F_s/sigma0 = "
        f"{f.values['deflection'] * 1e3:.1f} mm, far above the micro-scale the model "
        "describes (thesis: 0-40 um); sigma0 is probably too low for this force"
    )


def _regulator_choked(f: Finding, d: Display | None) -> str:
    v = f.values
    return (
        f"regulator: the orifice loss of its cv reached {_mpa(v['drop'], d)} with the bank at "
        f"{_mpa(v['inlet'], d)}, beyond the non-choked range F_L^2 (p_1 abs) with F_L = "
        f"{v['fl']:g} (ISA-75.01.01): the flow is choked there and the orifice law passes "
        "more than the valve does (the close is then faster than the regulator allows)"
    )


def _psi_or(pa: float, d: Display | None) -> str:
    """A pressure as results.json's compliance sentences give it (``1,350 psi``), or in
    the user's unit (4 figures)."""
    return f"{pa / PSI:,.0f} psi" if d is None else in_unit(pa, d.pressure, PRESSURE_UNITS, 4)


def _seal_assumed(f: Finding, d: Display | None) -> str:
    v = f.values
    p = v["pressure"]
    shown = f"{_psi_or(p, d)} ({p / 1e6:.3g} MPa)" if d is None else _psi_or(p, d)
    vent = ""
    if v["sea_at_vent"] > 0:
        vent = (
            f" ({_psi_or(v['sea_at_vent'], d)} sea at the vent + {_psi_or(v['reference_base'], d)})"
        )
    short = ""
    if v["static_at_set_point"] < p:
        short = (
            f"; this set point holds at most {_psi_or(v['static_at_set_point'], d)} there, "
            "so no run can seal"
        )
    return (
        f"seal-off is ASSUMED at {shown} at the close chamber: no OEM MOPFLPS "
        f"(Supply.mopflps) or Supply.seal_pressure is given, so the vent pressure plus "
        f"{v['fraction']:.0%} of the static close-chamber pressure above it at a reference "
        f"set point of {_psi_or(v['reference'], d)}{vent} is used, whatever the regulator"
        f"{short}; enter the ram's MOPFLPS from the OEM data sheet (seal-off at MOPFLPS + "
        "well pressure / closing ratio)"
    )


# No standard found gives a minimum operator rating to assume (compliance.operator): a
# blank rating is not checked, and the sentence says where the number comes from
OPERATOR_NOT_CHECKED = (
    "not checked: give the operator's rated pressure (Cylinder.operator_rated_pressure) "
    "from the OEM data sheet; no standard sets one to assume (API Spec 16A tests the "
    "operating chamber at 1.5 x the rating the manufacturer states)"
)


def _operator_peak(f: Finding, d: Display | None) -> str:
    v = f.values
    peak, ambient = v["peak"], v["ambient"]
    above = f" ({_psi_or(peak - ambient, d)} above the sea at the BOP)" if ambient else ""
    head = (
        f"peak close-chamber pressure {_psi_or(peak, d)}{above} in {f.where} at "
        f"t = {_time(f.t0 or 0.0)} s"
    )
    rated = v.get("rated")
    face = ""
    if "face_peak" in v:
        where = f" in {f.parts[0]}" if f.parts and f.parts[0] != f.where else ""
        face = (
            f"; at the piston face the end-stop water hammer reaches "
            f"{_psi_or(v['face_peak'], d)}{where} at t = {_time(v['face_time'])} s (the "
            "lumped face impedance's estimate of a transient the chamber does not hold"
        )
        if rated is not None and v["face_peak"] - ambient > rated:
            face += (
                ": above the rating; confirm with the OEM that the operator is rated for "
                "it, or run Solver.line_segments to resolve the wave"
            )
        face += ")"
    if rated is None:  # what to do first: a terminal cuts a long line at its end
        return f"{head}; {OPERATOR_NOT_CHECKED}{face}"
    passed = peak - ambient <= rated
    return (
        f"{head}, {'within' if passed else 'above'} the rated operator pressure "
        f"{_psi_or(rated, d)}{face}"
    )


def _accumulator(f: Finding, d: Display | None) -> str:
    """The bank check (compliance.accumulator): the pressure left after the function's
    volume against the required one, or the bank emptying first."""
    v = f.values

    def vol(m3: float) -> str:
        return f"{m3 * 1e3:.4g} L" if d is None else in_unit(m3, d.volume, VOLUME_UNITS, 4)

    def pres(pa: float) -> str:
        return f"{pa / PSI:.0f} psi" if d is None else in_unit(pa, d.pressure, PRESSURE_UNITS, 4)

    if "after" not in v:
        return (
            f"the bank empties: it stores {vol(v['stored'])} of control fluid (liquid) at "
            f"charge, the function needs {vol(v['required'])}"
        )
    word = "at or above" if v["passed"] > 0.0 else "below"
    why = f", {f.parts[0]}" if f.parts else ""
    return (
        f"{f.where}: {pres(v['after'])} left after {vol(v['required'])}, {word} the "
        f"required {pres(v['required_pressure'])}{why} (usable {vol(v['usable'])})"
    )


def _step(f: Finding, d: Display | None) -> str:
    """A sequence step (studies.sequences): what it reached, the bank before and after
    it, and for a close that did not seal what it needed. results.json's pressures are
    psi (5 figures), as the Sequences sheet's are entered."""
    v = f.values

    def pres(pa: float) -> str:
        if d is None:
            return quantity_text(pa, "psi", "pressure", 5)
        return in_unit(pa, d.pressure, PRESSURE_UNITS, 4)

    bank_name, regulator = f.parts
    bank = (
        f"bank '{bank_name}' at {pres(v['before'])} before the step and {pres(v['after'])} "
        "at its end"
    )
    duration = v["duration"]
    if f.code == "step_reached":
        word = "sealed" if f.where == "close" else "opened"
        return f"{word} {duration:.2f} s after its command; {bank}"
    if f.code == "step_not_opened":
        return f"did not open within {duration:.3g} s: {bank}"
    how = {
        "step_surge": "reached full stroke only by a transient surge, not credited",
        "step_no_seal": "closed but did not seal",
        "step_stalled": "stalled short of closed",
    }.get(f.code, f"did not close within {duration:.3g} s")
    feeding = (
        f"regulator '{regulator}' set at {pres(v['set_point'])}"
        + ("" if "cv" not in v else f", cv {v['cv']:g}")
        if regulator
        else "fed directly by the bank"
    )
    need = ""
    if f.code == "step_surge":
        need = (
            f"; shearing needs {pres(v['needed'])} at the close chamber at rest, the supply "
            f"held {pres(v['held'])} there"
        )
    elif "seal" in v:
        need = f"; sealing needs {pres(v['seal'])} at the close chamber"
    return f"{how}: {bank} ({feeding}){need}"


SENTENCES: dict[str, Formatter] = {
    "volume_check": _volume_check,
    "cavitation": _cavitation,
    "friction_roughness": _roughness,
    "friction_reynolds_high": _reynolds_high,
    "friction_transitional": _transitional,
    "drag_reynolds": _drag,
    "bank_emptied": _bank_emptied,
    "bank_below_mop": _bank_below_mop,
    "lugre_deflection": _lugre,
    "regulator_choked": _regulator_choked,
    "seal_assumed": _seal_assumed,
    "operator_peak": _operator_peak,
    "accumulator_check": _accumulator,
    "step_reached": _step,
    "step_not_opened": _step,
    "step_surge": _step,
    "step_no_seal": _step,
    "step_stalled": _step,
    "step_timeout": _step,
    **OUTCOMES,  # how a run ended (text.outcome)
}


def sentence(f: Finding, display: Display | None = None) -> str:
    """The finding in words: SI (results.json) when ``display`` is None, else in its units."""
    return SENTENCES[f.code](f, display)


def quantity_words(q: Quantity, display: Display | None = None) -> str:
    """A composed sentence's number: as results.json says it (``1500 psig``, ``4 degC``),
    or in the reader's pressure unit (4 figures) and with the degree sign."""
    if q.kind == "degC":
        return f"{q.value - 273.15:.0f} {'degC' if display is None else CELSIUS}"
    if q.kind == "gal":
        if display is None:
            return f"{q.value / US_GAL:.1f} gal"
        return in_unit(q.value, display.volume, VOLUME_UNITS, 4)
    if display is None:
        return f"{q.value / PSI:.0f} {q.kind}"
    shown = in_unit(q.value, display.pressure, PRESSURE_UNITS, 4)
    # a gauge pressure keeps its mark where the unit has one (psig); bar and MPa are
    # gauge throughout the report
    return shown + "g" if q.kind == "psig" and display.pressure == "psi" else shown


def reason_text(parts: Reason, display: Display | None = None) -> str:
    """A composed sentence (a verdict's reason, a sizing note) in words: SI
    (results.json) when ``display`` is None, else its records and quantities in the
    reader's units."""
    return "".join(
        p
        if isinstance(p, str)
        else quantity_words(p, display)
        if isinstance(p, Quantity)
        else sentence(p, display)
        for p in parts
    )


def step_text(s: SequenceStepResult, display: Display | None = None) -> str:
    """A sequence step's outcome: results.json's ``message`` when ``display`` is None."""
    return s.message if s.finding is None else sentence(s.finding, display)


def step_failure(s: SequenceStepResult, display: Display | None = None) -> str:
    """Why a sequence failed: its first failed step and that step's outcome."""
    return f"step '{s.step}' ({s.function}) failed: {step_text(s, display)}"
