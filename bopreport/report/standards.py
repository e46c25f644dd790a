"""Report rows for the 30 CFR 250.731(a)(4)/(5) quantities and the stack's
accumulator sizing by every method, as finished strings (see :mod:`.sections`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from bopreport.report.format import (
    CELSIUS,
    DASH,
    fmt_pressure,
    fmt_volume,
    or_dash,
    prefs,
    scenario_title,
    simulated_name,
)
from bopreport.text.findings import reason_text

if TYPE_CHECKING:
    from bopreport.outcome import AccumulatorSizing, RegulatoryQuantities, SizingRow
    from bopreport.parameters import Limit


@dataclass(frozen=True)
class RegulatoryBlock:
    well_pressure: str
    rows: tuple[tuple[str, ...], ...]  # scenario, close, seal, open, seal p, min reg, q-s
    note: str
    basis: str = ""  # at which pressure, in words: the MASP, or the well pressure for it


def regulatory_block(q: RegulatoryQuantities | None) -> RegulatoryBlock | None:
    """The volumes to close, seal and open and the settings that seal, per scenario."""
    if q is None or not q.rows:
        return None
    rows = tuple(
        (
            scenario_title(r.scenario),
            or_dash(r.close_volume, fmt_volume),
            "not reached" if r.seal_volume is None else fmt_volume(r.seal_volume),
            or_dash(r.open_volume, fmt_volume),
            or_dash(r.seal_pressure, fmt_pressure),
            "none found"
            if r.minimum_regulator_pressure is None
            else fmt_pressure(r.minimum_regulator_pressure),
            or_dash(r.quasi_static_pressure, fmt_pressure),
        )
        for r in q.rows
    )
    at = fmt_pressure(q.well_pressure)
    basis = (
        f"under the MASP of {at} (Well.masp), taken as the bore pressure at the ram"
        if q.masp is not None
        else f"at the workbook's well pressure of {at}, which stands in for the MASP "
        "(Well.masp is blank)"
    )
    return RegulatoryBlock(at, rows, q.note, basis)


SIZING_ABSENT = (
    "No Functions sheet: the stack's accumulator sizing (API 16D 2nd ed. Methods A and B, "
    "3rd ed. Annex C Methods B and C, the legacy API RP 53 rule) needs the other functions "
    "on the bank, which the workbook does not list. Section 2.3 checks this function alone."
)


@dataclass(frozen=True)
class SizingBlock:
    functions: tuple[tuple[str, ...], ...]
    rows: tuple[tuple[str, ...], ...]
    row_classes: tuple[str, ...]
    minimum_pressure: str
    governing: str
    notes: tuple[str, ...]
    # method, precharge, cap, at the cap, bottles at the optimum
    optima: tuple[tuple[str, ...], ...] = ()
    # check, result, evidence, detail, source; and the result's CSS class
    checks: tuple[tuple[str, ...], ...] = ()
    check_classes: tuple[str, ...] = ()
    # a Banks row's sizing: its heading; with a Banks sheet the summary's per-bank blocks
    title: str = ""
    banks: tuple[SizingBlock, ...] = ()


def _factor(r: SizingRow) -> str:
    """The design factor and the branch of the usable fraction that governed."""
    if not r.limited_by or r.factor_applied is None:
        return r.design_factor
    return f"{r.design_factor}; governed: {r.limited_by}-limited / {r.factor_applied:.1f}"


def _bottles(r: SizingRow) -> str:
    if r.bottles_needed is None:
        return "missing: " + ", ".join(r.missing) if r.missing else "cannot deliver"
    return str(r.bottles_needed)


def sizing_block(s: AccumulatorSizing | None) -> SizingBlock | None:
    """Functions on the bank and every sizing method side by side."""
    if s is None:
        return None
    banks = tuple(b for b in (sizing_block(x) for x in s.banks) if b is not None)
    functions = tuple(
        (
            simulated_name(f.name, f.simulated),
            f.kind,
            str(f.count),
            fmt_volume(f.close_volume),
            or_dash(f.open_volume, fmt_volume),
            DASH if f.closing_ratio is None else f"{f.closing_ratio:.3g}",
            or_dash(f.mopflps, fmt_pressure),
            or_dash(f.rated_pressure, fmt_pressure),
            or_dash(f.closing_pressure, fmt_pressure),
            "yes" if f.well_control else "no",
            f.source or DASH,
        )
        for f in s.functions
    )
    rows, classes = [], []
    for r in s.rows:
        temp = (
            DASH
            if r.temperature is None
            else f"{r.temperature_label} {r.temperature - 273.15:.0f} {CELSIUS}"
        )
        status = {None: "n/a", True: "PASS", False: "FAIL"}[r.passed]
        rows.append(
            (
                r.label + (" (governs)" if r.governs else ""),
                r.evidence,
                temp,
                r.gas_law,
                or_dash(r.charged_pressure, fmt_pressure),
                or_dash(r.minimum_pressure, fmt_pressure),
                or_dash(r.functional_volume, fmt_volume),
                _factor(r),
                or_dash(r.usable_per_bottle, fmt_volume),
                _bottles(r)
                + " / "
                + (DASH if r.bottles_installed is None else str(r.bottles_installed)),
                status,
                # a row that sized says which branch governed in its own column
                "" if r.limited_by else r.message,
            )
        )
        classes.append({None: "info", True: "pass", False: "fail"}[r.passed])
    optima = tuple(
        (
            o.label,
            fmt_pressure(o.precharge),
            fmt_pressure(o.cap),
            "yes" if o.capped else "no",
            DASH if o.bottles_needed is None else str(o.bottles_needed),
        )
        for o in s.precharge_optima
    )
    checks = tuple(
        (
            c.name,
            {None: "not checked", True: "PASS", False: "FAIL"}[c.passed],
            c.evidence,
            reason_text(c.parts, prefs()) if c.parts else c.message,
            c.source,
        )
        for c in s.bank_checks
    )
    return SizingBlock(
        functions,
        tuple(rows),
        tuple(classes),
        or_dash(s.minimum_pressure, fmt_pressure) + f" ({s.minimum_pressure_basis})",
        s.governing or "none: no method could be computed",
        tuple(reason_text(n, prefs()) for n in s.notes),
        optima,
        checks,
        tuple({None: "info", True: "pass", False: "fail"}[c.passed] for c in s.bank_checks),
        title=_bank_title(s),
        banks=banks,
    )


def _bank_title(s: AccumulatorSizing) -> str:
    """A Banks row's heading: its name, where it sits, its bottles and pressures."""
    if not s.bank:
        return ""
    bottles = s.rows[0].bottles_installed if s.rows else None
    charge = or_dash(s.charge_pressure, fmt_pressure)
    pre = or_dash(s.precharge_pressure, fmt_pressure)
    return (
        f"Bank '{s.bank}' ({s.location}): {bottles if bottles is not None else DASH} bottles, "
        f"charge {charge}, precharge {pre} at the bank (gauge)"
    )


