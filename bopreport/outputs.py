"""Writing a build's files so that they appear whole or not at all (docs/contract.md section 3).

Single files: :func:`atomic_write_bytes` (and its text, JSON and CSV forms) write to a
temporary file in the target's own folder, flush and fsync it, then ``os.replace`` it
over the target. Any exception removes the temporary file and leaves an earlier target
untouched.

A set of files: :class:`OutputSet` stages every file of a build in a fresh folder beside
the output folder and, when all of them were written, swaps the whole folder in under a
lock (:mod:`bopreport.output_folder`): the folder then holds exactly that build's files
and its manifest.json. A build that fails half-way leaves the previous report,
results.json, CSVs and plots as they were.

Folder names derived from a workbook (its stem, a project name) pass through
:func:`safe_output_dir`, which keeps them inside the output folder whatever they hold;
:func:`prepare_output` checks, before a build does any work, that it can be written.
"""

from __future__ import annotations

import contextlib
import csv
import errno
import io
import json
import math
import os
import re
import shutil
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any

from bopreport.errors import OutputError
from bopreport.output_folder import (
    MANIFEST,
    OWNER,
    as_output_error,
    ensure_folder,
    folder_lock,
    fsync_dir,
    manifest_bytes,
    new_staging,
    output_fault,
    prepare_output_dir,
    recover,
    signals_deferred,
    swap_in,
)

_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")
_DOTS = re.compile(r"\.{2,}")
_COMPONENT = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
MAX_STEM = 100
# Names Windows refuses for a file or folder, whatever the extension.
_RESERVED = {"con", "prn", "aux", "nul"} | {f"{p}{i}" for p in ("com", "lpt") for i in range(10)}


class OutputPathError(OutputError, ValueError):
    """A file or folder name would leave the output folder, or is not a plain name."""


# --------------------------------------------------------------------------- names


def sanitise_stem(name: str, fallback: str = "workbook") -> str:
    """A file-system-safe stem from any text: only ``[A-Za-z0-9._-]``.

    Runs of other characters become one ``_``, runs of dots one ``.``, leading and
    trailing ``._-`` go, so ``'../../etc'`` gives ``'etc'`` and ``'BOP #1 (upper)'``
    gives ``'BOP_1_upper'``. Empty results take ``fallback``; at most 100 characters.
    """
    stem = _UNSAFE.sub("_", name)
    stem = _DOTS.sub(".", stem).strip("._-")[:MAX_STEM].strip("._-")
    if not stem:
        stem = fallback
    if stem.split(".")[0].lower() in _RESERVED:
        stem = f"_{stem}"
    return stem


def _inside(path: Path, folder: Path) -> bool:
    try:
        path.relative_to(folder)
    except ValueError:
        return False
    return True


def safe_output_dir(base: str | os.PathLike[str], name: str) -> Path:
    """``base / sanitise_stem(name)``, refused if it resolves outside ``base``.

    The folder is not created. A symbolic link at that name pointing elsewhere is
    refused too (the check compares resolved paths). Raises :class:`OutputPathError`.
    """
    try:
        root = Path(base).resolve()
        target = root / sanitise_stem(name)
        resolved = target.resolve()
    except (RuntimeError, OSError):  # Python 3.11 raises RuntimeError for a link loop
        raise output_fault(Path(base) / sanitise_stem(name), errno.ELOOP) from None
    if resolved.parent != root or not _inside(resolved, root):
        raise OutputPathError(f"output folder for {name!r} would leave {root}")
    return target


def prepare_output(base: str | os.PathLike[str], name: str) -> Path:
    """The output folder for ``name`` under ``base``, checked before a build does any
    work: ``base`` created if missing, nothing in the way, writable, not full; what a
    killed build left there is tidied. Raises OutputError (exit 4)."""
    ensure_folder(Path(base))
    target = safe_output_dir(base, name)
    prepare_output_dir(target)
    return target


def _check_relative(name: str) -> Path:
    """A relative file name made of safe components (``plots/scenario_1.png``)."""
    if not name or "\\" in name or name.startswith("/"):
        raise OutputPathError(f"{name!r} is not a relative file name")
    parts = name.split("/")
    for part in parts:
        if not _COMPONENT.match(part) or part in (".", ".."):
            raise OutputPathError(
                f"{name!r}: each part must be a plain name of [A-Za-z0-9._-] characters"
            )
    return Path(*parts)


