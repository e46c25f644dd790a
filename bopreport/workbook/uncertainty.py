"""The Uncertainty and Study sheets: each row checked with its cells, then the study spec.

A row names a number of a parameter sheet as ``Sheet.key`` or a table factor
(:data:`~bopreport.parameters.TABLE_FACTORS`). Its bounds are converted with the key's
own dimension and checked against the key's valid range, as the value itself would be.
The key is mapped to the attribute path of :class:`~bopreport.parameters.Parameters`
that the build fills from it (:data:`bopreport.workbook.build.SOURCES`), so the study
varies exactly the field the workbook value feeds. A row's bounds keep the cross-key
rules the workbook's values keep (:func:`bound_breaks`): a sample with a rod wider than
its piston is no BOP, and would be counted as one.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import fields, replace
from typing import Any, get_type_hints

from bopreport import parameters as P
from bopreport.errors import Issue
from bopreport.units import SI_DISPLAY, quantity_text
from bopreport.workbook import references, rules
from bopreport.workbook import schema as S
from bopreport.workbook.build import SOURCES, source_key
from bopreport.workbook.cells import Bad, convert, fmt, in_unit, text
from bopreport.workbook.context import Context
from bopreport.workbook.sheets import ParameterValues, TableValues

SHEET = S.UNCERTAINTY.name
# Sheets whose numbers are not design uncertainties: the bore selects the limits, the
# solver settings are numerics, the Study sheet configures this study.
NOT_VARIED = ("Project", "Solver", "Study")
FACTOR = S.Key("factor", "float", "table factor", valid=(0.0, None), open_low=True)

# A key whose blank partner the build derives from it: varying the key alone would leave
# the partner at the workbook value. (key, partner, the partner's path or None: cannot
# follow, so the partner must be entered to vary the key.)
DERIVED: tuple[tuple[str, str, str | None], ...] = (
    ("Friction.coulomb_force", "Friction.static_force", "friction.static_force"),
    ("Fluid.temperature", "Supply.precharge_temperature", "supply.precharge_temperature"),
    ("Well.mud_density", "Well.well_pressure", None),
    ("Well.well_depth", "Well.well_pressure", None),
    ("Well.ram_frontal_area", "Well.ram_width", None),
)

# Cross-key rules of the workbook (rules.py) that a sampled value must keep: (key,
# partner, sign): sign +1: the key's high must not exceed the partner's value; -1: the
# key's low must not fall below it. A partner that follows the key (DERIVED) is skipped.
KEEPS_ORDER: tuple[tuple[str, str, int], ...] = (
    ("Friction.coulomb_force", "Friction.static_force", +1),
    ("Friction.static_force", "Friction.coulomb_force", -1),
    ("Supply.regulator_pressure", "Supply.accumulator_charge_pressure", +1),
    ("Supply.accumulator_precharge_pressure", "Supply.accumulator_charge_pressure", +1),
)


@functools.cache
def parameter_paths() -> dict[str, str]:
    """``"Sheet.key"`` -> attribute path of Parameters, for every float field a sheet feeds."""
    hints = get_type_hints(P.Parameters)
    out = {}
    for attr, cls in hints.items():
        if cls not in SOURCES:
            continue
        for f in fields(cls):
            if f.metadata.get("unit") is None:
                continue
            sheet, key = source_key(cls, f.name)
            if sheet in NOT_VARIED:
                continue
            out[f"{sheet}.{key}"] = f"{attr}.{f.name}"
    return out


def _spec(name: str) -> tuple[str, S.Key]:
    """(canonical Sheet.key, its schema Key), or Bad saying what may be entered."""
    if name in P.TABLE_FACTORS:
        return name, FACTOR
    sheet, _, key = name.partition(".")
    paths = parameter_paths()
    canonical = {p.lower(): p for p in paths}
    found = canonical.get(f"{sheet}.{key}".lower())
    if found is None:
        examples = ", ".join((*P.TABLE_FACTORS, "Friction.coulomb_force"))
        raise Bad(
            f"parameter '{name}' is not a number bopreport can vary; enter Sheet.key of a "
            f"number on Fluid, Supply, Cylinder, Friction, Well or DrillPipe, or a table "
            f"factor ({examples})"
        )
    sheet, key = found.split(".")
    return found, S.parameter_sheet(sheet).key(key)


def _bound(
    k: S.Key, value: float, unit: str, cell: str, unit_cell: str, issues: list[Issue]
) -> float:
    """A bound in SI, checked against the key's valid range like the value itself."""
    return convert(k, value, unit or None, issues, SHEET, cell, unit_cell)[0]


