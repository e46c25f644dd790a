"""Read a Measurements row's trace: a CSV file beside the workbook, with the workbook's
guards (a size limit checked before reading, no formulas, text made safe to print).

Format: optional leading ``#`` lines (a logger's header, a line of origin), a header
row, ``time [s]`` first, then one or more of ``close_pressure``,
``regulator_pressure`` (gauge) and ``position`` (ram travel from open), each with its
unit in brackets (``close_pressure [psi]``, ``position [in]``); one sample a row,
comma- or semicolon-separated, times strictly increasing. Every problem is an
:class:`~bopreport.workbook.cells.Bad` whose message names the file and the row.
"""

from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path

from bopreport.constants import P_ATM
from bopreport.parameters import TRACE_CHANNELS, Trace
from bopreport.units import UnitError, to_si
from bopreport.workbook.cells import Bad
from bopreport.workbook.reader import safe_text
from bopreport.workbook.schema import MAX_PRESSURE

MAX_TRACE_BYTES = 5_000_000  # a logger's closing trace at 1 kHz for a minute is ~2 MB
MAX_TRACE_ROWS = 100_000
SUFFIXES = (".csv", ".txt")
DIMENSION = {
    "time": "time",
    "close_pressure": "pressure",
    "regulator_pressure": "pressure",
    "position": "length",
}
# Physical bounds [SI] of a sample: a value outside is a wrong unit or a broken file.
BOUNDS = {
    "time": (0.0, 3600.0),
    "close_pressure": (-P_ATM, MAX_PRESSURE),
    "regulator_pressure": (-P_ATM, MAX_PRESSURE),
    "position": (-0.1, 5.0),
}
_HEADER = re.compile(r"^\s*([A-Za-z][A-Za-z0-9_ ]*?)\s*(?:\[\s*(.*?)\s*\])?\s*$")
_FORMULA_START = ("=", "+", "@")  # '-' starts a negative number; checked as a number


def trace_path(name: str, workbook: Path) -> Path:
    """The trace file named in a row, resolved inside the workbook's folder."""
    if not name or "\x00" in name:
        raise Bad("trace_file is empty")
    folder = workbook.resolve().parent
    given = Path(name)
    if given.is_absolute():
        raise Bad(f"trace file '{safe_text(name)}' must be a path relative to the workbook")
    path = (folder / given).resolve()
    if folder not in path.parents:
        raise Bad(f"trace file '{safe_text(name)}' must lie in the workbook's folder {folder}")
    return path


def _open(path: Path, name: str) -> str:
    """The file's text, after the size and kind checks."""
    if not path.exists():
        raise Bad(f"trace file '{name}' does not exist (looked for {path})")
    if not path.is_file():
        raise Bad(f"trace file '{name}' is not a regular file")
    if path.suffix.lower() not in SUFFIXES:
        raise Bad(f"trace file '{name}' must be a .csv file")
    size = path.stat().st_size
    if size > MAX_TRACE_BYTES:
        raise Bad(
            f"trace file '{name}' is {size:,} bytes; at most {MAX_TRACE_BYTES:,} are read "
            "(resample it)"
        )
    data = path.read_bytes()[: MAX_TRACE_BYTES + 1]
    if b"\x00" in data or data[:2] == b"PK":
        raise Bad(f"trace file '{name}' is not a text file")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise Bad(f"trace file '{name}' is not UTF-8 text (byte {exc.start})") from None


