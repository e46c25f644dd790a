"""One builder per report section: BuildResult pieces -> rows of finished strings.

Each builder takes the typed result of one stage (a check, a margin, the shear check, the
accumulator check, the echo of the workbook) and returns frozen rows that hold nothing but
strings, booleans and tuples; :mod:`bopreport.report.context` assembles them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from bopreport.report.figures import CURVE, figure_key, figure_plan
from bopreport.report.format import (
    DASH,
    SECONDARY_MARK,
    fmt_limit,
    fmt_percent,
    fmt_pressure,
    fmt_time,
    fmt_volume,
    or_dash,
    plural,
    prefs,
    scenario_order,
    scenario_short,
    scenario_title,
)
from bopreport.text.findings import reason_text, sentence
from bopreport.text.outcome import message as run_message
from bopreport.text.warnings import run_text

if TYPE_CHECKING:
    from bopreport.outcome import (
        AccumulatorCheck,
        BuildResult,
        Check,
    )
    from bopreport.simulation.results import Result

_QUANTITY = {
    "response_time": "response time (to seal-off)",
    "closing_time": "closing time (rams meet)",
}


@dataclass(frozen=True)
class Field:
    label: str
    value: str
    css: str = ""


# =========================================================================== result facts
# The only place that reads a simulation Result for the report (bopreport.simulation.results).


@dataclass(frozen=True)
class Facts:
    closed: bool
    sealed: bool
    stalled: bool
    closing_time: float | None
    seal_time: float | None
    message: str
    close_volume: float | None  # fluid into the pressurised chamber [m^3]
    peak_close_pressure: float | None
    min_supply_pressure: float | None
    solver: dict[str, Any]
    warnings: tuple[str, ...]
    termination: str = ""
    opening: bool = False
    # peak gauge pressure of the chamber the run pressurises: the close chamber when
    # closing, the open chamber when opening (the close chamber then vents) [Pa]
    peak_pressurised_pressure: float | None = None


def result_facts(result: Result) -> Facts:
    """What the report prints of one simulation, in the contract's names and units."""
    d = result.to_dict(message="", warnings=())  # docs/contract.md section 3 (its numbers only)
    return Facts(
        closed=bool(result.closed),
        sealed=result.seal_time is not None,
        stalled=bool(result.stalled),
        closing_time=result.closing_time,
        seal_time=result.seal_time,
        message=run_message(result, prefs()),
        close_volume=result.close_volume,
        peak_close_pressure=d["peak_close_pressure_pa"],
        min_supply_pressure=d["min_supply_pressure_pa"],
        solver={k: v for k, v in d["solver"].items() if v is not None},
        warnings=run_text(result, prefs()),
        termination=d["termination"],
        opening=result.operation == "open",
        peak_pressurised_pressure=(
            _finite_peak(result.peaks.get("peak_open_pressure"))
            if result.operation == "open"
            else d["peak_close_pressure_pa"]
        ),
    )


def _finite_peak(value: float | None) -> float | None:
    """A peak the report can print: None for a missing or non-finite value."""
    if value is None or not math.isfinite(value):
        return None
    return float(value)


# =========================================================================== summary


@dataclass(frozen=True)
class CheckRow:
    standard: str
    edition: str
    clause: str
    scenario: str  # short: "1", "2"
    quantity: str
    limit: str  # "30 s" (with a dagger when from a secondary source)
    value: str  # "7.43 s" or "not reached"
    margin: str  # "75.2 %" or DASH
    status: str  # "PASS" | "FAIL"
    status_class: str  # "pass" | "fail"
    secondary: bool
    applies_to: str
    message: str
    note: str
    wording: str = ""  # "shall" | "should" | "not known" | "workbook row"
    evidence: str = ""  # "primary" | "secondary" | "no source" | "workbook row"
    source: str = ""


CHECKS_EMPTY = "No limit applies to this stack type, preventer and bore: compliance is not shown."
SECONDARY_NOTE = (
    f"{SECONDARY_MARK} Limit not read in the standard's own text: restated by a secondary "
    "source (a compilation, a checklist, a book or the thesis), or, marked 'no source', an "
    "earlier edition's number assumed unchanged; no clause number was found. Section 5.6 "
    "gives each row's edition, wording and source (docs/standards.md). Override a row on "
    "the workbook's Limits sheet."
)
_EVIDENCE = {"primary": "primary", "secondary": "secondary", "none": "no source"}


def _evidence(c: Check) -> tuple[str, str]:
    """(wording, evidence mark) of a check's limit; a Limits sheet row is the user's own.
    A limit an engineer confirmed against the standard's text says by whom."""
    if not c.evidence:
        by = f"; confirmed by {c.confirmed_by}" if c.confirmed_by else ""
        return "workbook row", "workbook row" + by
    if c.confirmed_by:
        # read in the standard's own text by the engineer: what shipped as secondary (or
        # unsourced) evidence is now primary, on their name (compliance.limits.confirmed_row)
        return c.wording or "not known", f"primary: read by {c.confirmed_by}"
    return c.wording or "not known", _EVIDENCE.get(c.evidence, c.evidence)


