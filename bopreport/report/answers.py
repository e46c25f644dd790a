"""The one answer on the regulator pressure, in words and the user's units.

:class:`~bopreport.outcome.ScenarioAnswer` is computed once (``compliance.answers``);
this module writes it for page 1, the margins section, the stall statement and the
command line, so each place prints the same figures in the same words.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from bopreport.report.format import (
    UnitPrefs,
    fmt_flow,
    fmt_force,
    fmt_len,
    fmt_limit,
    fmt_p,
    fmt_pressure,
    fmt_time,
    prefs,
    report_prefs,
)
from bopreport.text.outcome import message as run_message

if TYPE_CHECKING:
    from bopreport.inputs import LoadedWorkbook
    from bopreport.outcome import BuildResult, Check, ScenarioAnswer
    from bopreport.parameters import Parameters
    from bopreport.simulation.results import Result

SEARCH_LABEL = "Set point that closes and seals within the limit (dynamic search: the answer)"
QS_LABEL = (
    "Quasi-static estimate at the regulator (thesis eq. 48/49 at the limit's average flow: "
    "an intermediate term, not a bound)"
)


def unit_prefs(loaded: LoadedWorkbook, beside: bool = False) -> UnitPrefs:
    """The report's one unit system (``format.report_prefs``: Project.units, else the
    units the user entered); ``beside`` adds the other system's figure (command line)."""
    return report_prefs(loaded, beside)


def entered_unit(loaded: LoadedWorkbook, key: str) -> str:
    """The unit ``Sheet.key`` was entered in ("" when blank or not found)."""
    sheet, _, name = key.partition(".")
    for es in loaded.echo:
        if es.name == sheet:
            for row in es.rows:
                if row.key == name and row.entered != "":
                    return row.unit or ""
    return ""


def set_point_needed(a: ScenarioAnswer) -> str:
    """The dynamic search's answer: ``1361 psi (93.83 bar)`` or why there is none."""
    if a.search == "found" and a.set_point_needed is not None:
        return fmt_pressure(a.set_point_needed)
    if a.search == "none_up_to_ceiling" and a.search_ceiling is not None:
        return f"none up to {fmt_pressure(a.search_ceiling)} (the search ceiling)"
    if a.search == "no_limit":
        return "not searched: no limit applies"
    return "not searched by simulate: bopreport build runs the search"


def quasi_static(a: ScenarioAnswer) -> str:
    """``2946 psi (203.1 bar) at 20.0 gpm``: the requirement and the flow it counts."""
    return f"{fmt_pressure(a.quasi_static_required)} at {fmt_flow(a.operating_flow)}"


def limit_words(a: ScenarioAnswer) -> str:
    return fmt_limit(a.governing_limit) if a.governing_limit is not None else "no limit"


def supply_words(a: ScenarioAnswer) -> str:
    """The supply at pipe contact and at the end of the stroke, and why it is low ("")."""
    parts = []
    if a.supply_at_contact is not None:
        bank = f", bank {fmt_p(a.bank_at_contact)}" if a.bank_at_contact is not None else ""
        parts.append(f"at pipe contact {fmt_p(a.supply_at_contact)} at the regulator{bank}")
    if a.supply_at_end is not None:
        where = "where the ram stopped" if a.end_event != "closed" else "at the end of stroke"
        bank = f", bank {fmt_p(a.bank_at_end)}" if a.bank_at_end is not None else ""
        parts.append(f"{where} {fmt_p(a.supply_at_end)} at the regulator{bank}")
    text = "; ".join(parts)
    if a.droop:
        text += (
            f". Below the {fmt_p(a.set_point)} set point because the bank has delivered the "
            "fluid for the stroke and its gas has expanded: a regulator cannot give more "
            "than the bank behind it holds"
        )
    return text


def answer_line(a: ScenarioAnswer) -> str:
    """One line for the command line: the set point and the one answer (page 1's)."""
    return f"set point {fmt_p(a.set_point)}; {headline_label(a)}: {headline(a)}"


