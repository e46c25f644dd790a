"""Page 1: the conditions the verdict holds under, the per-scenario answer
(closing and seal time, limit, margin, the pressure needed), the revision history and the
operator-pressure check, as finished strings in the user's units.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from bopreport.constants import FOOT, POUND, US_GAL
from bopreport.hydraulics.hydrostatics import sea_pressure
from bopreport.report import answers as ans
from bopreport.report.format import (
    CELSIUS,
    DASH,
    fmt_bore,
    fmt_len,
    fmt_limit,
    fmt_p,
    fmt_percent,
    fmt_pressure,
    fmt_run,
    fmt_sig,
    fmt_time,
    fmt_volume,
    prefs,
    scenario_order,
    scenario_short,
    scenario_title,
    text_or_dash,
)
from bopreport.report.labels import assumed_seal_terms
from bopreport.report.sections import governing_check
from bopreport.report.stack import sequence_summary
from bopreport.report.standards import limit_confirmations

if TYPE_CHECKING:
    from bopreport.outcome import BuildResult, Check, OperatorPressureCheck, ScenarioAnswer
    from bopreport.parameters import Parameters

PPG = POUND / US_GAL  # 1 lb/US gal [kg/m^3]
LB_FT = POUND / FOOT  # 1 lb/ft [kg/m]
SHEAR_RAMS = ("shear", "blind_shear")


@dataclass(frozen=True)
class Condition:
    label: str
    value: str
    css: str = ""


@dataclass(frozen=True)
class AnswerRow:
    title: str
    status: str
    status_class: str
    closing_time: str
    seal_time: str
    limit: str
    margin: str
    margin_class: str
    set_point_needed: str  # the one answer (report.answers.headline)


@dataclass(frozen=True)
class RevisionRow:
    revision: str
    date: str
    description: str
    prepared: str
    checked: str


def _density(rho: float, unit: str = "") -> str:
    """In the unit entered: SG, ppg, else kg/m3 (ppg for a workbook in psi)."""
    sg = f"SG {fmt_sig(rho / 1000.0, 3)}"
    si = f"{fmt_sig(rho, 4)} kg/m\u00b3"
    ppg = f"{fmt_sig(rho / PPG, 3)} ppg"
    # the report's system beside SG (a specific gravity belongs to neither)
    other = ppg if prefs().field else si
    if unit.lower() in ("sg", "-"):
        return f"{sg} ({other})"
    return f"{other} ({sg})"


def _reference(build: BuildResult) -> list[Condition]:
    """On a subsea stack, what the note's pressures are measured from: gauge at the
    surface, as the model computes them (docs/model.md section 1), with the sea at the BOP
    and the set point and answers above it, as a pod's panel reads them."""
    p = build.parameters
    if p.project.stack_type != "subsea":
        return []
    sea = sea_pressure(p.project.water_depth, p.fluid.seawater_density)
    if sea <= 0.0:
        return []
    above = [f"set point {fmt_p(p.supply.regulator_pressure - sea)}"]
    above += [
        f"answer {scenario_short(a.scenario)}: {fmt_p(a.set_point_needed - sea)}"
        for a in build.answers
        if a.search == "found" and a.set_point_needed is not None
    ]
    return [
        Condition(
            "Pressure reference",
            f"gauge at the surface; the sea at the BOP is {fmt_p(sea)}: above it (a pod "
            f"panel's reading) {', '.join(above)}",
        )
    ]


def _supply(p: Parameters) -> str:
    s = p.supply
    if s.mode != "accumulator" or s.bottle_volume is None:
        return "regulated manifold: the set point is held whatever the flow"
    bottles = f"{s.bottle_count} x {fmt_sig(s.bottle_volume / US_GAL, 3)} gal"
    if not prefs().field:
        bottles = f"{s.bottle_count} x {fmt_sig(s.bottle_volume * 1e3, 3)} L"
    parts = [f"accumulator bank {bottles} of gas"]
    if s.accumulator_charge_pressure is not None:
        parts.append(f"charged {fmt_p(s.accumulator_charge_pressure)}")
    if s.accumulator_precharge_pressure is not None:
        parts.append(f"precharge {fmt_p(s.accumulator_precharge_pressure)}")
    if s.minimum_operating_pressure is not None:
        parts.append(f"minimum operating {fmt_p(s.minimum_operating_pressure)}")
    parts.append(f"{s.gas_model.replace('_', ' ')} gas")
    return ", ".join(parts)