def governing_check(checks: Sequence[Check]) -> Check | None:
    """The tightest of a function's checks: the strictest failing limit (the one the stall
    statement and the search quote), else the smallest margin; None without checks."""
    if not checks:
        return None
    failing = [c for c in checks if not c.passed]
    if failing:
        return min(failing, key=lambda k: (k.limit, k.margin or 0.0))
    return min(checks, key=lambda k: (k.margin or 0.0, k.limit))


def check_row(c: Check) -> CheckRow:
    """One compliance check: limit, value, margin and verdict."""
    limit = fmt_limit(c.limit)
    if c.secondary_source:
        limit = f"{limit} {SECONDARY_MARK}"
    if c.value is None:
        what = "closing time" if c.quantity == "closing_time" else "seal time"
        value = f"not reached ({what})"
    else:
        value = fmt_time(c.value)
    return CheckRow(
        standard=c.standard,
        edition=c.edition,
        clause=c.clause,
        scenario=scenario_short(c.scenario),
        quantity=_QUANTITY.get(c.quantity, c.quantity),
        limit=limit,
        value=value,
        margin=or_dash(c.margin, fmt_percent),
        status="PASS" if c.passed else "FAIL",
        status_class="pass" if c.passed else "fail",
        secondary=c.secondary_source,
        applies_to=c.applies_to,
        message=c.message,
        note=c.note,
        wording=_evidence(c)[0],
        evidence=_evidence(c)[1],
        source=c.source,
    )


@dataclass(frozen=True)
class ScenarioRow:
    id: str
    title: str
    run: bool
    status: str  # "closed and sealed" | "closed, no seal" | "STALLED" | "not run"
    status_class: str  # "pass" | "fail" | "info"
    closing_time: str
    seal_time: str
    close_volume: str  # fluid into the pressurised chamber
    peak_close_pressure: str  # peak of the pressurised chamber (open chamber when opening)
    min_supply_pressure: str
    message: str
    stalled: bool
    chamber: str = ""  # the pressurised chamber: "close chamber" | "open chamber"


def _status(f: Facts, opening: bool) -> tuple[str, str]:
    """The scenario's status word and its css class."""
    if f.termination == "not_credited":
        return "NOT CREDITED", "fail"
    if f.stalled or not f.closed:
        return ("STALLED" if f.stalled else "DID NOT OPEN" if opening else "DID NOT CLOSE"), "fail"
    if opening:
        # No seal-off when opening: the operation ends when the ram is fully open.
        return "opened", "pass"
    if not f.sealed:
        return "closed, no seal-off", "fail"
    return "closed and sealed", "pass"


def _run_row(sid: str, result: Result) -> ScenarioRow:
    f = result_facts(result)
    opening = result.operation == "open"
    status, css = _status(f, opening)
    no_seal = DASH if opening else "not reached"  # an opening has no seal-off
    return ScenarioRow(
        id=sid,
        title=scenario_title(sid),
        run=True,
        status=status,
        status_class=css,
        closing_time="not reached" if f.closing_time is None else fmt_time(f.closing_time),
        seal_time=no_seal if f.seal_time is None else fmt_time(f.seal_time),
        close_volume=or_dash(f.close_volume, fmt_volume),
        peak_close_pressure=or_dash(f.peak_pressurised_pressure, fmt_pressure),
        min_supply_pressure=or_dash(f.min_supply_pressure, fmt_pressure),
        message=f.message,
        stalled=f.stalled or not f.closed,
        chamber="open chamber" if opening else "close chamber",
    )


def _not_run_row(sid: str, reason: str) -> ScenarioRow:
    return ScenarioRow(
        id=sid,
        title=scenario_title(sid),
        run=False,
        status="not run",
        status_class="info",
        closing_time=DASH,
        seal_time=DASH,
        close_volume=DASH,
        peak_close_pressure=DASH,
        min_supply_pressure=DASH,
        message=reason,
        stalled=False,
    )


def scenario_rows(
    build: BuildResult, statements: dict[str, str] | None = None
) -> tuple[list[ScenarioRow], list[Field], list[str]]:
    """The scenario table, the stall statements and the not-run statements.

    ``statements``: scenario id -> the stall statement in the user's units,
    printed instead of the solver's message.
    """
    statements = statements or {}
    rows = [_run_row(sid, build.scenarios[sid]) for sid in scenario_order(build.scenarios)]
    stalls = []
    for r in rows:
        run = build.scenarios[r.id]
        c = run.shear_credit
        if r.stalled:
            label = "Not credited" if run.termination == "not_credited" else "Stall"
            why = statements.get(r.id) or r.message or "the ram did not close"
            stalls.append(Field(label, f"{r.title}: {why}"))
        elif run.operation == "close" and run.seal_time is None and r.id in statements:
            stalls.append(Field("No seal", f"{r.title}: {statements[r.id]}"))
        elif c is not None and c.dynamic_credit:  # said beside the stalls
            stalls.append(Field("Credited by the research option only", f"{r.title}: {r.message}"))
    not_run = []
    for sid, reason in build.skipped.items():
        not_run.append(f"{scenario_title(sid)}: not run: {reason}")
        rows.append(_not_run_row(sid, reason))
    return rows, stalls, not_run