def _row_issues(
    row: dict[str, Any], refs: dict[str, str], params: dict[str, ParameterValues]
) -> tuple[P.UncertainInput | None, list[Issue]]:
    """One row as an UncertainInput, or the issues that say what is wrong with it."""
    issues: list[Issue] = []
    name = row["parameter"].strip()
    try:
        canonical, k = _spec(name)
    except Bad as exc:
        return None, [Issue("error", exc.message, SHEET, refs["parameter"], "parameter")]
    unit = row["unit"].strip()
    if k is FACTOR:
        nominal = 1.0
    else:
        sheet, key = canonical.split(".")
        if key not in params[sheet].values:
            return None, []  # its own cell failed and is reported there
        nominal = params[sheet].values[key]
        if nominal is None:
            msg = f"{canonical} is blank on the {sheet} sheet; enter its value to vary it"
            return None, [Issue("error", msg, SHEET, refs["parameter"], "parameter")]
    bounds: dict[str, float] = {}
    for end in ("low", "high"):
        try:
            bounds[end] = _bound(k, row[end], unit, refs[end], refs["unit"], issues)
        except Bad as exc:
            msg = f"{canonical} {end}: {exc.message}"
            issues.append(Issue("error", msg, SHEET, exc.cell or refs[end], end))
    if len(bounds) < 2:
        return None, issues
    shift = references.bound_offset(params, canonical)  # entered above ambient: as its value
    low, high = bounds["low"] + shift, bounds["high"] + shift
    dist = row["distribution"]
    problem = _shape_problem(canonical, dist, low, high, nominal, unit, k)
    if problem:
        return None, [*issues, Issue("error", problem, SHEET, refs["high"], "high")]
    paths, why = _paths(canonical, params)
    why = why or _order_problem(canonical, (low, high), unit, k, paths, params)
    if why:
        return None, [*issues, Issue("error", why, SHEET, refs["parameter"], "parameter")]
    return (
        P.UncertainInput(
            parameter=canonical,
            distribution=dist,
            low=low,
            high=high,
            nominal=float(nominal),
            unit=unit,
            si_unit=SI_DISPLAY[k.dimension],
            entered_low=text(row["low"]),
            entered_high=text(row["high"]),
            shown_nominal=in_unit(float(nominal), k, unit or None),
            source=row["source"],
            paths=paths,
            support=k.valid,
            cell=f"{SHEET}!{refs['parameter']}",
        ),
        issues,
    )


def _shape_problem(
    name: str, dist: str, low: float, high: float, nominal: float, unit: str, k: S.Key
) -> str:
    """What makes low/high unusable for the distribution, or ''."""
    shown = f" {unit}" if unit else ""

    def entered(v: float) -> str:  # in the row's unit (the key's SI unit when blank)
        return quantity_text(v, unit or None, k.dimension, 6)

    if not low < high:
        return f"{name}: low must be below high (low {entered(low)}, high {entered(high)})"
    if dist == "triangular" and not low <= nominal <= high:
        return (
            f"{name}: a triangular distribution has the workbook value {entered(nominal)} "
            "as its mode, which lies outside low .. high"
        )
    if dist == "lognormal" and low <= 0.0:
        return f"{name}: a lognormal distribution needs low > 0{shown}"
    if k.open_low and k.valid[0] is not None and math.isclose(low, k.valid[0]):
        return f"{name}: low must be greater than {fmt(k.valid[0])}"
    return ""


def _paths(name: str, params: dict[str, ParameterValues]) -> tuple[tuple[str, ...], str]:
    """The paths written for one input, or a reason it cannot be varied."""
    if name in P.TABLE_FACTORS:
        return (), ""
    paths = [parameter_paths()[name]]
    for key, partner, path in DERIVED:
        if key != name:
            continue
        sheet, pkey = partner.split(".")
        blank = params[sheet].values.get(pkey) is None or partner in params[sheet].defaults
        if not blank:
            continue  # the partner was entered: it stays as entered
        if path is None:
            return (), (
                f"{name}: {partner} is derived from it when blank and would not follow; "
                f"enter {partner} to vary {name}"
            )
        paths.append(path)
    return tuple(paths), ""