# --------------------------------------------------------------------------- confirmations
# Every shipped limit row reads "clause not found" (docs/standards.md): its number is not
# read in the standard's own text. An engineer who has the standard confirms a row on the
# Limits sheet (clause, quoted_text, confirmed_by); the sign-off names them, and page 1
# lists every applied row still unconfirmed, which the checker confirms before signing.


@dataclass(frozen=True)
class ConfirmationRow:
    limit: str  # "API Std 53 5th ed., Dec 2018: subsea ram, any bore, 45 s"
    clause: str
    quoted_text: str
    confirmed_by: str
    cell: str


@dataclass(frozen=True)
class LimitConfirmations:
    applied: int
    confirmed: tuple[ConfirmationRow, ...]
    to_confirm: tuple[str, ...]  # one phrase per applied row not confirmed

    @property
    def summary(self) -> str:
        """Page 1: how many rows apply, how many are confirmed, and the rest by name."""
        n, m = self.applied, len(self.confirmed)
        head = (
            f"{n} limit row{'' if n == 1 else 's'} applied, {m} confirmed against the "
            "standard's text"
        )
        if not self.to_confirm:
            return head + (" (every one)" if n else "")
        return (
            f"{head}. The checker confirms before signing: "
            + "; ".join(self.to_confirm)
            + " (how: the sign-off page, section 6)"
        )


def _scope(lim: Limit) -> str:
    stack = "any stack" if lim.stack_type == "any" else lim.stack_type
    preventer = "any preventer" if lim.preventer == "any" else lim.preventer
    what = "" if lim.quantity == "response_time" else f" {lim.quantity.replace('_', ' ')}"
    return f"{stack} {preventer}{what} {lim.limit:g} s"


def limit_phrase(lim: Limit) -> str:
    """A limit row in a few words: standard, the edition's first part, scope, value."""
    return f"{lim.standard} {lim.edition.split(',')[0]} {_scope(lim)}"


def limit_confirmations(applied: tuple[Limit, ...]) -> LimitConfirmations:
    """The applied limit rows split into confirmed (who, what was read) and to confirm."""
    confirmed = tuple(
        ConfirmationRow(
            f"{lim.standard} ({lim.edition}): {_scope(lim)}",
            lim.clause,
            lim.quoted_text,
            lim.confirmed_by,
            lim.confirmed_cell,
        )
        for lim in applied
        if lim.confirmed
    )
    todo = tuple(limit_phrase(lim) for lim in applied if not lim.confirmed)
    return LimitConfirmations(len(applied), confirmed, todo)
