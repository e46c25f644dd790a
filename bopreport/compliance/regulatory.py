"""The quantities 30 CFR 250.731(a)(4)/(5) asks a BOP's documentation to state.

250.731(a)(4) (primary, eCFR): "control fluid volumes needed to close, seal, and open each
component"; (a)(5): "regulator settings needed to achieve an effective seal of each ram
BOP under maximum anticipated surface pressure (MASP)". Nothing new is computed here: the
volumes are read from the simulated scenarios, the settings from the pressure margins
(``studies.regulator``) already found. With ``Well.masp`` given, the pipeline runs the
closing scenarios and the search again with the MASP as the bore pressure at the ram and
passes those; blank, the well pressure (``Well.well_pressure``) stands in for the MASP,
and the note says so in words.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from bopreport.compliance.checks import check_time
from bopreport.compliance.limits import (
    applicable_limits,
    limits_in_set,
    merge_limits,
    shipped_limits,
)
from bopreport.compliance.sizing import bank_reading
from bopreport.constants import PSI
from bopreport.outcome import PressureMargin, RegulatoryQuantities, RegulatoryRow
from bopreport.outcome.stack import (
    FunctionCheck,
    FunctionRow,
    SequenceResult,
    SequenceStepResult,
)
from bopreport.parameters import Parameters, StackFunction
from bopreport.simulation.requirement import ambient_pressures
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import CLOSING, OPENING

_SETTING = (
    "The minimum regulator setting is the lowest set point at which the simulated ram closes "
    "and seals within the strictest applicable limit at that pressure (Brent's method on "
    "full simulations); the quasi-static pressure is thesis eq. 48/49 at the operating flow."
)
MASP_NOTE = (
    "MASP: the workbook gives no maximum anticipated surface pressure (Well.masp is blank), "
    "so its well pressure (Well.well_pressure) stands in for it. " + _SETTING
)
MASP_GIVEN_NOTE = (
    "MASP: the workbook's Well.masp, taken as the bore pressure at the ram; the volumes and "
    "settings here are from closing runs and a search at it (the verdict's runs, section 1, "
    "are at Well.well_pressure). " + _SETTING
)


def seal_volume(result: Result) -> float | None:
    """Fluid into the close chamber from the command to seal-off [m^3]; None: no seal."""
    if result.seal_time is None or "V_chamber_in" not in result.series:
        return None
    return float(np.interp(result.seal_time, result.t, result.series["V_chamber_in"]))


def regulatory_quantities(
    params: Parameters, results: dict[str, Result], margins: tuple[PressureMargin, ...]
) -> RegulatoryQuantities:
    """One row per closing scenario that ran: volumes to close, seal and open; settings.

    ``params``, ``results`` and ``margins`` are at the MASP when ``Well.masp`` is given
    (the pipeline's :func:`bopreport.studies.paths.replace_path` of the well pressure)."""
    opening = results.get(OPENING)
    open_volume = opening.close_volume if opening is not None else None
    by_scenario = {m.scenario: m for m in margins}
    rows = []
    for sid in (s for s in CLOSING if s in results):
        r, m = results[sid], by_scenario.get(sid)
        rows.append(
            RegulatoryRow(
                scenario=sid,
                close_volume=r.close_volume,
                seal_volume=seal_volume(r),
                open_volume=open_volume,
                seal_pressure=r.seal_pressure,
                minimum_regulator_pressure=None if m is None else m.minimum_regulator_pressure,
                quasi_static_pressure=None if m is None else m.required_pressure,
                governing_limit=None if m is None else m.governing_limit,
            )
        )
    masp = params.well.masp
    note = MASP_NOTE if masp is None else MASP_GIVEN_NOTE
    return RegulatoryQuantities(params.well.well_pressure, tuple(rows), note, masp)


# --------------------------------------------------------------- the stack's functions[]

MASP_BASIS = (
    "Well.well_pressure: Well.masp is blank, so the well pressure stands in for the "
    "maximum anticipated surface pressure"
)
MASP_GIVEN_BASIS = "Well.masp: the maximum anticipated surface pressure the workbook gives"
RELATIVE_LIMIT = "choke / kill valve not slower than the fastest ram"
RELATIVE_SOURCE = (
    "API Std 53: choke and kill valve response time not to exceed the minimum observed "
    "ram BOP close response time (clause to be confirmed); restated by the API RP 16E / "
    "Spec 16D checklists of docs/standards.md, sources 3 and 4 (secondary)"
)


def _head(params: Parameters, bank: str) -> tuple[float, str]:
    """What a function's static pressure gains at its regulator [Pa] and in words: the
    sea head at a subsea bank, the sea head less the control-fluid column at a surface
    bank of a subsea stack (compliance.sizing.bank_reading), the sea at the stack when
    the function names no bank."""
    stack = params.stack
    row = next((b for b in (stack.banks if stack else ()) if b.name == bank), None)
    if row is not None:
        reading = bank_reading(row, params)
        return reading.floor_head, reading.head_label
    _, sea = ambient_pressures(params)
    return sea, "sea head"


def _plus(head: float, label: str) -> str:
    return f" + {label} {head / PSI:.0f} psi" if head else ""


def _static_setting(
    f: StackFunction,
    closing_ratio: float | None,
    mopflps: float | None,
    masp: float,
    head: float,
    label: str,
) -> tuple[float | None, str]:
    """The regulator setting that seals a function statically [Pa], and its basis."""
    static = "static: line losses at flow are not in it"
    if f.kind == "ram":
        if closing_ratio is None or mopflps is None:
            gaps = [
                n for n, v in (("closing_ratio", closing_ratio), ("mopflps", mopflps)) if v is None
            ]
            return None, f"not computed: {', '.join(gaps)} not given (OEM data)"
        return (
            mopflps + masp / closing_ratio + head,
            f"MOPFLPS + MASP / closing ratio{_plus(head, label)} (the OEM closing-ratio rule, "
            f"docs/standards.md); {static}",
        )
    if f.kind in ("annular", "valve", "connector") and f.closing_pressure is not None:
        what = (
            "the OEM chart's closing pressure at the pipe size (Functions closing_pressure); "
            "30 CFR 250.731(a)(5) asks this of ram BOPs"
            if f.kind == "annular"
            else "the pressure to operate (Functions closing_pressure)"
        )
        return f.closing_pressure + head, f"{what}{_plus(head, label)}; {static}"
    return None, "not computed: no closing_pressure given (OEM data)"


def _static_volumes(f: StackFunction) -> tuple[float | None, float | None, str]:
    """Close and open volume per unit [m^3] from the row: the OEM volumes, else a ram's
    piston, rod and stroke (swept volumes; dead volume not included)."""
    close, open_ = f.close_volume, f.open_volume
    how = "Functions close_volume / open_volume (OEM data)"
    if f.piston_diameter is not None and f.stroke is not None and (close is None or open_ is None):
        area = math.pi / 4.0 * f.piston_diameter**2
        rod = math.pi / 4.0 * (f.rod_diameter or 0.0) ** 2
        if close is None:
            close = area * f.stroke
        if open_ is None and f.rod_diameter is not None:
            open_ = (area - rod) * f.stroke
        how = (
            "swept by the piston over the stroke (pi/4 D^2 s; open: less the rod), where not given"
        )
    return close, open_, how


def _seal_volume(close: float | None, seal_pressure: float | None, bulk: float) -> float | None:
    """The close volume and the fluid that compresses it to the seal pressure, V (1 + p/K)."""
    if close is None or seal_pressure is None:
        return None
    return close * (1.0 + seal_pressure / bulk)


def _latest_close(results: dict[str, Result]) -> tuple[str, Result] | None:
    """The closing scenario that seals last (one that did not seal counts as latest)."""
    ran = [(sid, results[sid]) for sid in CLOSING if sid in results]
    if not ran:
        return None
    return max(ran, key=lambda p: math.inf if p[1].seal_time is None else p[1].seal_time)


def _own_row(params: Parameters) -> StackFunction:
    rows = [f for f in params.functions if f.simulated]
    if rows:
        return rows[0]
    name = params.project.function or "simulated function"
    return StackFunction(name, params.project.preventer, simulated=True)


def _feeds(params: Parameters) -> dict[str, str]:
    stack = params.stack
    regulators = {r.name: r.bank for r in (stack.regulators if stack else ())}
    return {
        f.supply.strip(): regulators.get(f.supply.strip(), f.supply.strip())
        for f in params.functions
    }


def function_rows(
    params: Parameters,
    results: dict[str, Result],
    margins: tuple[PressureMargin, ...],
    sequences: Sequence[SequenceResult] = (),
) -> tuple[FunctionRow, ...]:
    """The 30 CFR 250.731(a)(4)/(5) table of the stack: a row per Functions-sheet row (and
    the workbook's own function when no row is marked ``simulated``), then the relative
    limit on the valves. Empty without a Functions sheet (a one-function workbook's
    results.json does not change). A function with its own workbook that a sequence
    stepped takes its times from those steps: the slowest close (its seal) and the
    slowest opening, each from its command on the bank as the steps before left it."""
    if not params.functions:
        return ()
    rows = list(params.functions)
    if not any(f.simulated for f in rows):
        rows.append(_own_row(params))
    feeds = _feeds(params)
    given = params.well.masp
    masp = params.well.well_pressure if given is None else given
    bulk = params.fluid.bulk_modulus
    quantities = regulatory_quantities(params, results, margins).rows
    stepped = _stepped(sequences)
    out = []
    for f in rows:
        bank = feeds.get(f.supply.strip(), "") if f.supply.strip() else ""
        head, label = _head(params, bank)
        close, open_, volumes = _static_volumes(f)
        if f.simulated:
            cr = f.closing_ratio if f.closing_ratio is not None else params.cylinder.closing_ratio
            mop = f.mopflps if f.mopflps is not None else params.supply.mopflps
        else:
            cr, mop = f.closing_ratio, f.mopflps
        setting, setting_basis = _static_setting(f, cr, mop, masp, head, label)
        seal = _seal_volume(close, setting, bulk)
        seal_how = "; seal: the close volume compressed to that setting (Fluid.bulk_modulus)"
        times = dict(closing_time_s=None, seal_time_s=None, opening_time_s=None, scenario="")
        if f.simulated:
            latest = _latest_close(results)
            opening = results.get(OPENING)
            if latest is not None:
                sid, r = latest
                times.update(closing_time_s=r.closing_time, seal_time_s=r.seal_time, scenario=sid)
            if opening is not None and opening.termination == "opened":
                times["opening_time_s"] = opening.closing_time
            basis = (
                "simulated: the workbook's own function, "
                f"{times['scenario'] or 'no closing scenario'} (the closing scenario that "
                "seals last) and the opening, each from rest on a full supply"
            )
            sim = [q for q in quantities if q.close_volume is not None]
            if sim and f.close_volume is None:
                close = max(q.close_volume for q in sim)  # type: ignore[type-var]
                seals = [q.seal_volume for q in sim if q.seal_volume is not None]
                seal = max(seals) if seals else None
                volumes, seal_how = "simulated (into the close chamber, the largest scenario)", ""
            if f.open_volume is None and quantities and quantities[0].open_volume is not None:
                open_ = quantities[0].open_volume
            found = [m.minimum_regulator_pressure for m in margins]
            at = (
                "the MASP (Well.masp; report 2.4)"
                if given is not None
                else (
                    "the well pressure, standing in for the MASP (Well.masp is blank; report 2.1)"
                )
            )
            if found and all(p is not None for p in found):
                setting = max(found)  # type: ignore[type-var]
                setting_basis = (
                    "simulated: the lowest set point at which every closing scenario closes and "
                    f"seals within the strictest limit at {at}"
                )
            elif found:  # the search found none: no static formula stands in for it
                setting = None
                setting_basis = (
                    "none found: up to the search ceiling (report 2.1) no set point closes and "
                    f"seals every closing scenario within the strictest limit at {at}"
                )
        elif f.workbook and f.function.strip() in stepped:
            closes, opens = stepped[f.function.strip()]
            slowest = max(closes, key=_seal_or_inf, default=None)
            if slowest is not None:
                step = slowest[1]
                times.update(closing_time_s=step.closing_time_s, seal_time_s=step.seal_time_s)
            slow_open = max(opens, key=lambda c: c[1].closing_time_s or math.inf, default=None)
            if slow_open is not None and slow_open[1].outcome == "PASS":
                times["opening_time_s"] = slow_open[1].closing_time_s
            where = "; ".join(
                f"sequence {q} step {s.step} ({s.action})" for q, s in (*closes, *opens)
            )
            basis = (
                "simulated in the stack's sequences (report 2.6): the slowest close "
                "and opening of its steps, each from its command on the bank as the steps "
                f"before left it ({where})"
            )
        elif f.closing_time is not None:
            times["closing_time_s"] = f.closing_time
            basis = "given: Functions closing_time (OEM data or a test record), not simulated"
        elif f.workbook:
            basis = (
                "not simulated: no sequence steps it (its one-function workbook runs as a "
                "Sequences step, report 2.6)"
            )
        else:
            basis = (
                f"not simulated: {f.kind} described inline on the Functions sheet; the stack's "
                "per-function simulation is not built yet"
            )
        out.append(
            FunctionRow(
                id=f.function.strip(),
                kind=f.kind,
                count=f.count,
                bank=bank,
                supply=f.supply.strip(),
                simulated=f.simulated,
                close_volume_m3=close,
                seal_volume_m3=seal,
                open_volume_m3=open_,
                volumes_basis=volumes + (seal_how if seal is not None else "; seal: not computed"),
                regulator_setting_to_seal_pa=setting,
                regulator_setting_basis=setting_basis,
                masp_pa=masp,
                masp_basis=MASP_BASIS if given is None else MASP_GIVEN_BASIS,
                times_basis=basis,
                **times,
            )
        )
    return kind_limits(relative_limit(tuple(out), _fastest_own(results)), params)


def kind_limits(rows: tuple[FunctionRow, ...], params: Parameters) -> tuple[FunctionRow, ...]:
    """Each ram's and annular's time against the response-time limits for its kind on
    this stack (stack type and bore: the workbook's; the limit set and Limits rows as
    for the simulated function). The simulated function's own checks are its scenarios'
    (results.json ``checks[]``), so its row takes none here.

    A function a sequence stepped compares its seal time with a response-time limit and
    its closing time with a closing-time limit, as a scenario does. A function with only
    a given closing time (Functions closing_time) compares it with closing-time limits;
    a response-time limit is then not applied, because a response time runs to seal-off
    (API Spec 16D) and reading a closing time as one would be optimistic."""
    p = params.project
    pool = merge_limits(params.limits, limits_in_set(shipped_limits(), p.limit_set))
    out = []
    for r in rows:
        if r.simulated or r.kind not in ("ram", "annular") or r.closing_time_s is None:
            out.append(r)
            continue
        given = r.times_basis.startswith("given")
        checks = []
        applicable = applicable_limits(pool, p.stack_type, r.kind, p.bore_size)
        if not applicable:  # e.g. a subsea annular: no public source gives a number
            checks.append(
                FunctionCheck(
                    f"response time of a {p.stack_type} {r.kind}",
                    r.seal_time_s,
                    None,
                    None,
                    "not known",
                    "none",
                    "",
                    f"not applied: no limit row applies to a {p.stack_type} {r.kind} of this "
                    "bore in the limit set (none ships without a public source); add one on "
                    "the Limits sheet with its source",
                )
            )
        for lim in applicable:
            standard = f"{lim.standard} {lim.edition.split(',')[0]}"
            name = f"{standard} {r.kind} {lim.quantity}".replace("_", " ")
            wording = lim.wording or "not known"
            evidence = lim.evidence or ("secondary" if lim.secondary_source else "primary")
            if given and lim.quantity == "response_time":
                checks.append(
                    FunctionCheck(
                        name,
                        None,
                        lim.limit,
                        None,
                        wording,
                        evidence,
                        lim.source,
                        "not applied: only a closing time is given (Functions closing_time); "
                        "a response time runs to seal-off, so a closing time read as one "
                        "would be optimistic (simulate the function in a sequence, or give "
                        "its seal time from a test record)",
                        standard,
                    )
                )
                continue
            (c,) = check_time(
                (lim,),
                r.id,
                None if given else r.seal_time_s,
                r.closing_time_s,
                stack_type=p.stack_type,
                preventer=r.kind,
                bore_size=p.bore_size,
            )
            checks.append(
                FunctionCheck(
                    name,
                    c.value,
                    c.limit,
                    c.passed,
                    wording,
                    evidence,
                    lim.source,
                    c.message,
                    standard,
                )
            )
        out.append(replace(r, checks=(*r.checks, *checks)))
    return tuple(out)


StepAt = tuple[str, SequenceStepResult]  # (sequence, step)


def _stepped(sequences: Sequence[SequenceResult]) -> dict[str, tuple[list[StepAt], list[StepAt]]]:
    """Function -> its close and open steps in the sequences that ran."""
    out: dict[str, tuple[list[StepAt], list[StepAt]]] = {}
    for seq in sequences:
        for s in seq.steps:
            closes, opens = out.setdefault(s.function, ([], []))
            (closes if s.action == "close" else opens).append((seq.id, s))
    return out


def _seal_or_inf(c: StepAt) -> float:
    """A close step's seal time; a step that did not seal is the slowest of all."""
    return c[1].seal_time_s if c[1].seal_time_s is not None else math.inf


def _fastest_own(results: dict[str, Result]) -> float | None:
    """The simulated ram's fastest close response time [s] over its closing scenarios
    (API Std 53's relative limit compares with the *minimum observed* ram close response
    time: the latest scenario, which its own row shows, would let a valve be slower)."""
    times = [results[sid].seal_time for sid in CLOSING if sid in results and results[sid].seal_time]
    return min(times, default=None)


def _response(row: FunctionRow) -> float | None:
    """A function's close response time [s]: its seal time when simulated (API 16D's
    response time runs to closure and seal-off, docs/standards.md), else its given
    closing time."""
    return row.seal_time_s if row.seal_time_s is not None else row.closing_time_s


def relative_limit(
    rows: tuple[FunctionRow, ...], fastest_own: float | None = None
) -> tuple[FunctionRow, ...]:
    """Each valve's check: its closing time not above the fastest ram's close response
    time (``fastest_own``: the simulated ram's fastest scenario, in place of the time its
    row shows); not applied (and said) when no valve time or no ram time is known."""
    rams = [
        (r.id, fastest_own if r.simulated and fastest_own is not None else _response(r))
        for r in rows
        if r.kind == "ram" and _response(r) is not None
    ]
    fastest = min(rams, key=lambda p: p[1], default=None)  # type: ignore[arg-type,return-value]
    out = []
    for r in rows:
        if r.kind != "valve":
            out.append(r)
            continue
        mine = r.closing_time_s
        if mine is None:
            check = FunctionCheck(
                RELATIVE_LIMIT,
                None,
                None if fastest is None else fastest[1],
                None,
                "should",
                "secondary",
                RELATIVE_SOURCE,
                "not applied: no closing time is known for this valve (valves are not "
                "simulated yet; give Functions closing_time from the OEM or a test record)",
            )
        elif fastest is None:
            check = FunctionCheck(
                RELATIVE_LIMIT,
                mine,
                None,
                None,
                "should",
                "secondary",
                RELATIVE_SOURCE,
                "not applied: no ram's close response time is known (no ram simulated or "
                "with a closing_time)",
            )
        else:
            ok = mine <= fastest[1]
            check = FunctionCheck(
                RELATIVE_LIMIT,
                mine,
                fastest[1],
                ok,
                "should",
                "secondary",
                RELATIVE_SOURCE,
                f"{mine:.2f} s {'within' if ok else 'SLOWER than'} the fastest ram, "
                f"'{fastest[0]}', {fastest[1]:.2f} s",
            )
        out.append(replace(r, checks=(*r.checks, check)))
    return tuple(out)