def _pipe(p: Parameters) -> tuple[str, str]:
    d = p.drill_pipe
    if not d.present:
        if p.project.ram_type in SHEAR_RAMS:
            return (
                "none in the bore (DrillPipe.present = no): shearing, the reason a shear ram "
                "exists, was NOT checked",
                "fail",
            )
        return "none in the bore (DrillPipe.present = no): scenario 2 not run", ""
    grade = f" {d.grade}" if d.grade else ""
    weight = f", {fmt_sig(d.nominal_weight / LB_FT, 4)} lb/ft" if d.nominal_weight else ""
    return (
        f"{fmt_bore(d.outer_diameter)} OD x {fmt_len(d.inner_diameter)} ID{grade}{weight}; "
        f"shear by {d.shear_method.replace('_', ' ')}",
        "",
    )


def _operator(p: Parameters, op: OperatorPressureCheck | None) -> str:
    c = p.cylinder
    tail = f", tail rod {fmt_len(c.tail_rod_diameter)}" if c.tail_rod_diameter else ""
    text = (
        f"{c.operator_count} x piston {fmt_len(c.piston_diameter)}, rod "
        f"{fmt_len(c.rod_diameter)}{tail}, stroke {fmt_len(c.stroke)}; closing ratio "
        f"{fmt_sig(c.closing_ratio, 3)}:1"
    )
    if op is not None:
        text += (
            f"; rated {fmt_p(op.rated_pressure)}"
            if op.rated_pressure is not None
            else "; rated pressure not given: the peak chamber pressure is NOT checked"
        )
    return text


def conditions(build: BuildResult, sequences: bool = True) -> tuple[Condition, ...]:
    """What the verdict holds under, one line each; with ``sequences``, a line per
    sequence too (a stack's page 1 gives them in its table instead: report.stack)."""
    p = build.parameters
    proj = p.project
    pipe, pipe_css = _pipe(p)
    well = p.well
    well_src = ""
    if well.well_depth is not None and not ans.entered_unit(build.loaded, "Well.well_pressure"):
        mud = _density(well.mud_density, ans.entered_unit(build.loaded, "Well.mud_density"))
        mud = mud.split(" (")[0]
        well_src = f" (mud column of {mud} over {fmt_run(well.well_depth)})"
    regulator = fmt_pressure(p.supply.regulator_pressure)
    if p.supply.regulator_drop:
        regulator += f", needing {fmt_p(p.supply.regulator_drop)} above it"
    if p.supply.regulator_cv is not None:  # docs/model.md section 2, the regulator
        regulator += f", Cv {p.supply.regulator_cv:g} US gpm/psi^0.5 (droops with flow)"
    temp = f"{fmt_sig(p.fluid.temperature - 273.15, 3)} {CELSIUS}"
    rows = [
        Condition("Function", text_or_dash(proj.function)),
        Condition(
            "Preventer",
            f"{fmt_bore(proj.bore_size)} {proj.ram_type.replace('_', ' ')} {proj.preventer}, "
            f"rated {fmt_pressure(proj.rated_working_pressure)}, {proj.stack_type} stack"
            + (
                ". SIMULATED AS A RAM: an annular's packing unit is not modelled, so the "
                "times below are a ram's, not this annular's"
                if proj.preventer == "annular"
                else ""
            ),
            "fail" if proj.preventer == "annular" else "",
        ),
        Condition("Operator", _operator(p, build.operator_pressure)),
        Condition("Regulator set point", regulator),
        *_reference(build),
        Condition(
            "Supply",
            _supply(p)
            + (
                "; this is the workbook's own function's supply: the sequences below draw "
                "on the Banks sheet's banks (section 2.6)"
                if build.sequences
                else ""
            ),
        ),
        Condition(
            "Fluid",
            f"{_density(p.fluid.density, ans.entered_unit(build.loaded, 'Fluid.density'))}, "
            f"{fmt_sig(p.fluid.kinematic_viscosity * 1e6, 3)} cSt "
            f"at {temp}",
        ),
        Condition("Pipe", pipe, pipe_css),
        Condition("Well pressure", f"{fmt_pressure(well.well_pressure)} at the ram{well_src}"),
        Condition(
            "Limit set",
            build.limit_set
            + (
                ", with shipped rows replaced by the workbook's Limits sheet (below): not "
                "the set as shipped"
                if build.limit_overrides
                else ""
            ),
            "fail" if build.limit_overrides else "",
        ),
    ]
    # a workbook row that replaces a shipped limit changes what the verdict holds under
    rows += [Condition("Limit override", o, "fail") for o in build.limit_overrides]
    # every applied limit row not read in the standard by an engineer: confirm before signing
    confirmations = limit_confirmations(build.applied_limits)
    if confirmations.applied:
        css = "fail" if confirmations.to_confirm else ""
        rows.append(Condition("Limit clauses", confirmations.summary, css))
    seal = _seal(build)
    if seal is not None:
        rows.append(seal)
    calibration = _calibration(p)
    if calibration:
        rows.append(Condition("Calibration", calibration))
    # the stack's sequences (section 2.6): what each reached, on page 1 too
    rows += [
        Condition(
            f"Sequence {seq.id}",
            sequence_summary(seq),
            "" if seq.outcome == "PASS" else "fail",
        )
        for seq in (build.sequences if sequences else ())
    ]
    return tuple(rows)


