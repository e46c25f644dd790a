"""One build's folder as one set of files (docs/contract.md sections 3 and 4).

A build's files are staged in a fresh folder beside the target,
``<parent>/.<name>.staging-<hex>/``, which ends with ``manifest.json`` (every file's
path and SHA-256, the input's name and SHA-256, the tool version, and ``complete: true``
as its last key). The staged folder then replaces the target by two renames under an
exclusive ``fcntl.flock`` on ``<parent>/.<name>.lock``: the target is moved aside to
``.<name>.previous-<hex>``, the staged folder takes its name, the old one is removed.
So the target holds exactly one build's files; files of an earlier build (a
``scenario_2.csv`` from a build that had a drill pipe) go with the old folder, and a
symlink the old folder held (``plots/`` -> elsewhere) is removed, never written through.

A process killed (SIGKILL, power loss) leaves at most a staging folder, and, between the
two renames, the old folder aside with no target. :func:`recover` (run under the lock
before every commit and by :func:`prepare_output_dir` before a build) puts the old
folder back and removes staging folders whose owner is gone: each staging folder holds
``.owner``, flocked by the live build that writes it. A reader tells a complete set by
:func:`verify_set`.

Faults become :class:`~bopreport.errors.OutputError` (exit 4) with the path and the
operating system's reason: :func:`prepare_output_dir` finds those that can be known
before any work (a folder that cannot be created or written, a file in the way, a
symlink loop, no free space), :func:`as_output_error` those met while writing.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import json
import os
import re
import secrets
import shutil
import signal
import stat
import threading
import time
from collections.abc import Iterator
from pathlib import Path

from bopreport import __version__
from bopreport.errors import OutputError

try:
    import fcntl
except ImportError:  # Windows: no flock; commits there are not serialised
    fcntl = None  # type: ignore[assignment]

MANIFEST = "manifest.json"
OWNER = ".owner"  # inside a staging folder, flocked by the build writing it
LOCK_TIMEOUT_S = 120.0  # a commit waits this long for another build's commit
LOCK_POLL_S = 0.05
# errno values of a write that failed because of the output (an OSError without a
# file name, e.g. ENOSPC from a buffered write, counts as an output fault only if here)
OUTPUT_ERRNOS = frozenset(
    {
        errno.ENOSPC,
        errno.EDQUOT,
        errno.EROFS,
        errno.EACCES,
        errno.EPERM,
        errno.EBUSY,
        errno.ETXTBSY,
        errno.EFBIG,
        errno.EIO,
        errno.ENOTDIR,
        errno.EISDIR,
        errno.ELOOP,
        errno.ENAMETOOLONG,
    }
)


# --------------------------------------------------------------------------- faults


def shown(path: str | os.PathLike[str]) -> str:
    """``path`` as printable text: bytes that are not UTF-8 appear as ``\\xff``."""
    return os.fsencode(path).decode("utf-8", "backslashreplace")


def output_fault(path: str | os.PathLike[str], reason: OSError | int | str) -> OutputError:
    """``could not write the output: PATH: REASON`` (the OS's strerror for an errno)."""
    if isinstance(reason, OSError):
        reason = reason.strerror or str(reason)
    elif isinstance(reason, int):
        reason = os.strerror(reason)
    text = shown(path)
    return OutputError(f"could not write the output: {text}: {reason}", path=text, reason=reason)


def as_output_error(exc: OSError, stage: Path, target: Path) -> OutputError | None:
    """The OutputError an OSError met while staging stands for (a staged file named by
    its final path under ``target``), or None when it is not an output fault (e.g. a
    template file that cannot be read)."""
    name = exc.filename
    if name is None or isinstance(name, int):
        return output_fault(target, exc) if exc.errno in OUTPUT_ERRNOS else None
    path = Path(os.fsdecode(name))
    for root, shown_as in ((stage, target), (target, target)):
        if path == root or root in path.parents:
            return output_fault(shown_as / path.relative_to(root), exc)
    return None


def require_utf8_name(path: Path) -> None:
    """Refuse an input whose file name is not UTF-8: results.json, manifest.json and the
    report record the name, and could not be written with it."""
    try:
        path.name.encode("utf-8")
    except UnicodeEncodeError:
        raise output_fault(
            path,
            "the file name is not valid UTF-8, and results.json, manifest.json and the "
            "report record it; rename the file",
        ) from None


# --------------------------------------------------------------------------- before the work


def ensure_folder(folder: Path) -> None:
    """``folder`` exists (created with its parents if missing) and can be written."""
    try:
        st = os.stat(folder)
    except FileNotFoundError:
        try:
            os.makedirs(folder, exist_ok=True)
        except OSError as exc:
            raise output_fault(exc.filename or folder, exc) from None
        return
    except OSError as exc:  # ENOTDIR (a file on the way), ELOOP, EACCES
        raise output_fault(folder, exc) from None
    if not stat.S_ISDIR(st.st_mode):
        raise output_fault(folder, errno.ENOTDIR)
    if not os.access(folder, os.W_OK | os.X_OK):  # root passes; its faults show when written
        raise output_fault(folder, errno.EACCES)


def check_target(target: Path) -> None:
    """What is at ``target`` can be replaced: nothing, a folder, or a link to one."""
    if not os.path.lexists(target):
        return
    try:
        st = os.stat(target)
    except OSError as exc:  # a dangling link or a loop: not ours to remove
        raise output_fault(target, exc) from None
    if not stat.S_ISDIR(st.st_mode):
        raise output_fault(target, f"{os.strerror(errno.ENOTDIR)} (a file is in the way)")
    if not os.path.islink(target) and not os.access(target, os.W_OK | os.X_OK):
        raise output_fault(target, errno.EACCES)  # a folder is renamed aside: needs write


def check_free_space(folder: Path) -> None:
    """A file system with no block left (pseudo file systems, with no blocks at all, pass:
    their faults show when written)."""
    with contextlib.suppress(OSError, AttributeError):  # statvfs: POSIX only
        st = os.statvfs(folder)
        if st.f_blocks > 0 and st.f_bavail == 0:
            raise output_fault(folder, errno.ENOSPC)


# --------------------------------------------------------------------------- the lock


def _try_flock(fd: int, mode: int) -> bool:
    try:
        fcntl.flock(fd, mode | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True


def _still_named(fd: int, path: Path) -> bool:
    """The locked file is still the one at ``path`` (a releasing holder unlinks it)."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return False
    here = os.fstat(fd)
    return (st.st_dev, st.st_ino) == (here.st_dev, here.st_ino)


@contextlib.contextmanager
def folder_lock(target: Path, timeout: float | None = None) -> Iterator[None]:
    """Hold the exclusive lock on ``target`` (``<parent>/.<name>.lock``).

    The holder removes the lock file when it lets go, so no lock file stays in the
    output folder; a waiter that then finds its locked file gone tries again.
    Raises OutputError (exit 4) when the file cannot be created, or after ``timeout``
    seconds (default LOCK_TIMEOUT_S) with another build holding it.
    """
    if fcntl is None:
        yield
        return
    path = target.parent / f".{target.name}.lock"
    deadline = time.monotonic() + (LOCK_TIMEOUT_S if timeout is None else timeout)
    while True:
        try:
            fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o644)
        except OSError as exc:
            why = f"{exc.strerror} (creating the lock file {path.name})"
            raise output_fault(target.parent, why) from None
        got = False
        try:
            got = _try_flock(fd, fcntl.LOCK_EX)
            if got and _still_named(fd, path):
                break
        except BaseException:
            os.close(fd)
            raise
        os.close(fd)
        if not got and time.monotonic() >= deadline:
            raise output_fault(target, "locked by another build that is writing it")
        if not got:
            time.sleep(LOCK_POLL_S)
    try:
        yield
    finally:
        with contextlib.suppress(OSError):
            os.unlink(path)
        os.close(fd)


# --------------------------------------------------------------------------- leftovers


def _siblings(target: Path, kind: str) -> list[Path]:
    """``.<name>.<kind>-<hex>`` folders beside ``target`` (staging or previous)."""
    pattern = re.compile(rf"\.{re.escape(target.name)}\.{kind}-[0-9a-f]{{8}}")
    try:
        names = os.listdir(target.parent)
    except OSError:
        return []
    return sorted(target.parent / n for n in names if pattern.fullmatch(n))


def _remove(path: Path) -> None:
    """Remove a file, a link (not what it points to) or a folder tree; quietly."""
    with contextlib.suppress(OSError):
        if os.path.islink(path) or not os.path.isdir(path):
            os.unlink(path)
        else:
            shutil.rmtree(path, ignore_errors=True)


def _abandoned(stage: Path) -> bool:
    """No live build holds the staging folder's ``.owner`` lock."""
    if os.path.islink(stage) or not os.path.isdir(stage):
        return True
    try:
        fd = os.open(stage / OWNER, os.O_RDWR)
    except FileNotFoundError:
        return True  # its owner let go just before committing, or never took it
    except OSError:
        return False
    try:
        return fcntl is None or _try_flock(fd, fcntl.LOCK_EX)
    finally:
        os.close(fd)


def recover(target: Path) -> None:
    """Undo what a killed build left beside ``target``; call it under :func:`folder_lock`.

    With no target but an old folder moved aside (killed between the two renames of a
    commit), the old folder goes back: the killed build never said it had finished.
    Other moved-aside folders and staging folders whose owner is gone are removed.
    """
    aside = _siblings(target, "previous")
    if aside and not os.path.lexists(target):
        complete = [p for p in aside if not verify_set(p)]
        back = max(complete or aside, key=lambda p: p.lstat().st_mtime)
        try:
            os.rename(back, target)
        except OSError:
            return  # keep every copy; the commit that follows reports the fault
        aside.remove(back)
    for path in aside:
        _remove(path)
    if fcntl is not None:
        for stage in _siblings(target, "staging"):
            if _abandoned(stage):
                _remove(stage)


def prepare_output_dir(target: Path) -> None:
    """Check, before any work, that ``target`` can be written; tidy what a killed build
    left. Raises OutputError (exit 4) with the path and the reason."""
    ensure_folder(target.parent)
    check_target(target)
    with folder_lock(target):  # creating the lock file is the test that the folder takes files
        recover(target)
        check_free_space(target.parent)


# --------------------------------------------------------------------------- staging and swap


def _unique(target: Path, kind: str) -> Path:
    return target.parent / f".{target.name}.{kind}-{secrets.token_hex(4)}"


def new_staging(target: Path) -> tuple[Path, int]:
    """A fresh staging folder beside ``target`` and the fd holding its ``.owner`` lock.

    Made under the folder lock, so no other build's :func:`recover` sees it unowned.
    """
    ensure_folder(target.parent)
    with folder_lock(target):
        recover(target)
        while True:
            stage = _unique(target, "staging")
            try:
                os.mkdir(stage)
                break
            except FileExistsError:
                continue
            except OSError as exc:
                raise output_fault(target.parent, exc) from None
        fd = -1
        try:
            fd = os.open(stage / OWNER, os.O_CREAT | os.O_RDWR, 0o600)
            if fcntl is not None:
                fcntl.flock(fd, fcntl.LOCK_EX)
        except BaseException as exc:  # an OSError, or Ctrl-C: leave no staging folder
            if fd >= 0:
                os.close(fd)
            shutil.rmtree(stage, ignore_errors=True)
            if isinstance(exc, OSError):
                raise output_fault(target.parent, exc) from None
            raise
    return stage, fd


def _sha256(path: Path) -> str:
    with path.open("rb") as fh:
        return hashlib.file_digest(fh, "sha256").hexdigest()


def _files(folder: Path) -> list[str]:
    """Relative paths of the regular files under ``folder``, sorted; links not followed."""
    found = []
    for root, dirs, files in os.walk(folder):
        here = Path(root)
        for name in files + [d for d in dirs if os.path.islink(here / d)]:
            found.append((here / name).relative_to(folder).as_posix())
    return sorted(found)


def manifest_bytes(stage: Path, input_file: str | None, input_sha256: str | None) -> bytes:
    """manifest.json of the files staged in ``stage`` (``complete: true`` last)."""
    files = [
        {"path": rel, "sha256": _sha256(stage / rel), "bytes": (stage / rel).stat().st_size}
        for rel in _files(stage)
        if rel not in (MANIFEST, OWNER)
    ]
    doc = {
        "tool": {"name": "bopreport", "version": __version__},
        "input": {"file": input_file, "sha256": input_sha256},
        "files": files,
        "complete": True,
    }
    return (json.dumps(doc, indent=2, ensure_ascii=False) + "\n").encode("utf-8")


@contextlib.contextmanager
def signals_deferred() -> Iterator[None]:
    """Ctrl-C or SIGTERM waits until the block is done: both renames of a swap (a handler
    in between would have to undo the first one), or a staging folder's creation (an
    interrupt between its mkdir and its owner would leave it behind); SIGKILL cannot
    wait, which :func:`recover` handles.

    The hold is on Python's handlers, not the thread's signal mask: a build has more
    threads (the pool's manager, the progress display), the kernel hands a signal the
    main thread blocks to one of them, and Python then runs the handler in the main
    thread at once (tests/test_staging_signals.py). A signal held is raised again, to
    the handler that was in place, when the block ends.
    """
    if threading.current_thread() is not threading.main_thread():
        # handlers run in the main thread only, so nothing interrupts this one (and only
        # the main thread may set them)
        yield
        return
    held: list[int] = []

    def hold(signum: int, _frame: object) -> None:
        held.append(signum)

    previous = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        if signal.getsignal(sig) is not None:  # None: set outside Python, left alone
            previous[sig] = signal.signal(sig, hold)
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        for sig in dict.fromkeys(held):
            signal.raise_signal(sig)


def swap_in(stage: Path, target: Path) -> None:
    """Replace ``target`` by ``stage``: two renames, then the old folder is removed.
    Call under :func:`folder_lock`. On failure the old folder is back at ``target``."""
    aside = None
    # the old folder's removal is inside the hold too: an interrupt right after the
    # renames would leave it aside (harmless: the next build's recover removes it)
    with signals_deferred():
        if os.path.lexists(target):
            aside = _unique(target, "previous")
            os.rename(target, aside)
        try:
            os.rename(stage, target)
        except BaseException:
            if aside is not None:
                with contextlib.suppress(OSError):
                    os.rename(aside, target)
            raise
        fsync_dir(target.parent)
        if aside is not None:
            _remove(aside)


def fsync_dir(folder: Path) -> None:
    # Makes a rename durable; not possible on every platform (Windows).
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


# --------------------------------------------------------------------------- readers


def verify_set(folder: str | os.PathLike[str]) -> list[str]:
    """What keeps ``folder`` from being one build's complete set; empty when it is one.

    A complete set has manifest.json with ``complete: true``, and exactly the files it
    lists, each with its SHA-256. A reader that reads the files while another build
    commits compares what it read with the manifest it read first.
    """
    folder = Path(folder)
    try:
        doc = json.loads((folder / MANIFEST).read_bytes())
    except (OSError, ValueError) as exc:
        return [f"{MANIFEST}: cannot be read ({exc})"]
    if not isinstance(doc, dict) or doc.get("complete") is not True:
        return [f"{MANIFEST}: not marked complete"]
    listed = {f.get("path"): f.get("sha256") for f in doc.get("files", [])}
    problems = []
    for rel, digest in listed.items():
        path = folder / str(rel)
        if os.path.islink(path) or not path.is_file():
            problems.append(f"{rel}: missing")
        elif _sha256(path) != digest:
            problems.append(f"{rel}: SHA-256 differs from the manifest")
    extra = [rel for rel in _files(folder) if rel not in listed and rel != MANIFEST]
    return problems + [f"{rel}: not in the manifest" for rel in extra]