def _order_problem(
    name: str,
    bounds: tuple[float, float],
    unit: str,
    k: S.Key,
    paths: tuple[str, ...],
    params: dict[str, ParameterValues],
) -> str:
    """A bound that would break a cross-key rule of the workbook, or ''."""
    low, high = bounds
    for key, partner, sign in KEEPS_ORDER:
        if key != name or parameter_paths()[partner] in paths:
            continue
        sheet, pkey = partner.split(".")
        other = params[sheet].values.get(pkey)
        if other is None:
            continue
        shown = functools.partial(in_unit, item=k, unit=unit or None)
        if sign > 0 and high > other:
            return f"{name}: high {shown(high)} must not exceed {partner} {shown(other)}"
        if sign < 0 and low < other:
            return f"{name}: low {shown(low)} must not fall below {partner} {shown(other)}"
    return ""


def _length_problem(item: P.UncertainInput | P.FitParameter, piping: TableValues) -> str:
    """A length factor that would make a run shorter than its own rise, or ''."""
    if item.parameter != "Piping.length_factor":
        return ""
    for row, r in zip(piping.rows, piping.row_numbers, strict=True):
        rise = abs(row["elevation_change"] or 0.0)
        if item.low * row["length"] < rise:
            return (
                f"Piping.length_factor low {fmt(item.low)} makes the run in Piping row {r} "
                f"({fmt(row['length'])} m) shorter than its elevation change {fmt(rise)} m; "
                "the elevation changes are not scaled"
            )
    return ""


# ------------------------------------------------------- the cross-key rules at the bounds

Varied = P.UncertainInput | P.FitParameter
Corner = tuple[tuple[Varied, str], ...]  # (row, "low" or "high") of each row moved
ENDS = ("low", "high")


def _sheet_keys(item: Varied) -> list[tuple[str, str]]:
    """(sheet, key) of every parameter-sheet value a sample of ``item`` writes: its key,
    and a blank partner that follows it (DERIVED); none for a table factor."""
    by_path = {path: name for name, path in parameter_paths().items()}
    return [tuple(by_path[p].split(".", 1)) for p in item.paths if p in by_path]  # type: ignore[misc]


def _at(params: dict[str, ParameterValues], corner: Corner) -> dict[str, ParameterValues]:
    """The parameter sheets with each row of ``corner`` at its bound."""
    out = dict(params)
    for item, end in corner:
        for sheet, key in _sheet_keys(item):
            out[sheet] = replace(out[sheet], values={**out[sheet].values, key: getattr(item, end)})
    return out


def _errors(c: Context) -> dict[rules.Rule, list[Issue]]:
    return {rule: [i for i in rule(c) if i.severity == "error"] for rule in rules.RULES}


def _shown(item: Varied, end: str) -> str:
    sheet, key = item.parameter.split(".", 1)
    return in_unit(getattr(item, end), S.parameter_sheet(sheet).key(key), item.unit or None)