def _seal(build: BuildResult) -> Condition | None:
    """The seal pressure the closing runs used and its basis; flagged when assumed."""
    p = build.parameters
    run = next(
        (r for r in build.scenarios.values() if r.operation == "close" and r.seal_pressure),
        None,
    )
    if run is None or run.seal_pressure is None:
        return None
    seal = fmt_pressure(run.seal_pressure)
    if run.seal_basis == "mopflps" and p.supply.mopflps is not None:
        return Condition(
            "Seal-off",
            f"{seal} at the close chamber: MOPFLPS {fmt_p(p.supply.mopflps)} (OEM) + well "
            f"pressure / closing ratio {fmt_sig(p.cylinder.closing_ratio, 3)}",
        )
    if run.seal_basis == "given":
        return Condition("Seal-off", f"{seal} at the close chamber (Supply.seal_pressure)")
    return Condition(
        "Seal-off",
        f"ASSUMED {seal} at the close chamber for every set point (no OEM MOPFLPS): "
        f"{assumed_seal_terms(run, p.supply.seal_pressure_fraction)}; enter Supply.mopflps",
        "fail",
    )


def _calibration(p: Parameters) -> str:
    """What bopreport calibrate fitted in this workbook, to which runs, with the standard
    errors (the Study sheet's record), and the rows it left as entered."""
    spec = p.acceptance.calibration if p.acceptance is not None else None
    if spec is None or not spec.calibrated:
        return ""
    fitted = spec.fit_record or (
        "the Calibration rows' values (their standard errors are not recorded on the Study "
        "sheet: calibrate again to record them)"
    )
    text = f"{spec.calibrated}: {fitted}"
    if spec.not_fitted:
        text += "; not fitted, the runs do not inform them (left as entered): " + ", ".join(
            spec.not_fitted
        )
    return text


def _governing(checks: list[Check]) -> tuple[str, str, str]:
    """(limit, margin, css) of the scenario's tightest check: the strictest failing limit
    (the same one the stall statement and the search quote), else the smallest margin."""
    c = governing_check(checks)
    if c is None:
        return DASH, DASH, ""
    margin = DASH if c.margin is None else fmt_percent(c.margin)
    return fmt_limit(c.limit), margin, "pass" if c.passed else "fail"


def answer_rows(build: BuildResult, statuses: dict[str, tuple[str, str]]) -> tuple[AnswerRow, ...]:
    """Per closing scenario: times, the governing limit and margin, the pressure needed."""
    answers: dict[str, ScenarioAnswer] = {a.scenario: a for a in build.answers}
    rows = []
    for sid in scenario_order(answers):
        r = build.scenarios.get(sid)
        if r is None:  # an answer without its run (a build assembled by hand)
            continue
        a = answers[sid]
        limit, margin, css = _governing([c for c in build.checks if c.scenario == sid])
        status, status_css = statuses.get(sid, ("", ""))
        rows.append(
            AnswerRow(
                title=scenario_title(sid),
                status=status,
                status_class=status_css,
                closing_time=DASH if r.closing_time is None else fmt_time(r.closing_time),
                seal_time=DASH if r.seal_time is None else fmt_time(r.seal_time),
                limit=limit,
                margin=margin,
                margin_class=css,
                set_point_needed=ans.headline(a),
            )
        )
    return tuple(rows)


