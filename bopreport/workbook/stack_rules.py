"""The stack's sheets (Banks, Regulators, Sequences and the Functions rows that name a
supply): the rules that tie their rows together, each problem at its cell.

A Functions row is a stack function when it names a supply; with any row on the Banks,
Regulators or Sequences sheet every Functions row must. Names are matched exactly
(as entered, without surrounding blanks). Of the stack simulation only the sequences
whose steps run one after another are built (bopreport.studies.sequences): a workbook
with these sheets gets :data:`NOT_SIMULATED` as a warning that says what is and is not,
so its report never reads as an answer for more of the stack than was simulated
(docs/contract.md section 5).
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Iterator
from contextvars import ContextVar
from pathlib import Path
from typing import Any

from bopreport.errors import InputError, Issue
from bopreport.inputs import LoadedWorkbook
from bopreport.units import quantity_text
from bopreport.workbook import schema as S
from bopreport.workbook.reader import safe_text
from bopreport.workbook.sheets import ParameterValues, TableValues

# under cells.MESSAGE_LIMIT (400 characters), so that it is never cut (a test checks)
NOT_SIMULATED = (
    "the stack simulation is built for sequences of ram steps (their own workbooks, "
    "surface or subsea banks, regulators with a cv or none), one after another or "
    "together (start = with): timelines in results.json, the terminal and report 2.6; a "
    "failed step fails the verdict. Not built: annulars, valves, connectors, "
    "shared conduits (such a sequence is not run, says so), other functions' simulated "
    "times"
)
WORKBOOK_SUFFIXES = (".xlsx", ".xlsm")
MAX_FUNCTION_WORKBOOK_BYTES = 20_000_000  # a one-function workbook is well under 1 MB
Loader = Callable[[Path], LoadedWorkbook]
# the workbooks being read, outermost first: a function workbook that names one of them
# (directly or through others) is a cycle, refused instead of read for ever
_OPEN: ContextVar[tuple[Path, ...]] = ContextVar("open_workbooks", default=())

# the operator data a function's kind needs when it has no workbook of its own
# (MODEL: a ram's piston and stroke; an annular's closing pressure from the OEM chart and
# its close and open volumes; a valve or connector: its volume and pressure to operate)
NEEDS: dict[str, tuple[str, ...]] = {
    "ram": ("piston_diameter", "rod_diameter", "stroke"),
    "annular": ("closing_pressure", "close_volume", "open_volume"),
    "valve": ("close_volume", "closing_pressure"),
    "connector": ("close_volume", "closing_pressure"),
}


def _rows(table: TableValues | None) -> Iterator[tuple[dict[str, Any], dict[str, str]]]:
    if table is None:
        return iter(())
    return zip(table.rows, table.cells, strict=True)


def _name(value: object) -> str:
    return str(value or "").strip()


def _psi(value: float) -> str:
    return quantity_text(value, "psi", "pressure", 5)


def is_stack(tables: dict[str, TableValues]) -> bool:
    """Whether the workbook describes a stack: a row on Banks, Regulators or Sequences."""
    return any(
        tables.get(n) is not None and tables[n].echo and tables[n].echo.rows for n in S.STACK_SHEETS
    )


class _Found:
    def __init__(self) -> None:
        self.issues: list[Issue] = []

    def error(self, message: str, sheet: str, refs: dict[str, str], key: str) -> None:
        self.issues.append(Issue("error", message, sheet, refs.get(key), key))


def _unique_names(
    found: _Found, sheet: str, key: str, table: TableValues | None, what: str
) -> dict[str, dict[str, Any]]:
    """name -> row; a name given twice is an error at its second cell."""
    seen: dict[str, tuple[dict[str, Any], dict[str, str]]] = {}
    for row, refs in _rows(table):
        name = _name(row.get(key))
        if not name:
            continue
        if name in seen:
            first = seen[name][1].get(key)
            found.error(
                f"{what} '{safe_text(name)}' is named twice (also {sheet}!{first})",
                sheet,
                refs,
                key,
            )
            continue
        seen[name] = (row, refs)
    return {n: r for n, (r, _) in seen.items()}


def _banks(
    found: _Found, table: TableValues | None, supply_gas: str | None = None
) -> dict[str, dict[str, Any]]:
    """The Banks rows by name; ``supply_gas``: the Supply sheet's gas_model (a blank
    gas_model on a row is it)."""
    banks = _unique_names(found, "Banks", "bank", table, "bank")
    for row, refs in _rows(table):
        name = safe_text(_name(row.get("bank")))
        _time_constant(found, row, refs, name, supply_gas)
        if row.get("kind") == "accumulator":
            for key in ("bottle_count", "bottle_volume", "precharge"):
                if row.get(key) is None:
                    found.error(
                        f"{key} is required for the accumulator bank '{name}'", "Banks", refs, key
                    )
        pre, charge = row.get("precharge"), row.get("charge")
        if pre is not None and charge is not None and pre >= charge:
            found.error(
                f"precharge {_psi(pre)} must be below charge {_psi(charge)} "
                f"(Banks!{refs.get('charge')}): the bank would hold no fluid",
                "Banks",
                refs,
                "precharge",
            )
        mop = row.get("minimum_operating_pressure")
        if mop is not None and charge is not None and mop >= charge:
            found.error(
                f"minimum_operating_pressure {_psi(mop)} must be below charge {_psi(charge)} "
                f"(Banks!{refs.get('charge')})",
                "Banks",
                refs,
                "minimum_operating_pressure",
            )
        if row.get("location") == "subsea" and row.get("temperature") is None:
            found.error(
                f"temperature is required for the subsea bank '{name}': the seabed "
                "temperature its gas sits at (no default is safe)",
                "Banks",
                refs,
                "temperature",
            )
    return banks


def _time_constant(
    found: _Found, row: dict[str, Any], refs: dict[str, str], name: str, supply_gas: str | None
) -> None:
    """time_constant: required on an accumulator bank whose gas (its own gas_model, or
    blank: the Supply sheet's) is the thermal law, whose ODE needs it (Pourmovahed and
    Otis 1990, hydraulics.gas); given anywhere else it would not be used, so an error
    too (a bank's tau is its bottles', never borrowed from the Supply sheet)."""
    gas = row.get("gas_model") or supply_gas
    thermal = row.get("kind") == "accumulator" and gas == "thermal"
    tau = row.get("time_constant")
    if thermal and tau is None:
        found.error(
            f"time_constant is required for the accumulator bank '{name}' on the thermal "
            "gas law: its gas's thermal time constant, from the bottle's data sheet or a "
            "test (no default is safe)",
            "Banks",
            refs,
            "time_constant",
        )
    elif not thermal and tau is not None:
        why = (
            "a regulated source has no gas"
            if row.get("kind") != "accumulator"
            else f"its gas_model is {gas or 'isothermal'}"
        )
        found.error(
            f"time_constant is used only on an accumulator bank with gas_model = thermal "
            f"({why}); leave it blank",
            "Banks",
            refs,
            "time_constant",
        )


def _regulators(
    found: _Found, table: TableValues | None, banks: dict[str, dict[str, Any]]
) -> dict[str, dict[str, Any]]:
    regulators = _unique_names(found, "Regulators", "regulator", table, "regulator")
    for row, refs in _rows(table):
        name = _name(row.get("regulator"))
        if name in banks:
            found.error(
                f"regulator '{safe_text(name)}' has the name of a bank; a function's supply "
                "must name one or the other",
                "Regulators",
                refs,
                "regulator",
            )
        bank = _name(row.get("bank"))
        if bank not in banks:
            found.error(
                f"bank '{safe_text(bank)}' is not a row of the Banks sheet",
                "Regulators",
                refs,
                "bank",
            )
            continue
        charge, set_point = banks[bank].get("charge"), row.get("set_point")
        if charge is not None and set_point is not None and set_point > charge:
            found.error(
                f"set_point {_psi(set_point)} is above the charge {_psi(charge)} of bank "
                f"'{safe_text(bank)}': a regulator cannot deliver more than its bank holds",
                "Regulators",
                refs,
                "set_point",
            )
    return regulators


def function_workbook_path(name: str, workbook: Path) -> Path:
    """A Functions row's workbook, resolved inside this workbook's folder (as a
    Measurements trace file is); raises ValueError with the reason."""
    folder = workbook.resolve().parent
    given = Path(name)
    if "\x00" in name or given.is_absolute():
        raise ValueError(f"workbook '{safe_text(name)}' must be a path relative to this workbook")
    path = (folder / given).resolve()
    if folder not in path.parents:
        raise ValueError(
            f"workbook '{safe_text(name)}' must lie in this workbook's folder {folder}"
        )
    if path == workbook.resolve():
        raise ValueError(f"workbook '{safe_text(name)}' is this workbook itself")
    if path.suffix.lower() not in WORKBOOK_SUFFIXES:
        raise ValueError(f"workbook '{safe_text(name)}' must be an .xlsx file")
    if not path.is_file():
        raise ValueError(f"workbook '{safe_text(name)}' does not exist (looked for {path})")
    size = path.stat().st_size
    if size > MAX_FUNCTION_WORKBOOK_BYTES:
        raise ValueError(
            f"workbook '{safe_text(name)}' is {size:,} bytes; at most "
            f"{MAX_FUNCTION_WORKBOOK_BYTES:,} are read"
        )
    return path


def _functions(
    found: _Found,
    table: TableValues | None,
    supplies: set[str],
    stack: bool,
    path: Path | None,
    load: Loader | None,
) -> tuple[dict[str, dict[str, Any]], tuple[tuple[str, str], ...]]:
    """The Functions rows that name a supply, and the (name, SHA-256) of their workbooks."""
    fed = [(row, refs) for row, refs in _rows(table) if _name(row.get("supply"))]
    functions = _unique_names(found, "Functions", "function", _subset(table, fed), "function")
    files: list[tuple[str, str]] = []
    for row, refs in _rows(table):
        name = safe_text(_name(row.get("function")))
        supply = _name(row.get("supply"))
        if not supply:
            if stack:
                found.error(
                    f"supply is required for '{name}': with a Banks, Regulators or Sequences "
                    "sheet every function names the regulator or bank that feeds it",
                    "Functions",
                    refs,
                    "supply",
                )
            continue
        if supply not in supplies:
            found.error(
                f"supply '{safe_text(supply)}' of '{name}' names neither a Regulators nor a "
                "Banks row",
                "Functions",
                refs,
                "supply",
            )
        kind = row.get("kind")
        if kind not in NEEDS:
            found.error(
                f"kind '{kind}' of '{name}' cannot be simulated on the stack: give ram, "
                f"annular, valve or connector",
                "Functions",
                refs,
                "kind",
            )
            continue
        given = _name(row.get("workbook"))
        if given:
            files += _hashed(found, given, refs, path, load)
        elif not row.get("simulated"):  # the simulated row's data are the Cylinder sheet
            for key in NEEDS[kind]:
                if row.get(key) is None:
                    found.error(
                        f"{key} is required for the {kind} '{name}' (or a workbook that "
                        "describes it)",
                        "Functions",
                        refs,
                        key,
                    )
        piston, rod = row.get("piston_diameter"), row.get("rod_diameter")
        if piston is not None and rod is not None and rod >= piston:
            found.error(
                f"rod_diameter must be smaller than piston_diameter "
                f"(Functions!{refs.get('piston_diameter')}) of '{name}'",
                "Functions",
                refs,
                "rod_diameter",
            )
    return functions, tuple(files)


def _subset(table: TableValues | None, rows: list) -> TableValues:
    return TableValues(rows=[r for r, _ in rows], cells=[c for _, c in rows])


def _hashed(
    found: _Found, given: str, refs: dict[str, str], path: Path | None, load: Loader | None
) -> list[tuple[str, str]]:
    """The function workbook resolved, read and validated (when ``load`` is given), and
    its SHA-256: of the bytes validated, or of the file when it is not read."""
    if path is None:
        found.error(
            "workbook cannot be resolved: this workbook was not read from a file",
            "Functions",
            refs,
            "workbook",
        )
        return []
    try:
        resolved = function_workbook_path(given, path)
    except ValueError as exc:
        found.error(str(exc), "Functions", refs, "workbook")
        return []
    shown = safe_text(given)
    if load is None:
        try:
            return [(given, hashlib.sha256(resolved.read_bytes()).hexdigest())]
        except OSError as exc:
            found.error(f"workbook '{shown}' cannot be read: {exc}", "Functions", refs, "workbook")
            return []
    open_now = _OPEN.get() or (path.resolve(),)
    if resolved in open_now:
        chain = " -> ".join(p.name for p in (*open_now, resolved))
        found.error(
            f"workbook '{shown}' is already being read ({chain}): the workbooks name each "
            "other in a cycle",
            "Functions",
            refs,
            "workbook",
        )
        return []
    token = _OPEN.set((*open_now, resolved))
    try:
        loaded = load(resolved)
    except InputError as exc:
        found.error(f"workbook '{shown}': {exc.message}", "Functions", refs, "workbook")
        return []
    finally:
        _OPEN.reset(token)
    if not loaded.ok:
        n = len(loaded.errors)
        found.error(
            f"workbook '{shown}' has {n} problem{'s' if n != 1 else ''} (first: "
            f"{loaded.errors[0]}); bopreport validate lists them all",
            "Functions",
            refs,
            "workbook",
        )
    elif loaded.parameters is not None and loaded.parameters.stack is not None:
        found.error(
            f"workbook '{shown}' describes a stack (Banks, Regulators or Sequences rows); a "
            "function's workbook describes that one function",
            "Functions",
            refs,
            "workbook",
        )
    return [(given, loaded.sha256)]


def _sequences(
    found: _Found,
    table: TableValues | None,
    functions: dict[str, dict[str, Any]],
    all_functions: set[str],
) -> None:
    by_sequence: dict[str, list[tuple[dict[str, Any], dict[str, str]]]] = {}
    for row, refs in _rows(table):
        by_sequence.setdefault(_name(row.get("sequence")), []).append((row, refs))
    for sequence, rows in by_sequence.items():
        seq = safe_text(sequence)
        steps = _unique_names(found, "Sequences", "step", _subset(None, rows), f"{seq}: step")
        follows: dict[str, tuple[str, dict[str, str]]] = {}
        previous = ""
        for row, refs in rows:
            step = _name(row.get("step"))
            function = _name(row.get("function"))
            if function not in all_functions:
                found.error(
                    f"function '{safe_text(function)}' is not a row of the Functions sheet",
                    "Sequences",
                    refs,
                    "function",
                )
            elif function not in functions:
                found.error(
                    f"function '{safe_text(function)}' names no supply on the Functions sheet",
                    "Sequences",
                    refs,
                    "function",
                )
            reference = _name(row.get("reference"))
            start = row.get("start")
            if start == "at":
                if reference:
                    found.error(
                        "reference is not used with start = at (the delay counts "
                        "from the sequence's start); leave it blank",
                        "Sequences",
                        refs,
                        "reference",
                    )
            elif not reference and not previous:
                found.error(
                    f"step '{safe_text(step)}' starts {start} another step but is the "
                    f"first of sequence '{seq}': name its reference or use start = at",
                    "Sequences",
                    refs,
                    "reference",
                )
            else:
                reference = reference or previous
                if reference not in steps:
                    found.error(
                        f"reference '{safe_text(reference)}' is not a step of sequence '{seq}'",
                        "Sequences",
                        refs,
                        "reference",
                    )
                else:
                    follows.setdefault(step, (reference, refs))
            until, action = row.get("until"), row.get("action")
            wrong = {"close": ("opened",), "open": ("closed", "sealed")}.get(action, ())
            if until in wrong:
                found.error(
                    f"until = {until} cannot end a step that is to {action}",
                    "Sequences",
                    refs,
                    "until",
                )
            if until == "time" and row.get("duration") is None:
                found.error("duration is required when until = time", "Sequences", refs, "duration")
            previous = step or previous
        _cycles(found, seq, follows)


def _cycles(found: _Found, seq: str, follows: dict[str, tuple[str, dict[str, str]]]) -> None:
    """Each cycle of after/with references once, at the reference cell of each step in it."""
    done: set[str] = set()
    for first in follows:
        path: list[str] = []
        step = first
        while step in follows and step not in done and step not in path:
            path.append(step)
            step = follows[step][0]
        if step in path:  # the walk came back: path[i:] is a cycle
            cycle = path[path.index(step) :]
            shown = " -> ".join(safe_text(s) for s in [*cycle, step])
            for s in cycle:
                found.error(
                    f"the steps of sequence '{seq}' wait on each other in a cycle "
                    f"({shown}); none could start",
                    "Sequences",
                    follows[s][1],
                    "reference",
                )
        done.update(path)


def check(
    params: dict[str, ParameterValues],
    tables: dict[str, TableValues],
    path: Path | None,
    issues: list[Issue],
    load: Loader | None = None,
) -> tuple[tuple[str, str], ...]:
    """Append the stack's issues; return the (name, SHA-256) of the function workbooks.

    ``load`` reads and validates a function workbook (validate.load_workbook); without
    it a function workbook is only resolved and hashed."""
    stack = is_stack(tables)
    found = _Found()
    supply = params.get("Supply")
    supply_gas = None if supply is None else supply.values.get("gas_model")
    banks = _banks(found, tables.get("Banks"), supply_gas)
    regulators = _regulators(found, tables.get("Regulators"), banks)
    functions, files = _functions(
        found, tables.get("Functions"), set(banks) | set(regulators), stack, path, load
    )
    all_functions = {_name(r.get("function")) for r, _ in _rows(tables.get("Functions"))}
    _sequences(found, tables.get("Sequences"), functions, all_functions)
    issues.extend(found.issues)
    if stack:
        issues.append(Issue("warning", NOT_SIMULATED))
    return files