def bound_breaks(
    sheet: str,
    entries: Sequence[tuple[Varied, dict[str, str]]],
    params: dict[str, ParameterValues],
    tables: dict[str, TableValues],
    issues: list[Issue],
) -> dict[int, Issue]:
    """Rows (by index in ``entries``) whose bounds break a cross-key rule of the workbook
    (rules.RULES, errors only) that the workbook's own values keep, with the error at the
    bound's cell naming the rule and its message there.

    A uniform or triangular sample reaches every corner of the box low .. high, so each
    row is tried at its low and its high with the rest at the workbook values, and each
    pair of rows at the four corners of their two ranges (a rod's high against the
    piston's low: the rules of the parameter sheets relate two values each). A normal or
    lognormal row is tried at low and high (its mean -/+ 2 sigma); its tails beyond are
    truncated to the key's valid range only (studies/sampling.py), see docs/robustness.md.
    """
    varied = [(n, item, refs) for n, (item, refs) in enumerate(entries) if _sheet_keys(item)]
    if not varied:
        return {}
    nominal = {
        rule: {(i.sheet, i.key) for i in found}
        for rule, found in _errors(Context(params, tables, issues)).items()
    }

    def first_break(corner: Corner) -> tuple[rules.Rule, Issue] | None:
        for rule, found in _errors(Context(_at(params, corner), tables, issues)).items():
            for i in found:
                if (i.sheet, i.key) not in nominal[rule]:
                    return rule, i
        return None

    def issue(corner: Corner, refs: dict[str, str], other: str, hit: tuple) -> Issue:
        (item, end), rule, broken = corner[0], hit[0], hit[1]
        where = f"{broken.sheet}!{broken.cell}" if broken.cell else broken.sheet
        return Issue(
            "error",
            f"{item.parameter} {end} {_shown(item, end)}{other}: {what} there breaks the "
            f"rule {rule.__name__} that the workbook's own values keep ({where}: "
            f"{broken.message}); narrow low .. high so that every value between them is "
            "one the workbook would accept",
            sheet,
            refs[end],
            end,
        )

    what = "a fitted value" if sheet == S.CALIBRATION.name else "a sample"
    found: dict[int, Issue] = {}
    for n, item, refs in varied:
        for end in ENDS:
            hit = first_break(((item, end),))
            if hit:
                found[n] = issue(((item, end),), refs, "", hit)
                break
    for (n, a, refs_a), (m, b, refs_b) in itertools.combinations(varied, 2):
        if n in found or m in found:
            continue
        for end_a, end_b in itertools.product(ENDS, ENDS):
            corner = ((a, end_a), (b, end_b))
            hit = first_break(corner)
            if hit:
                other = f" with {b.parameter} {end_b} {_shown(b, end_b)} ({sheet}!{refs_b[end_b]})"
                found[n] = issue(corner, refs_a, other, hit)
                break
    return found


RowCheck = Callable[
    [dict[str, Any], dict[str, str], dict[str, ParameterValues]], tuple[Any, list[Issue]]
]


def parameter_rows(
    sheet: str,
    params: dict[str, ParameterValues],
    tables: dict[str, TableValues],
    row_check: RowCheck,
    issues: list[Issue],
) -> list[Any]:
    """The rows of a sheet that names parameters (Uncertainty, Calibration), each through
    ``row_check``, a parameter named twice and a too short run refused with their cells."""
    items: list[tuple[Any, dict[str, str]]] = []
    seen: dict[str, str] = {}
    for row, refs in zip(tables[sheet].rows, tables[sheet].cells, strict=True):
        name = row["parameter"].strip().lower()
        if name in seen:
            msg = f"{row['parameter'].strip()} appears twice (also in {seen[name]})"
            issues.append(Issue("error", msg, sheet, refs["parameter"], "parameter"))
            continue
        seen[name] = refs["parameter"]
        item, found = row_check(row, refs, params)
        issues += found
        why = _length_problem(item, tables["Piping"]) if item is not None else ""
        if why:
            issues.append(Issue("error", why, sheet, refs["low"], "low"))
        elif item is not None:
            items.append((item, refs))
    broken = bound_breaks(sheet, items, params, tables, issues)
    issues.extend(broken.values())
    return [item for n, (item, _refs) in enumerate(items) if n not in broken]


def check(
    params: dict[str, ParameterValues], tables: dict[str, TableValues], issues: list[Issue]
) -> tuple[P.UncertainInput, ...]:
    """The Uncertainty rows as inputs; every problem into ``issues``, with its cell."""
    table = tables[SHEET]
    inputs = parameter_rows(SHEET, params, tables, _row_issues, issues)
    calibrating = bool(tables[S.CALIBRATION.name].rows)  # the Study sheet's fit_* keys
    if params[S.STUDY.name].present and not table.rows and not table.present and not calibrating:
        issues.append(
            Issue(
                "warning",
                "the Study sheet has no effect without an Uncertainty sheet with rows",
                S.STUDY.name,
            )
        )
    return tuple(inputs)


def study(
    params: dict[str, ParameterValues], inputs: tuple[P.UncertainInput, ...]
) -> P.UncertaintyStudy | None:
    """The study of a valid workbook, or None when the Uncertainty sheet has no rows."""
    if not inputs:
        return None
    v = params[S.STUDY.name].values
    return P.UncertaintyStudy(
        inputs=inputs,
        samples=v["samples"],
        seed=v["seed"],
        confidence=v["confidence"],
        verdict_on=v["verdict_on"],
        sequence_samples=v.get("sequence_samples"),
    )