def revisions(build: BuildResult, date: str) -> tuple[RevisionRow, ...]:
    """Project.revision_history's entries ('A 2026-11-02 first issue; B ...'), then this one."""
    proj = build.parameters.project
    rows = []
    for entry in (e.strip() for e in proj.revision_history.split(";")):
        if not entry:
            continue
        words = entry.split(None, 2)
        rev = words[0]
        when = words[1] if len(words) > 1 else ""
        what = words[2] if len(words) > 2 else ""
        if when and not when[:1].isdigit():  # no date given: the rest is the description
            when, what = "", " ".join(words[1:])
        rows.append(RevisionRow(rev, when or DASH, what or DASH, DASH, DASH))
    current = proj.revision or DASH
    if not any(r.revision == current for r in rows):
        rows.append(
            RevisionRow(
                current,
                date or DASH,
                "this calculation",
                text_or_dash(proj.prepared_by),
                text_or_dash(proj.checked_by),
            )
        )
    return tuple(rows)


def operator_text(op: OperatorPressureCheck | None, detail: bool = True) -> tuple[str, str]:
    """(statement, css) of the peak chamber pressure against the operator rating; a blank
    rating is not checked (compliance.operator: no standard gives one to assume).
    ``detail`` False: without the explanation of the end-of-stroke surge (a stack's
    page 1; section 1.2 gives it), the face pressure only where it is above the rating."""
    if op is None:
        return "", ""
    surge = ""
    if detail and op.closing_time is not None and op.peak_time >= op.closing_time:
        surge = (
            f" The peak comes {fmt_sig(op.peak_time - op.closing_time, 2)} s after the rams meet: "
            "the close line's fluid, still moving, is stopped by the ram at its end stop and "
            "lifts the chamber above the supply for a moment (water hammer), then settles to "
            f"the supply's {fmt_p(op.static_pressure)}."
        )
    sea = ""
    if op.ambient_pressure:
        sea = f", {fmt_p(op.peak_pressure - op.ambient_pressure)} above the sea at the BOP"
    peak = (
        f"Peak close-chamber pressure {fmt_pressure(op.peak_pressure)}{sea} "
        f"({scenario_title(op.scenario)}, t = {fmt_time(op.peak_time)})"
    )
    face = detail or op.face_above_rating
    if face and op.face_peak_pressure is not None and op.face_peak_time is not None:
        # the force figures include it (simulation.model.face_pressures): say it here too
        surge += (
            f" At the piston face the end-stop water hammer reaches "
            f"{fmt_pressure(op.face_peak_pressure)} (t = {fmt_time(op.face_peak_time)}): the "
            "lumped face impedance's estimate (Joukowsky) of a transient the chamber does "
            "not hold"
        )
        surge += (
            ", ABOVE the rating: confirm with the OEM that the operator is rated for it, or "
            "run Solver.line_segments to resolve the wave."
            if op.face_above_rating
            else "."
        )
    if op.rated_pressure is None or op.passed is None:
        return (
            f"{peak}: NOT CHECKED against the operator's rating, which the workbook does not "
            "give: enter Cylinder.operator_rated_pressure from the OEM data sheet (no "
            f"standard sets one to assume; API Spec 16A tests at 1.5 x the OEM's).{surge}",
            "fail",
        )
    verdict = "within" if op.passed else "ABOVE"
    text = f"{peak}, {verdict} the operator rated pressure {fmt_pressure(op.rated_pressure)}."
    ok = op.passed and not op.face_above_rating
    return text + surge, "pass" if ok else "fail"


def required_volume_note(build: BuildResult) -> str:
    """What the accumulator table's required volume is, with its terms."""
    if not build.accumulator:
        return ""
    closes = [
        r.close_volume
        for r in build.scenarios.values()
        if r.operation == "close" and r.close_volume is not None
    ]
    opening = next((r for r in build.scenarios.values() if r.operation == "open"), None)
    if not closes:
        return ""
    close = fmt_volume(max(closes))
    if opening is not None and opening.close_volume:
        terms = (
            f"close, open and close again: 2 x {close} (the larger simulated close) + "
            f"{fmt_volume(opening.close_volume)} (the simulated opening)"
        )
    else:
        terms = f"one close: {close} (the larger simulated close)"
    return (
        f"Required volume: the fluid the bank must deliver for this function, {terms}, "
        f"= {fmt_volume(build.accumulator[0].required_volume)}. Usable volume: what the bank "
        "delivers between its charge and the pressure required, under each gas model; liquid "
        "stored at charge: the control fluid (liquid, not gas) the bank holds at its charge "
        "pressure (the bottles' nominal gas volume less the gas volume at charge), of which "
        "the usable volume is the part delivered."
    )