# =========================================================================== accumulator


@dataclass(frozen=True)
class AccumulatorRow:
    gas_model: str
    required_volume: str
    usable_volume: str
    stored_volume: str
    pressure_after: str
    required_pressure: str
    volume_margin: str
    status: str
    status_class: str
    message: str


def accumulator_row(a: AccumulatorCheck) -> AccumulatorRow:
    """Usable against required bank volume for one gas model."""
    return AccumulatorRow(
        gas_model=a.gas_model,
        required_volume=fmt_volume(a.required_volume),
        usable_volume=fmt_volume(a.usable_volume),
        stored_volume=fmt_volume(a.stored_volume),
        pressure_after="bank empties"
        if a.pressure_after is None
        else fmt_pressure(a.pressure_after),
        required_pressure=fmt_pressure(a.required_pressure),
        volume_margin=or_dash(a.volume_margin, fmt_percent),
        status="PASS" if a.passed else "FAIL",
        status_class="pass" if a.passed else "fail",
        message=accumulator_message(a),
    )


def accumulator_message(a: AccumulatorCheck) -> str:
    """compliance.accumulator's words for one gas model in the report's units (the
    formatter of its results.json message, text.findings "accumulator_check")."""
    return sentence(a.finding(), prefs())


def verdict_words(build: BuildResult) -> str:
    """The verdict's reason in the report's units: the parts the checks composed, each
    record said by the formatter that wrote results.json's reason."""
    if not build.verdict_parts:
        return build.verdict_reason
    return reason_text(build.verdict_parts, prefs())


def accumulator_absent(build: BuildResult) -> str:
    """Why there is no accumulator table ("" when there is one)."""
    if build.accumulator:
        return ""
    if build.parameters.supply.mode == "regulated":
        return (
            "The supply is a regulated manifold (supply_mode = regulated): the accumulator "
            "bank is not modelled and not checked."
        )
    return "No accumulator check was made."


# =========================================================================== plots


@dataclass(frozen=True)
class FigureRef:
    key: str  # key into the figures mapping given to render_pdf
    number: str  # "3"
    caption: str
    css: str = ""


@dataclass(frozen=True)
class PlotSection:
    title: str
    run: bool
    reason: str
    figures: tuple[FigureRef, ...]


# figure kind -> its css class: the response is drawn at 2/3 of the text width and the
# other figures of a scenario narrower, so that a response and the scenario's force
# breakdown stand on one page (no half-empty figure pages)
_FIGURE_CSS = {"response": "response"}


def plot_sections(
    build: BuildResult, statements: dict[str, str] | None = None, first: int = 1
) -> tuple[tuple[PlotSection, ...], tuple[FigureRef, ...]]:
    """The closing curves (they open section 3, filling the page after section 2), then
    one section per scenario with its figures in order (response, forces, supply);
    numbered in that order from ``first`` (after section 2.6's sequence timelines)."""
    sections: list[PlotSection] = []
    number = first - 1 + len(build.curves)  # the curves open section 3
    statements = statements or {}
    for sid in scenario_order(build.scenarios):
        refs = []
        for kind, caption, css in figure_plan(build.scenarios[sid], statements.get(sid)):
            number += 1
            refs.append(
                FigureRef(
                    figure_key(sid, kind),
                    str(number),
                    f"{scenario_title(sid)}. {caption}",
                    css or _FIGURE_CSS.get(kind, "pair"),
                )
            )
        sections.append(PlotSection(scenario_title(sid), True, "", tuple(refs)))
    for sid, reason in build.skipped.items():
        # the reason alone: the template says "Not run:"
        sections.append(PlotSection(scenario_title(sid), False, reason, ()))
    curves = []
    for number, curve in enumerate(build.curves, start=first):
        limit = (
            f" The horizontal line is the governing limit, {curve.governing_label}."
            if curve.governing_limit is not None
            else " No limit applies, so none is drawn."
        )
        curves.append(
            FigureRef(
                figure_key(curve.scenario, CURVE),
                str(number),
                f"{scenario_title(curve.scenario)}. Closing and seal time against the regulator "
                f"set point ({plural(len(curve.pressures), 'simulation')}).{limit} Pressures at "
                "which the "
                "ram stalls are marked on the axis as 'stall' and carry no time.",
            )
        )
    return tuple(sections), tuple(curves)


# =========================================================================== sign-off


@dataclass(frozen=True)
class SignOff:
    role: str
    name: str


def signoff(build: BuildResult) -> tuple[SignOff, ...]:
    """The FAT/SAT sign-off rows; only the preparer and checker come from the workbook."""
    proj = build.parameters.project
    return (
        SignOff("Prepared", proj.prepared_by),
        SignOff("Checked", proj.checked_by),
        SignOff("Approved", ""),
        SignOff("FAT witness", ""),
        SignOff("SAT witness", ""),
    )
