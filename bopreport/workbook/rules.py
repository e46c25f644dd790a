"""Cross-key rules: physical sanity across the values of a workbook.

Each rule is a small function of the values read (a :class:`Context`) returning its
issues; :data:`RULES` runs them in order. A message names both values, in the units the
user entered, and the cell of the second (the issue itself carries the first's cell).
They run even when single cells failed: they use only the values that converted and
skip what was already reported, so every problem shows in one pass.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable
from typing import Any

from bopreport import parameters as P
from bopreport.constants import INCH, LB_PER_FT, P_ATM, PSI, G
from bopreport.errors import Issue
from bopreport.hydraulics.shear_methods import peak_shear_force
from bopreport.workbook import oem, references
from bopreport.workbook import schema as S
from bopreport.workbook.build import fields_from
from bopreport.workbook.cells import in_unit
from bopreport.workbook.context import Context
from bopreport.workbook.heads import (
    chamber_pressures_physical,
    heads_do_not_drive_the_ram,
    rise_within_length,
)
from bopreport.workbook.sheets import ParameterValues, TableValues

Rule = Callable[[Context], list[Issue]]


Where = tuple[str, str]  # (sheet, key)
_PISTON = ("Cylinder", "piston_diameter")
_CHARGE = ("Supply", "accumulator_charge_pressure")
_PRECHARGE = ("Supply", "accumulator_precharge_pressure")
_MOP = ("Supply", "minimum_operating_pressure")
_REGULATOR = ("Supply", "regulator_pressure")
_OD = ("DrillPipe", "outer_diameter")


def _ordered(
    c: Context,
    severity: str,
    a: Where,
    holds: Callable[[Any, Any], bool],
    b: Where,
    says: str,
    why: str = "",
) -> list[Issue]:
    """An issue at ``a`` unless ``holds(a, b)``; nothing when either value is missing."""
    va, vb = c.get(*a), c.get(*b)
    if va is None or vb is None or holds(va, vb):
        return []
    message = f"{c.named(*a)} {says} {c.other(*b)}" + (f": {why}" if why else "")
    return [c.issue(severity, *a, message)]


# ---------------------------------------------------------------------------- cylinder


def rod_inside_piston(c: Context) -> list[Issue]:
    rod = ("Cylinder", "rod_diameter")
    return _ordered(c, "error", rod, operator.lt, _PISTON, "must be smaller than")


def tail_rod_inside_piston(c: Context) -> list[Issue]:
    tail = ("Cylinder", "tail_rod_diameter")
    return _ordered(c, "error", tail, operator.lt, _PISTON, "must be smaller than")


def static_not_below_coulomb(c: Context) -> list[Issue]:
    static, coulomb = ("Friction", "static_force"), ("Friction", "coulomb_force")
    why = "the break-away force is not below the kinetic"
    return _ordered(c, "error", static, operator.ge, coulomb, "must be at least", why)


def blank_friction(c: Context) -> list[Issue]:
    """A blank seal friction is 0 N, which makes the close faster than any real seal."""
    if "Friction.coulomb_force" not in c.params["Friction"].defaults:
        return []
    static = c.get("Friction", "static_force")
    also = "" if static else " and static_force is blank too"
    return c.warning(
        "Friction",
        "coulomb_force",
        f"coulomb_force is blank{also}: the seal friction is taken as 0 N, which is not "
        "conservative (friction slows the close and adds to the pressure it needs); enter "
        "the OEM's or a measured value",
    )


# ------------------------------------------------------------------------------ supply


def precharge_below_charge(c: Context) -> list[Issue]:
    return _ordered(c, "error", _PRECHARGE, operator.lt, _CHARGE, "must be below")


def _entered_bank(values: dict[str, Any]) -> P.Supply:
    """The bank as entered, so that the one definition of a fully described bank (also
    used by the model and the sizing) decides what is missing; an unread count is none."""
    return P.Supply(
        "accumulator",
        0.0,
        accumulator_charge_pressure=values.get("accumulator_charge_pressure"),
        accumulator_precharge_pressure=values.get("accumulator_precharge_pressure"),
        bottle_volume=values.get("bottle_volume"),
        bottle_count=values.get("bottle_count") or 0,
        gas_model=values.get("gas_model") or "isothermal",
        gas_time_constant=values.get("gas_time_constant"),
    )


def _missing(c: Context, sheet: str) -> set[str]:
    """Keys of ``sheet`` without a usable value."""
    values = c.values(sheet)
    if sheet == "Supply":  # its conditional keys are the bank's inputs (test_schema)
        return set(_entered_bank(values).missing_bank_inputs())
    return {k.name for k in S.parameter_sheet(sheet).keys if values.get(k.name) is None}


def _required_message(c: Context, sheet: str, k: S.Key) -> str:
    cond = k.required_when
    assert cond is not None
    because = " and ".join(
        f"{key} is {S.shown(c.get(sheet, key))} ({c.at(sheet, key)})" for key in cond.keys
    )
    if c.get(sheet, k.name) is not None:  # given, yet not enough: a bottle_count of 0
        return f"{k.name} must be {cond.hint} when {because}"
    return f"{k.name} is required when {because}: {cond.hint or k.description}"


def required_when(c: Context) -> list[Issue]:
    """Every key whose schema condition (``Key.required_when``) holds is given."""
    out = []
    for spec in S.PARAMETER_SHEETS:
        if not c.params[spec.name].present:
            continue  # the missing sheet is reported already
        missing = _missing(c, spec.name)
        for k in spec.keys:
            cond = k.required_when
            if cond is None or k.name not in missing or not cond.holds(c.values(spec.name)):
                continue
            if not c.reported(spec.name, k.name, *cond.keys):
                out.append(c.issue("error", spec.name, k.name, _required_message(c, spec.name, k)))
    return out


def regulator_within_charge(c: Context) -> list[Issue]:
    if c.get("Supply", "supply_mode") != "accumulator":
        return []
    why = "the regulator cannot hold its set point"
    return _ordered(c, "warning", _REGULATOR, operator.le, _CHARGE, "is above", why)


# a set point the bank cannot hold through the stroke
# (thermal: its no-heat limit, the conservative side)
_GAS_EXPONENT = {"adiabatic": 1.4, "real_adiabatic": 1.4, "thermal": 1.4}  # else n = 1


def _close_volume(c: Context) -> float | None:
    """Fluid one close draws from the bank [m^3]: N x (piston - tail rod area) x stroke."""
    cyl = c.values("Cylinder")
    d, stroke = cyl.get("piston_diameter"), cyl.get("stroke")
    if d is None or stroke is None:
        return None
    tail = cyl.get("tail_rod_diameter") or 0.0
    return (cyl.get("operator_count") or 1) * math.pi / 4.0 * (d**2 - tail**2) * stroke


def regulator_held_through_stroke(c: Context) -> list[Issue]:
    """A warning when the bank, after the fluid of one close, is below the set point (plus
    the regulator's drop): the close then sees the bank's falling pressure, not the set
    point (polytropic gas, absolute pressures; precharge volume = bottle gas volume)."""
    sup = c.values("Supply")
    names = ("regulator_pressure", "accumulator_charge_pressure")
    names += ("accumulator_precharge_pressure", "bottle_volume")
    if sup.get("supply_mode") != "accumulator" or any(sup.get(k) is None for k in names):
        return []
    reg, p0, pre, vb = (sup[k] for k in names)
    count, volume = sup.get("bottle_count") or 0, _close_volume(c)
    if count <= 0 or volume is None or volume <= 0.0 or reg > p0 or not 0.0 < pre < p0:
        # regulator_within_charge / precharge_below_charge say why; a tail rod wider than
        # the piston (no positive close volume) is the geometry rules' error, not this
        return []
    n = _GAS_EXPONENT.get(sup.get("gas_model") or "", 1.0)
    v0 = count * vb * (pre + P_ATM) / (p0 + P_ATM)  # gas at the charge pressure
    after = (p0 + P_ATM) * (v0 / (v0 + volume)) ** n - P_ATM
    drop = sup.get("regulator_drop") or 0.0
    if after - drop >= reg:
        return []
    item = S.parameter_sheet("Supply").key("regulator_pressure")
    unit = c.params["Supply"].units.get("regulator_pressure", "")
    vol_item = S.parameter_sheet("Supply").key("bottle_volume")
    vol_unit = c.params["Supply"].units.get("bottle_volume", "")
    message = (
        f"{c.named('Supply', 'regulator_pressure')} cannot be held through the close: the "
        f"bank ({count} x {c.show('Supply', 'bottle_volume')} of gas, "
        f"{c.named('Supply', 'accumulator_charge_pressure')}, precharge "
        f"{c.show('Supply', 'accumulator_precharge_pressure')}, gas n = {n:g}) falls to "
        f"{in_unit(after, item, unit or None, 4)} after the "
        f"{in_unit(volume, vol_item, vol_unit or None, 4)} one close draws"
        + (f", less regulator_drop {c.show('Supply', 'regulator_drop')}" if drop else "")
        + ": from then on the close sees the bank's pressure, not the set point"
    )
    return c.warning("Supply", "regulator_pressure", message)


def regulator_cv_needs_a_bank(c: Context) -> list[Issue]:
    """An error for a regulator_cv on a regulated supply: the orifice loss is taken off
    the bank's pressure, and a regulated source names none upstream of its regulator."""
    sup = c.values("Supply")
    if sup.get("regulator_cv") is None or sup.get("supply_mode") != "regulated":
        return []
    return c.error(
        "Supply",
        "regulator_cv",
        f"{c.named('Supply', 'regulator_cv')} needs supply_mode = accumulator: the "
        "regulator's orifice loss is taken off the bank's pressure, and a regulated source "
        "names no pressure upstream of its regulator (leave it blank, or describe the bank)",
    )


def minimum_below_charge(c: Context) -> list[Issue]:
    return _ordered(c, "error", _MOP, operator.lt, _CHARGE, "must be below")


def minimum_above_precharge(c: Context) -> list[Issue]:
    why = "the bank delivers no fluid below its precharge"
    return _ordered(c, "warning", _MOP, operator.gt, _PRECHARGE, "is not above", why)


# -------------------------------------------------------------------------------- well


def _well_pressure(c: Context) -> tuple[float, str] | None:
    """(well pressure [Pa], the key it comes from): given, or from mud and depth."""
    given, depth = c.get("Well", "well_pressure"), c.get("Well", "well_depth")
    if given is not None:
        return given, "well_pressure"
    if depth is not None:
        return c.values("Well").get("mud_density", 0.0) * G * depth, "well_depth"
    return None


def well_within_rating(c: Context) -> list[Issue]:
    """A warning: a well above the rating is a valid case, but one to hear of early."""
    well, rwp = _well_pressure(c), c.get("Project", "rated_working_pressure")
    if well is None or rwp is None or well[0] <= rwp:
        return []
    return c.warning(
        "Well",
        well[1],
        f"the well pressure {well[0] / PSI:.0f} psi is above the preventer's "
        f"{c.other('Project', 'rated_working_pressure')}",
    )


def regulator_beats_well(c: Context) -> list[Issue]:
    """A warning, not an error: a ram that cannot close against its well is a valid result
    (the simulation reports the stall), but the engineer should hear it from ``validate``.
    Quasi-static, per operator, ignoring friction, back-pressure and hydrostatic heads:
    the regulator pressure on the close area against the well pressure on the rod."""
    well = _well_pressure(c)
    D, d = c.get("Cylinder", "piston_diameter"), c.get("Cylinder", "rod_diameter")
    p_reg = c.get("Supply", "regulator_pressure")
    if well is None or not (D and d and p_reg) or d >= D:
        return []
    tail = c.get("Cylinder", "tail_rod_diameter") or 0.0
    # D * D, not D**2: a float product overflows to inf, a power raises OverflowError
    a_close, a_rod = math.pi / 4.0 * (D * D - tail * tail), math.pi / 4.0 * d * d
    f_close, f_well = p_reg * a_close, well[0] * a_rod
    if f_well < f_close:
        return []
    return c.warning(
        "Supply",
        "regulator_pressure",
        f"{c.named('Supply', 'regulator_pressure')} on the close area gives "
        f"{f_close / 1e3:.1f} kN, no more than the well pressure {well[0] / PSI:.0f} psi "
        f"gives on the rod ({f_well / 1e3:.1f} kN): the ram cannot close against this "
        "well (the simulation will show it stall); it needs more than "
        f"{well[0] * a_rod / a_close / PSI:.0f} psi before friction "
        f"(well: {c.at('Well', well[1])})",
    )


def drag_length_scale(c: Context) -> list[Issue]:
    area, width = c.get("Well", "ram_frontal_area"), c.get("Well", "ram_width")
    if not area or width or c.get("Well", "drag_model") == "none":
        return []
    return c.warning(
        "Well",
        "ram_frontal_area",
        f"{c.named('Well', 'ram_frontal_area')} is given without ram_width "
        f"({c.at('Well', 'ram_width')}): the drag Reynolds number uses "
        "sqrt(ram_frontal_area) as length scale",
    )


# --------------------------------------------------------------------------- drill pipe


def _pipe(c: Context) -> bool:
    return bool(c.get("DrillPipe", "present"))


def tube_wall(c: Context) -> list[Issue]:
    inner = ("DrillPipe", "inner_diameter")
    return _ordered(c, "error", inner, operator.lt, _OD, "must be smaller than") if _pipe(c) else []


def pipe_inside_bore(c: Context) -> list[Issue]:
    bore = ("Project", "bore_size")
    if not _pipe(c):
        return []
    return _ordered(c, "error", _OD, operator.lt, bore, "must be smaller than the")


def sever_after_rise(c: Context) -> list[Issue]:
    sever, rise = ("DrillPipe", "shear_sever_fraction"), ("DrillPipe", "shear_rise_fraction")
    if not _pipe(c):
        return []
    return _ordered(c, "error", sever, operator.gt, rise, "must be greater than")


def contact_before_rams_meet(c: Context) -> list[Issue]:
    od, stroke = c.get("DrillPipe", "outer_diameter"), c.get("Cylinder", "stroke")
    if not _pipe(c) or od is None or stroke is None or od / 2 < stroke:
        return []
    return c.error(
        "DrillPipe",
        "outer_diameter",
        f"half the outer_diameter {c.show('DrillPipe', 'outer_diameter')} must be less "
        f"than the stroke {c.show('Cylinder', 'stroke')} ({c.at('Cylinder', 'stroke')}): "
        "contact before the rams meet",
    )


# Minimum tensile over minimum yield of API 5DP / 5CT steels: 1.07 (S-135) to 1.5 (H-40).
# Twice the yield is no steel grade: one of the two is in the wrong unit (135 MPa yield
# beside 145 ksi tensile, a factor 6.9).
TENSILE_OVER_YIELD_MAX = 2.0


def tensile_not_below_yield(c: Context) -> list[Issue]:
    """Steel's ultimate strength is never below its yield (API 5DP S-135: 135 / 145 ksi)
    nor above twice it: a pair outside is a slip (145 MPa for 145 ksi) that would cut the
    distortion-energy shear force by the same factor."""
    tensile, yield_ = ("DrillPipe", "tensile_strength"), ("DrillPipe", "yield_strength")
    if not _pipe(c):
        return []
    why = "the ultimate strength of steel is never below its yield (API 5DP S-135: 135 / 145 ksi)"
    below = _ordered(c, "error", tensile, operator.ge, yield_, "must be at least", why)
    if below:
        return below
    ut, sy = c.get(*tensile), c.get(*yield_)
    if ut is None or not sy or ut <= TENSILE_OVER_YIELD_MAX * sy:
        return []
    return c.error(
        *tensile,
        f"{c.named(*tensile)} is {ut / sy:.2g} times {c.other(*yield_)}: API 5DP and 5CT "
        f"steels have a tensile strength 1.07 (S-135) to 1.5 (H-40) times their yield, never "
        f"{TENSILE_OVER_YIELD_MAX:g} times; one of the two is in the wrong unit",
    )


# API 5DP plain-end weight: w_pe = 10.68 (D - t) t [lb/ft; D, t in in], steel at
# 490 lb/ft^3 (490 pi / 144 = 10.69). A drill pipe's nominal weight includes its upsets
# (1.06 x plain end for 2-3/8 in 6.65 ppf to 1.14 x for 6-5/8 in 25.2 ppf), an adjusted
# weight also the tool joint (up to about 1.25 x); a casing's nominal weight is its
# threaded-and-coupled weight (a few % over plain end). Outside 0.95 .. 1.35 the pair is
# unusual (a warning); outside 0.75 .. 2 the two entries cannot describe one pipe (an
# error: the wall, from OD and ID, sets the distortion-energy shear force).
PLAIN_END_FACTOR = 10.68  # [lb/ft per in^2] API 5DP
WEIGHT_RATIO_USUAL = (0.95, 1.35)
WEIGHT_RATIO_VALID = (0.75, 2.0)


def plain_end_weight(od: float, id_: float) -> float:
    """API 5DP plain-end weight [kg/m] of a tube of outer and inner diameter [m]."""
    d, t = od / INCH, (od - id_) / 2.0 / INCH
    return PLAIN_END_FACTOR * (d - t) * t * LB_PER_FT


def wall_against_nominal_weight(c: Context) -> list[Issue]:
    """The tube's wall (from OD and ID) against its nominal weight (see the constants)."""
    pipe = c.values("DrillPipe")
    od, id_, w = (pipe.get(k) for k in ("outer_diameter", "inner_diameter", "nominal_weight"))
    if not _pipe(c) or not (od and w) or id_ is None or not 0.0 <= id_ < od:
        return []
    w_pe = plain_end_weight(od, id_)
    ratio = w / w_pe
    lo, hi = WEIGHT_RATIO_USUAL
    if lo <= ratio <= hi:
        return []
    bad = not WEIGHT_RATIO_VALID[0] <= ratio <= WEIGHT_RATIO_VALID[1]
    wall = (od - id_) / 2.0
    message = (
        f"the wall of {c.show('DrillPipe', 'outer_diameter')} OD x "
        f"{c.show('DrillPipe', 'inner_diameter')} ID ({wall / INCH:.3f} in) weighs "
        f"{w_pe / LB_PER_FT:.2f} lb/ft plain end (API 5DP: 10.68 (D - t) t), against "
        f"{c.other('DrillPipe', 'nominal_weight')}, {ratio:.3g} times it; a nominal weight "
        f"includes the upsets (and an adjusted weight the tool joint), {lo:g} to {hi:g} "
        "times the plain-end weight"
        + (
            ": the two cannot describe one pipe; correct the inner diameter (the wall sets "
            "the shear force) or the weight"
            if bad
            else ": check the inner diameter and the weight"
        )
    )
    return [c.issue("error" if bad else "warning", "DrillPipe", "inner_diameter", message)]


# Below this fraction of the pipe's own von Mises shear yield, sigma_y A / sqrt(3), a
# given or OEM shear force is taken for a slip of a unit or a constant: the OEM figures
# and shear tests lie near or above it (EB 702 D, 5-1/2 in 21.9 ppf S-135: 0.18 w sigma_y
# = 532 kip against 449 kip), and a force far below it makes a ram shear too easily.
SHEAR_FORCE_FLOOR = 0.5


def shear_force_against_section(c: Context) -> list[Issue]:
    """A warning when the shear method's force is below half the pipe's shear yield."""
    pipe = c.values("DrillPipe")
    method = pipe.get("shear_method")
    od, id_, sy = (pipe.get(k) for k in ("outer_diameter", "inner_diameter", "yield_strength"))
    if not _pipe(c) or method in (None, "distortion_energy", "tau_a") or not (od and sy):
        return []
    if id_ is None or not 0.0 <= id_ < od:
        return []
    d, tail = c.get("Cylinder", "piston_diameter"), c.get("Cylinder", "tail_rod_diameter")
    close_area = math.pi / 4.0 * ((d or 0.0) ** 2 - (tail or 0.0) ** 2)
    try:
        kwargs = fields_from(P.DrillPipe, pipe)
        kwargs.update(present=True, nominal_weight=pipe.get("nominal_weight") or 0.0)
        force = peak_shear_force(P.DrillPipe(**kwargs), close_area)
    except (ValueError, TypeError):
        return []  # a missing constant is reported by required_when
    area = math.pi / 4.0 * (od * od - id_ * id_)
    floor = sy * area / math.sqrt(3.0)
    if force >= SHEAR_FORCE_FLOOR * floor:
        return []
    key = "shear_force" if method == "given" else "shear_method"
    return c.warning(
        "DrillPipe",
        key,
        f"the peak shear force by shear_method {method}, {force / 1e3:.4g} kN, is "
        f"{force / floor:.2g} times the pipe's own von Mises shear yield sigma_y A / sqrt(3) "
        f"= {floor / 1e3:.4g} kN (yield {c.show('DrillPipe', 'yield_strength')}, section "
        f"{area / INCH**2:.3g} in^2): a force below half of it shears the pipe too easily; "
        "check the units"
        + (" of shear_force" if method == "given" else ", the OEM constants and the weight"),
    )


SHEAR_RAMS = ("shear", "blind_shear")

ANNULAR_AS_RAM = (
    "preventer = annular, but bopreport simulates a RAM preventer: a piston, rod and stroke "
    "driving a ram with a ram's friction and seal; an annular's packing unit, its squeeze "
    "and its closing chamber are not modelled. The annular limits are checked against a "
    "ram's simulated times, which are not the annular's: do not sign them as an annular's "
    "closing time"
)


def annular_simulated_as_ram(c: Context) -> list[Issue]:
    """An annular is checked against its limits, but simulated as a ram: say so."""
    if c.get("Project", "preventer") != "annular":
        return []
    return c.warning("Project", "preventer", ANNULAR_AS_RAM)


def annular_with_shear_ram_type(c: Context) -> list[Issue]:
    """An annular preventer closes a packing unit around what is in the bore; it has no
    blades and shears nothing (API Spec 16A names shear rams among ram preventers only).
    A shear ram_type on an annular picks the shear limits and the shear check for a
    preventer that cannot shear: the two entries contradict each other."""
    ram = c.get("Project", "ram_type")
    if c.get("Project", "preventer") != "annular" or ram not in SHEAR_RAMS:
        return []
    return c.error(
        "Project",
        "ram_type",
        f"ram_type {ram} names a shear ram, but preventer = annular "
        f"({c.at('Project', 'preventer')}): an annular closes a packing unit around the "
        "pipe and has no blades, so it shears nothing; enter preventer = ram for a shear "
        "ram, or a non-shear ram_type (pipe, blind) for an annular",
    )


def shear_ram_without_pipe(c: Context) -> list[Issue]:
    """A shear ram exists to shear: without a pipe that is never checked."""
    ram = c.get("Project", "ram_type")
    if ram not in SHEAR_RAMS or c.get("DrillPipe", "present") is not False:
        return []
    return c.warning(
        "Project",
        "ram_type",
        f"ram_type {ram} with DrillPipe.present = no ({c.at('DrillPipe', 'present')}): "
        "shearing, the reason a shear ram exists, is not checked; only the close on an "
        "empty bore is simulated. Enter the hardest pipe the ram must shear",
    )


# ----------------------------------------------------------------- piping and components


def _piped_lines(c: Context) -> set[str] | None:
    """Lines with Piping rows; None when the Piping sheet was not read."""
    piping = c.tables["Piping"]
    if not piping.present or piping.echo is None:
        return None
    return {row["line"] for row in piping.rows}


def close_and_open_piped(c: Context) -> list[Issue]:
    lines = _piped_lines(c)
    if lines is None or any(i.sheet == "Piping" and i.severity == "error" for i in c.issues):
        return []  # a row that failed may be the missing one
    return [
        Issue("error", f"the {needed} line needs at least one row", "Piping", None)
        for needed in ("close", "open")
        if needed not in lines
    ]


def _component_rows(c: Context) -> list[tuple[dict[str, Any], dict[str, str]]]:
    comps = c.tables["Components"]
    return list(zip(comps.rows, comps.cells, strict=True)) if _piped_lines(c) is not None else []


def loss_coefficient_or_cv(c: Context) -> list[Issue]:
    out = []
    for row, refs in _component_rows(c):
        k, cv = row.get("loss_coefficient"), row.get("cv")
        if (k is None) == (cv is None):
            both = "both are blank" if k is None else "both are given"
            out.append(
                Issue(
                    "error",
                    f"give loss_coefficient or cv (one of them): {both} "
                    f"(cv: Components!{refs.get('cv')})",
                    "Components",
                    refs.get("loss_coefficient"),
                    "loss_coefficient",
                )
            )
    return out


def component_on_piped_line(c: Context) -> list[Issue]:
    lines = _piped_lines(c)
    return [
        Issue(
            "error",
            f"component '{row['component']}' is on the {row['line']} line, which has no "
            "Piping rows; add the run it sits in",
            "Components",
            refs.get("line"),
            "line",
        )
        for row, refs in _component_rows(c)
        if lines is not None and row["line"] not in lines
    ]


def spm_valve_on_function_lines(c: Context) -> list[Issue]:
    """The close line carries the SPM valve's ramp in a close and the open line in an
    opening (simulation/lines.py: the pressurised line's spm_valve loss ramps). A line
    without one lets fluid flow the moment the operation starts, before the valve has
    shifted: the opening of the shipped surface example was 17 % fast that way."""
    rows = _component_rows(c)
    if not c.tables["Components"].present or _piped_lines(c) is None:
        return []
    out = []
    for line, operation in (("close", "closing"), ("open", "opening")):
        if any(row["line"] == line and row.get("role") == "spm_valve" for row, _ in rows):
            continue
        out.append(
            Issue(
                "warning",
                f"no component on the {line} line has role spm_valve: in the {operation} the "
                "SPM opening ramp then has no loss to act on, the valve opens instantly and "
                f"the {operation} time is understated; mark the {line} port of the SPM valve "
                "spm_valve",
                "Components",
                None,
            )
        )
    return out


# ------------------------------------------------------------------ stack sizing and OEM

# A function that moves displaces the control fluid of its chamber: a ram's or an annular's
# operator, a connector's lock and unlock are driven by the bank both ways, so 0 gal to
# close or to open is a blank typed as 0 and sizes the bank for less than the stack draws
# (API Spec 16D sizes it on these volumes). A valve may legitimately draw nothing one way
# (a fail-safe valve closes on its spring, the bank opens it), never both ways; an 'other'
# function is one the tool cannot judge, so a 0 there is a warning.
MOVES_BOTH_WAYS = ("ram", "annular", "connector")


def _zero_volumes(row: dict[str, Any], refs: dict[str, str]) -> list[Issue]:
    """A Functions row with 0 gal to close or to open (see MOVES_BOTH_WAYS)."""
    kind, name = row.get("kind"), row.get("function")
    ends = ("close_volume", "open_volume")
    zero = [k for k in ends if row.get(k) == 0.0]
    if not zero:
        return []
    both = len(zero) == 2
    moves = "closes and opens on the bank's fluid"
    out = []
    for k in zero:
        other = "open_volume" if k == "close_volume" else "close_volume"
        also = f" (and {other} at Functions!{refs.get(other)})" if both else ""
        if kind in MOVES_BOTH_WAYS or (kind == "valve" and both):
            why = f"a {kind} {moves}"
            if kind == "valve":
                why = "a valve moves on the bank's fluid at least one way"
            out.append(
                Issue(
                    "error",
                    f"{k} of {name!r} is 0 gal{also}: {why}, so a function that moves "
                    "displaces fluid; enter the OEM's volume (blank on the simulated row: "
                    "the simulation gives it)",
                    "Functions",
                    refs.get(k),
                    k,
                )
            )
            continue
        what = (
            "a fail-safe valve that moves on its spring this way draws nothing"
            if kind == "valve"
            else "a function of kind other may draw nothing (a pilot, a read-back)"
        )
        out.append(
            Issue(
                "warning",
                f"{k} of {name!r} is 0 gal{also}: taken as entered, because {what}; if it "
                "moves on this bank's fluid, enter its volume (the sizing counts 0 gal)",
                "Functions",
                refs.get(k),
                k,
            )
        )
    return out


def functions_rows(c: Context) -> list[Issue]:
    """Functions sheet: a close volume on every row but the simulated one; one simulated;
    no 0 gal volume on a function that moves (:data:`MOVES_BOTH_WAYS`)."""
    table = c.tables.get("Functions")
    if table is None:
        return []
    out = []
    simulated = []
    for row, refs in zip(table.rows, table.cells, strict=True):
        out += _zero_volumes(row, refs)
        if row.get("simulated"):
            simulated.append(refs.get("simulated"))
        elif row.get("close_volume") is None:
            out.append(
                Issue(
                    "error",
                    f"close_volume is required for {row.get('function')!r} (only the row "
                    "with simulated = yes may leave it blank: the simulation gives it)",
                    "Functions",
                    refs.get("close_volume"),
                    "close_volume",
                )
            )
    if len(simulated) > 1:
        out.append(
            Issue(
                "error",
                "more than one row says simulated = yes (also Functions!"
                + ", Functions!".join(str(s) for s in simulated[1:])
                + "); the workbook simulates one function",
                "Functions",
                simulated[0],
                "simulated",
            )
        )
    return out


# ------------------------------------------------------------------ limit confirmations

_NO_CLAUSE = ("", "clause not found")  # compliance.limits.NO_CLAUSE: what ships


def limit_confirmations(c: Context) -> list[Issue]:
    """Limits sheet: a row with confirmed_by names what was read, the clause and the
    wording (quoted_text), each an error at its cell when blank; a row with a quote but
    no name is not a confirmation (a warning at confirmed_by)."""
    table = c.tables.get("Limits")
    if table is None:
        return []
    out = []
    for row, refs in zip(table.rows, table.cells, strict=True):
        who = str(row.get("confirmed_by") or "").strip()
        clause = " ".join(str(row.get("clause") or "").split()).casefold()
        quote = str(row.get("quoted_text") or "").strip()
        if who:
            what = f"the row is confirmed by {who!r} (Limits!{refs.get('confirmed_by')})"
            if clause in _NO_CLAUSE:
                out.append(
                    Issue(
                        "error",
                        f"{what} but names no clause: enter the clause read in the standard "
                        "(e.g. 'API Std 53 5th ed. 7.3.13.1'), or clear confirmed_by",
                        "Limits",
                        refs.get("clause"),
                        "clause",
                    )
                )
            if not quote:
                out.append(
                    Issue(
                        "error",
                        f"{what} but gives no wording: quote the requirement as read in the "
                        "standard, or clear confirmed_by",
                        "Limits",
                        refs.get("quoted_text"),
                        "quoted_text",
                    )
                )
        elif quote:
            out.append(
                Issue(
                    "warning",
                    "quoted_text is given but confirmed_by is blank: the row is not a "
                    "confirmation until the engineer who read it enters their name",
                    "Limits",
                    refs.get("confirmed_by"),
                    "confirmed_by",
                )
            )
    return out


RULES: tuple[Rule, ...] = (
    # what the Supply pressures are measured from, before the rules that use them
    *references.RULES,
    rod_inside_piston,
    tail_rod_inside_piston,
    static_not_below_coulomb,
    blank_friction,
    precharge_below_charge,
    required_when,
    regulator_within_charge,
    regulator_held_through_stroke,
    regulator_cv_needs_a_bank,
    minimum_below_charge,
    minimum_above_precharge,
    well_within_rating,
    regulator_beats_well,
    drag_length_scale,
    tube_wall,
    pipe_inside_bore,
    sever_after_rise,
    contact_before_rams_meet,
    shear_ram_without_pipe,
    annular_simulated_as_ram,
    annular_with_shear_ram_type,
    tensile_not_below_yield,
    wall_against_nominal_weight,
    shear_force_against_section,
    close_and_open_piped,
    rise_within_length,
    chamber_pressures_physical,
    heads_do_not_drive_the_ram,
    loss_coefficient_or_cv,
    component_on_piped_line,
    spm_valve_on_function_lines,
    functions_rows,
    limit_confirmations,
    # the OEM's figures against the geometry, the EB 702 D constants
    *oem.RULES,
)


def check(
    params: dict[str, ParameterValues], tables: dict[str, TableValues], issues: list[Issue]
) -> None:
    """Run every rule in order, appending its issues (later rules see earlier ones)."""
    c = Context(params, tables, issues)
    for rule in RULES:
        issues.extend(rule(c))