def _columns(header: list[str], name: str, line: int) -> list[tuple[str, str] | None]:
    """(channel, unit) per column; None for a column that is not read."""
    out: list[tuple[str, str] | None] = []
    for i, cell in enumerate(header):
        text = cell.strip()
        if text.startswith(_FORMULA_START):
            raise Bad(f"trace file '{name}' row {line} column {i + 1}: a formula is not read")
        m = _HEADER.match(text)
        key = m.group(1).strip().lower().replace(" ", "_") if m else ""
        if key not in DIMENSION:
            out.append(None)
            continue
        unit = (m.group(2) or "").strip() if m else ""
        if not unit:
            raise Bad(f"trace file '{name}' row {line}: header '{safe_text(text)}' needs [unit]")
        try:
            to_si(1.0, unit, DIMENSION[key])
        except UnitError as exc:
            where = f"trace file '{name}' row {line}"
            raise Bad(f"{where}: header '{safe_text(text)}': {exc}") from None
        out.append((key, unit))
    keys = [c[0] for c in out if c]
    if not keys or keys[0] != "time" or out[0] is None:
        raise Bad(f"trace file '{name}' row {line}: the first column must be 'time [s]'")
    if len(set(keys)) != len(keys):
        raise Bad(f"trace file '{name}' row {line}: a column appears twice")
    if len(keys) < 2:
        choices = ", ".join(TRACE_CHANNELS)
        raise Bad(f"trace file '{name}' row {line}: no channel; add one of {choices}")
    return out


def _value(cell: str, key: str, unit: str, where: str) -> float:
    text = cell.strip()
    if text.startswith(_FORMULA_START):
        raise Bad(f"{where}: '{safe_text(text[:40])}' is a formula; enter the number")
    try:
        number = float(text)
    except ValueError:
        raise Bad(f"{where}: {key} '{safe_text(text[:40])}' is not a number") from None
    try:
        si = to_si(number, unit, DIMENSION[key])
    except UnitError:  # nan, inf: a logger's gap or overflow, not a sample
        raise Bad(f"{where}: {key} '{safe_text(text[:40])}' is not a finite number") from None
    lo, hi = BOUNDS[key]
    if not (math.isfinite(si) and lo <= si <= hi):
        raise Bad(f"{where}: {key} {text} {unit} is outside {lo:g} .. {hi:g} (SI); check the unit")
    return si


def _rows(body: str, dialect: str, shown: str, skipped: int) -> list[list[str]]:
    """The CSV rows, read one at a time so that a file of blank lines is refused at the row
    limit instead of after it is all in memory (a list per row: about 100 B each)."""
    rows: list[list[str]] = []
    reader = csv.reader(io.StringIO(body), delimiter=dialect)
    try:
        for row in reader:
            if len(rows) > MAX_TRACE_ROWS:
                more = f"more than {MAX_TRACE_ROWS:,} rows"
                raise Bad(f"trace file '{shown}' has {more}; resample it")
            rows.append(row)
    except csv.Error as exc:  # e.g. a field over csv's size limit: a broken or binary file
        line = skipped + reader.line_num
        raise Bad(f"trace file '{shown}' row {line}: not a CSV row ({exc})") from None
    return rows


def read_trace(name: str, workbook: Path) -> Trace:
    """The trace named ``name`` in a Measurements row of ``workbook``. Raises Bad."""
    path = trace_path(name, workbook)
    shown = safe_text(name)
    text = _open(path, shown)
    stream = io.StringIO(text)
    skipped, start = 0, 0  # leading '#' lines: a logger's header, a data set's line of origin
    for line in stream:
        if not line.lstrip().startswith("#"):
            break
        skipped, start = skipped + 1, stream.tell()
    body = text[start:]
    dialect = ";" if body.count(";") > body.count(",") else ","
    rows = _rows(body, dialect, shown, skipped)
    if not rows:
        raise Bad(f"trace file '{shown}' is empty")
    columns = _columns(rows[0], shown, skipped + 1)
    data: dict[str, list[float]] = {c[0]: [] for c in columns if c}
    for r, row in enumerate(rows[1:], start=skipped + 2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) < len(columns):
            raise Bad(f"trace file '{shown}' row {r}: {len(row)} values, the header has more")
        for cell, col in zip(row, columns, strict=False):
            if col is not None:
                data[col[0]].append(_value(cell, col[0], col[1], f"trace file '{shown}' row {r}"))
        t = data["time"]
        if len(t) > 1 and not t[-1] > t[-2]:
            raise Bad(f"trace file '{shown}' row {r}: time {t[-1]:g} s does not increase")
    if len(data["time"]) < 2:
        raise Bad(f"trace file '{shown}' has fewer than two samples")
    channels = tuple((k, tuple(v)) for k, v in data.items() if k != "time")
    return Trace(file=name, time=tuple(data["time"]), channels=channels)  # type: ignore[arg-type]