def stall_statement(result: Result, params: Parameters, a: ScenarioAnswer | None) -> str:
    """Why the ram stopped, in the user's units, ending with the one answer.

    Falls back to the solver's own message when the run has no stall balance.
    """
    qs = result.quasi_static
    x = result.series.get("x")
    # only a ram that came to rest has a force balance to state; a slow ram that ran out
    # of time keeps the solver's own words (simulation.diagnostics)
    if result.termination != "stalled" or not qs or x is None or not len(x):
        return run_message(result, prefs())
    if "available_force" not in qs:
        return run_message(result, prefs())
    stroke = params.cylinder.stroke
    n = params.cylinder.operator_count
    each = f" per operator ({n} operators)" if n > 1 else ""
    travel = float(x[-1]) if result.operation == "close" else stroke - float(x[-1])
    where = f"the ram stopped at {fmt_len(max(travel, 0.0), 3)} of its {fmt_len(stroke, 3)}"
    where += " stroke"
    resisting = qs["resisting_force"]
    given = (
        f"the supply gave {fmt_force(qs['available_force'])} at "
        f"{fmt_p(qs['regulator_pressure'])} at the regulator"
    )
    shear = qs.get("peak_shear_force")
    if shear is not None and result.event_time("contact") is not None:
        text = (
            f"cannot shear: {where}, in the pipe. Shearing needs {fmt_force(shear + resisting)}"
            f"{each} (peak shear {fmt_force(shear)} plus {fmt_force(resisting)} "
            f"friction, well and back pressure); {given}"
        )
    else:
        text = (
            f"does not {result.operation}: {where}. Moving it needs "
            f"{fmt_force(resisting)}{each} against break-away friction, well and back "
            f"pressure; {given}"
        )
    if a is not None:  # the one answer (headline), as page 1's table gives it
        text += f". The {headline_label(a)}: {headline(a)}"
        supply = supply_words(a)
        if a.droop and supply:
            text += f". Supply {supply}"
    return text


def stall_statements(build: BuildResult) -> dict[str, str]:
    """Scenario id -> the stall statement, for every closing run that did not close."""
    by_id = {a.scenario: a for a in build.answers}
    out = {}
    for sid, r in build.scenarios.items():
        if r.operation != "close":
            continue
        if not r.closed:
            out[sid] = stall_statement(r, build.parameters, by_id.get(sid))
        elif r.seal_time is None:
            out[sid] = no_seal_statement(r, by_id.get(sid))
    return out


def check_message(c: Check, statements: Mapping[str, str]) -> str:
    """A check's outcome in words; a stalled scenario's refers to its stall statement."""
    if c.value is not None or c.scenario not in statements:
        return c.message
    what = "closing time" if c.quantity == "closing_time" else "seal time"
    return (
        f"the ram did not reach its {what}: fails the {fmt_limit(c.limit)} limit "
        "(it stalled: see the stall statement in section 1)"
    )


def no_seal_statement(result: Result, a: ScenarioAnswer | None) -> str:
    """Why a ram that closed has no seal time, in the user's units."""
    p = result.series.get("p_close_chamber")
    if result.seal_pressure is None or p is None or not len(p):
        return run_message(result, prefs())
    text = f"closed in {fmt_time(result.closing_time or 0.0)}; no seal time: "
    if a is not None and a.bank_at_end is not None and a.droop:
        text += f"the bank fell to {fmt_p(a.bank_at_end)} by the end of stroke and "
    text += (
        f"the close chamber reached only {fmt_p(float(p[-1]))}; sealing needs "
        f"{fmt_p(result.seal_pressure)} there"
    )
    if a is not None and a.droop:
        text += f", which the bank can no longer give through the {fmt_p(a.set_point)} regulator"
    return text


# ------------------------------------------------------------------ the headline answer
# "What pressure closes (shears) and seals it?" has one answer on page 1 and the command
# line: the dynamic search's set point (studies.regulator), or, when it finds none up to
# its ceiling, that ceiling with the quasi-static estimate beside it (an estimate: the
# search can seal below it, a simulated close being faster than the limit's average flow
# and carried by the ram's momentum). Every other pressure is an intermediate term of
# the method pages (report.pressure).


def headline_label(a: ScenarioAnswer) -> str:
    """``set point that closes, shears and seals within 30 s (dynamic search)``."""
    verbs = "closes, shears and seals" if a.scenario == "scenario_2" else "closes and seals"
    return f"set point that {verbs} within {limit_words(a)} (dynamic search)"


def headline(a: ScenarioAnswer) -> str:
    """The one answer: ``3579 psi``, or ``above the ceiling 3000 psi; the quasi-static
    estimate is 4508 psi``, or why there was no search, with the estimate."""
    estimate = f"the quasi-static estimate is {fmt_p(a.quasi_static_required)}"
    if a.search == "found" and a.set_point_needed is not None:
        return fmt_pressure(a.set_point_needed)
    if a.search == "none_up_to_ceiling" and a.search_ceiling is not None:
        return f"above the ceiling {fmt_p(a.search_ceiling)}; {estimate}"
    if a.search == "no_limit":
        return f"not searched, no limit applies; {estimate}"
    return f"not searched by simulate (bopreport build searches it); {estimate}"