# --------------------------------------------------------------------------- single files


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path.

    The temporary file lives in the same folder (so the rename cannot cross file
    systems), is fsynced before ``os.replace``, and is removed on any exception, in
    which case an earlier file at ``path`` is unchanged. The folder must exist.
    """
    target = Path(path)
    folder = target.parent
    fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    tmp = Path(tmp_name)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise
    fsync_dir(folder)
    return target


def atomic_write_text(path: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> Path:
    """:func:`atomic_write_bytes` of ``text`` encoded (UTF-8 by default, LF line ends)."""
    return atomic_write_bytes(path, text.encode(encoding))


def json_bytes(obj: Any) -> bytes:
    """``obj`` as indented UTF-8 JSON with a final newline.

    NaN and infinity are refused (ValueError): results.json carries ``null`` for a
    value that does not exist, never a number JSON cannot represent.
    """
    return (json.dumps(obj, indent=2, ensure_ascii=False, allow_nan=False) + "\n").encode()


def atomic_write_json(path: str | os.PathLike[str], obj: Any) -> Path:
    """:func:`json_bytes` written atomically."""
    return atomic_write_bytes(path, json_bytes(obj))


def _csv_cell(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return ""
    if isinstance(value, float):
        # float(): numpy 2 scalars are floats whose repr is "np.float64(...)"
        return repr(float(value))  # shortest text that reads back as the same float
    return value


def csv_bytes(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> bytes:
    """A CSV table (comma, ``\\r\\n`` per RFC 4180, UTF-8), floats at full precision."""
    buf = io.StringIO()
    writer = csv.writer(buf)
    writer.writerow(header)
    n = len(header)
    for i, row in enumerate(rows):
        if len(row) != n:
            raise ValueError(f"CSV row {i} has {len(row)} values, the header {n}")
        writer.writerow([_csv_cell(v) for v in row])
    return buf.getvalue().encode()


def atomic_write_csv(
    path: str | os.PathLike[str], header: Sequence[str], rows: Iterable[Sequence[Any]]
) -> Path:
    """:func:`csv_bytes` written atomically."""
    return atomic_write_bytes(path, csv_bytes(header, rows))


# --------------------------------------------------------------------------- sets of files


class OutputSet:
    """Stage a build's files, then swap them in as ``target``'s whole content.

    Use as a context manager::

        with OutputSet(out_dir, input_file="x.xlsx", input_sha256=digest) as out:
            out.write_json("results.json", data)
            render_pdf(context, figures, attachments, out.path("report.pdf"))
        # here out_dir holds these files and manifest.json, and nothing else; had
        # anything raised, out_dir would be as it was

    Files are staged in ``<parent>/.<name>.staging-<hex>/`` (the parent is created if
    missing). :meth:`commit` (called by a clean ``with`` exit) writes manifest.json last
    and swaps the staged folder in under the folder's lock; an exception in the
    ``with`` block discards the staging folder and changes nothing. OSErrors of the
    output (a full disk, a read-only folder) are raised as OutputError (exit 4).
    """

    def __init__(
        self,
        target: str | os.PathLike[str],
        *,
        input_file: str | None = None,
        input_sha256: str | None = None,
    ):
        self.target = Path(target)
        self._input = (input_file, input_sha256)
        self._names: list[Path] = []
        self._done = True  # nothing to release until the staging folder exists
        try:
            # a Ctrl-C that lands between the staging folder's mkdir and this object's
            # knowing it would leave the folder behind: it waits until the folder is
            # ours, then discards it (tests/test_interrupts.py sends SIGINT the moment
            # the folder appears)
            with signals_deferred():
                self._stage, self._owner = new_staging(self.target)
                self._done = False
        except BaseException:
            if not self._done:
                self.discard()
            raise

    # -- staging
    def path(self, name: str) -> Path:
        """Staging path for ``name``: write it yourself (e.g. a PDF renderer)."""
        self._require_open()
        rel = _check_relative(name)
        if rel == Path(MANIFEST):
            raise OutputPathError(f"{MANIFEST} is written by the commit")
        staged = self._stage / rel
        staged.parent.mkdir(parents=True, exist_ok=True)
        if rel not in self._names:
            self._names.append(rel)
        return staged

    def write_bytes(self, name: str, data: bytes) -> Path:
        return atomic_write_bytes(self.path(name), data)

    def write_text(self, name: str, text: str) -> Path:
        return atomic_write_text(self.path(name), text)

    def write_json(self, name: str, obj: Any) -> Path:
        return atomic_write_json(self.path(name), obj)

    def write_csv(self, name: str, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
        return atomic_write_csv(self.path(name), header, rows)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.as_posix() for p in self._names)

    # -- finishing
    def _require_open(self) -> None:
        if self._done:
            raise RuntimeError("this OutputSet is already committed or discarded")

    def commit(self) -> list[Path]:
        """Write manifest.json, swap the staged folder in; returns the files' final paths."""
        self._require_open()
        missing = [n.as_posix() for n in self._names if not (self._stage / n).is_file()]
        if missing:
            self.discard()
            raise FileNotFoundError(f"staged outputs were never written: {', '.join(missing)}")
        try:
            atomic_write_bytes(self._stage / MANIFEST, manifest_bytes(self._stage, *self._input))
            with folder_lock(self.target):
                recover(self.target)
                os.unlink(self._stage / OWNER)  # the lock stays held through self._owner
                swap_in(self._stage, self.target)
        except OSError as exc:
            self.discard()
            raise output_fault(self.target, exc) from exc
        except BaseException:
            self.discard()
            raise
        self._release()
        return [self.target / rel for rel in self._names]

    def discard(self) -> None:
        """Remove the staging folder; the target folder is left as it was."""
        shutil.rmtree(self._stage, ignore_errors=True)
        self._release()

    def _release(self) -> None:
        if not self._done:
            os.close(self._owner)
        self._done = True

    def __enter__(self) -> OutputSet:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self._done:
            return
        if exc_type is None:
            self.commit()
            return
        self.discard()
        if isinstance(exc, OSError):
            fault = as_output_error(exc, self._stage, self.target)
            if fault is not None:
                raise fault from exc

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)
