"""The checks of a build: seal times against the limits, the shear methods against the
available pressure, and the final verdict with its reason.

What is compared with what (docs/model.md section 6): a limit whose ``quantity`` is
``"response_time"`` ("between activation and complete operation of a function, based on
BOP or valve closure and seal off") is compared with the *seal time*; a
``"closing_time"`` limit with the closing time (ram at full stroke). A check passes when
the time is at or below the limit ("within 30 seconds").
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence

from bopreport.compliance.limits import applicable_limits, describe_scope
from bopreport.compliance.requirement import (
    available_pressure,
    break_away_requirement,
    minimum_operating_available,
)
from bopreport.constants import INCH
from bopreport.hydraulics.shear_methods import SHEAR
from bopreport.outcome import (
    AccumulatorCheck,
    AccumulatorSizing,
    Check,
    ShearCheck,
    ShearMethodRow,
    Verdict,
)
from bopreport.parameters import Limit, Parameters
from bopreport.simulation.findings import Reason
from bopreport.simulation.results import Result
from bopreport.simulation.scenarios import CLOSING
from bopreport.text.findings import reason_text
from bopreport.text.outcome import message as run_message
from bopreport.text.outcome import pressure_text

# The closing scenarios, in order: each is checked against the limits.


def _validate_time(name: str, value: float | None) -> None:
    if value is not None and not (math.isfinite(value) and value >= 0.0):
        raise ValueError(f"{name} {value!r} s must be None or a time >= 0")


def check_time(
    limits: Iterable[Limit],
    scenario_id: str,
    seal_time_s: float | None,
    closing_time_s: float | None,
    *,
    stack_type: str,
    preventer: str,
    bore_size: float,
    why_not: str = "",
) -> list[Check]:
    """Check one scenario's times against every applicable limit.

    ``seal_time_s``/``closing_time_s`` [s] are ``None`` when the ram did not seal/close;
    ``why_not`` (the run's message) then says why, in the check's message. Pass means
    the compared time is at or below the limit. No applicable limit gives an empty list
    (and :func:`overall_verdict` then says FAIL).
    """
    _validate_time("seal_time_s", seal_time_s)
    _validate_time("closing_time_s", closing_time_s)
    checks: list[Check] = []
    for lim in applicable_limits(limits, stack_type, preventer, bore_size):
        if lim.quantity == "closing_time":
            value, what = closing_time_s, "closing time"
        else:
            value, what = seal_time_s, "seal time"
        if value is None:
            passed = False
            message = f"the ram did not reach its {what}: fails the {lim.limit:g} s limit"
            if why_not:
                message += f" ({why_not})"
        else:
            passed = value <= lim.limit
            relation = "within" if passed else "exceeds"
            message = f"{what} {value:.3g} s {relation} the {lim.limit:g} s limit"
        checks.append(
            Check(
                standard=lim.standard,
                edition=lim.edition,
                clause=lim.clause,
                scenario=scenario_id,
                quantity=lim.quantity,
                limit=lim.limit,
                value=value,
                closing_time_s=closing_time_s,
                passed=passed,
                source=lim.source,
                secondary_source=lim.secondary_source,
                note=lim.note,
                applies_to=describe_scope(lim),
                message=message,
                wording=lim.wording,
                evidence=lim.evidence,
                confirmed_by=lim.confirmed_by,
                quoted_text=lim.quoted_text,
                confirmed_cell=lim.confirmed_cell,
            )
        )
    return checks


def overall_verdict(checks: Sequence[Check]) -> Verdict:
    """ "PASS" when there is at least one check and every check passes, else "FAIL".

    No applicable limit is a FAIL: a report that says PASS must mean the BOP was shown
    to meet a limit, and the contract has no third verdict. :func:`verdict_reason`
    says which case it was.
    """
    return "PASS" if checks and all(c.passed for c in checks) else "FAIL"


def verdict_reason(checks: Sequence[Check]) -> str:
    """One sentence explaining :func:`overall_verdict` for the report."""
    if not checks:
        return (
            "FAIL: no response-time limit applies to this stack type, preventer and bore, "
            "so compliance is not shown; add the governing limit on the Limits sheet"
        )
    failed = [c for c in checks if not c.passed]
    if not failed:
        return f"PASS: all {len(checks)} checks are within their limits"
    # the edition's first part ("4th ed."): two editions of one standard stay apart
    names = ", ".join(
        f"{c.standard} {c.edition.split(',')[0]} ({c.scenario})".replace("  ", " ") for c in failed
    )
    return f"FAIL: {len(failed)} of {len(checks)} checks fail: {names}"


def time_checks(
    params: Parameters, applicable: list[Limit], results: dict[str, Result]
) -> list[Check]:
    """Every applicable limit against the seal time of each closing scenario that ran."""
    p = params.project
    checks = []
    for sid in CLOSING:
        if sid in results:
            r = results[sid]
            checks += check_time(
                applicable,
                sid,
                r.seal_time,
                r.closing_time,
                stack_type=p.stack_type,
                preventer=p.preventer,
                bore_size=p.bore_size,
                why_not=run_message(r),
            )
    return checks


def shear_check(params: Parameters, simulated: Result | None = None) -> ShearCheck | None:
    """Peak shear force of every method the data allow, side by side, and the verdict on
    the shear scenario ``simulated`` (its quasi-static credit, or why it did not shear)."""
    pipe = params.drill_pipe
    if not pipe.present:
        return None
    available = available_pressure(params)
    mop = minimum_operating_available(params)
    rows = []
    for method in SHEAR.values():  # the same force the model uses, once per method
        try:
            force = method.force(pipe, params.cylinder.close_area)
        except ValueError:
            continue  # the data lack this method's inputs (C1-C3, w, F)
        needed = break_away_requirement(params, force)
        rows.append(
            ShearMethodRow(
                method=method.name,
                label=method.label,
                equation=method.equation_for(pipe),
                source=method.summary,
                force=force,
                close_pressure=force / params.cylinder.close_area,
                regulator_pressure_needed=needed,
                reaches_at_regulator=available >= needed,
                reaches_at_minimum_operating=None if mop is None else mop >= needed,
                selected=method.name == pipe.shear_method,
                constants=method.constants(pipe, params.cylinder),
            )
        )
    od_in, id_in = pipe.outer_diameter / INCH, pipe.inner_diameter / INCH
    desc = f"{od_in:.4g} in OD x {id_in:.4g} in ID {pipe.grade}".strip()
    verdict, text = _simulated_shear(simulated)
    return ShearCheck(desc, tuple(rows), available, mop, verdict, text)


def _simulated_shear(r: Result | None) -> tuple[str, str]:
    """(verdict, what the shear scenario says) for the shear table: one answer."""
    if r is None:
        return "", ""
    c = r.shear_credit
    if c is None:  # never reached severing: the run's own message says why
        return "not_sheared", run_message(r)
    if c.dynamic_credit:
        return "credited_dynamic", run_message(r)
    if not c.credited:
        return "not_credited", run_message(r)
    speed = (
        f", steadily up to {c.quasi_static_speed * 1e3:.3g} mm/s"
        if c.quasi_static_speed is not None
        else ""
    )
    return "credited", (
        f"credited: the quasi-static pressure holds the shear, "
        f"{pressure_text(c.chamber_available)} at the close chamber with the supply at "
        f"{pressure_text(c.supply_pressure)} during the shear, "
        f"{pressure_text(c.chamber_needed)} needed{speed}"
    )


def shear_note(results: Mapping[str, Result]) -> str:
    """Page-1 words on a shear the quasi-static pressure does not hold ("" otherwise)."""
    notes = []
    for sid, r in results.items():
        c = r.shear_credit
        if c is None or c.quasi_static:
            continue
        how = (
            f"a transient surge of {pressure_text(c.surge)} above the quasi-static chamber pressure"
            if c.surge > 0.0
            else "the momentum of the moving ram and fluid, not the quasi-static pressure"
        )
        static = f"shearing statically needs {pressure_text(c.required_regulator_pressure)}"
        if c.dynamic_credit:
            notes.append(
                f"{sid}'s shear is credited only by the research option "
                f"Solver.credit_dynamic_shear = yes: it sheared by {how}, which no OEM or "
                f"regulator credits; {static} at the regulator"
            )
        else:
            notes.append(f"{sid} sheared only by {how}: not credited; {static} at the regulator")
    return "; ".join(notes)


def _sizing_failure(sizing: AccumulatorSizing | None) -> str | None:
    """Why the stack's governing accumulator sizing fails, or None (no table, or it passes)."""
    out = []
    for s in sizing.sized if sizing else ():
        top = next((r for r in s.rows if r.governs), None)
        if top is None or top.passed is not False:
            continue
        where = f" at the {top.temperature_label} temperature" if top.temperature_label else ""
        bank = f" of bank '{s.bank}'" if s.bank else ""
        out.append(
            f"stack accumulator sizing{bank} ({top.label}{where}, the governing method) needs "
            f"{top.bottles_needed} bottles and {top.bottles_installed} are installed"
        )
    return "; and the ".join(out) or None


def final_verdict(
    checks: Sequence[Check],
    accumulator: Sequence[AccumulatorCheck],
    gas_model: str,
    results: Mapping[str, Result] | None = None,
    sizing: AccumulatorSizing | None = None,
) -> tuple[Verdict, str]:
    """:func:`verdict_parts` with its reason in results.json's words."""
    verdict, parts = verdict_parts(checks, accumulator, gas_model, results, sizing)
    return verdict, reason_text(parts)


def verdict_parts(
    checks: Sequence[Check],
    accumulator: Sequence[AccumulatorCheck],
    gas_model: str,
    results: Mapping[str, Result] | None = None,
    sizing: AccumulatorSizing | None = None,
) -> tuple[Verdict, Reason]:
    """PASS/FAIL and its reason: every response-time check, the bank check, the sizing.

    The bank must also deliver the function's volume (close-open-close) under the
    workbook's own gas model: a response time met on a bank that runs dry is no PASS.
    A shear not held quasi-statically (``results``' shear credit) is said in the reason.
    With a Functions sheet, the stack's governing accumulator sizing method must also be
    met by the installed bottles: a bank too small for the stack is no PASS either.
    """
    verdict, reason = overall_verdict(checks), verdict_reason(checks)
    note = shear_note(results or {})
    if note:
        reason = f"{reason}; {note}"
    bank = next((a for a in accumulator if a.gas_model == gas_model), None)
    failures: list[Reason] = []
    if bank is not None and not bank.passed:
        head = f"accumulator check ({bank.gas_model} gas, the workbook's gas_model): "
        failures.append((head, bank.finding()))
    sized = _sizing_failure(sizing)
    if sized:
        failures.append((sized,))
    if not failures:
        return verdict, (reason,)
    why: Reason = failures[0]
    for more in failures[1:]:
        why += ("; and the ", *more)
    if verdict == "PASS":
        return "FAIL", ("FAIL: the response times pass, but the ", *why)
    return "FAIL", (f"{reason}; and the ", *why)
