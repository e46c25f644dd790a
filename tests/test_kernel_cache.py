"""The compiled kernel's disk cache is keyed by the source it compiles (simulation.kernel).

numba invalidates a cached function when the file that defines it changes, not when a
function it calls (and links into its cache entry) changes in another file. The kernel
compiles the laws of hydraulics/scalar.py into entry points defined in kernel.py, so it
names those entry points after a hash of both files (kernel.SOURCE_KEY).

Shown here on a two-file toy in fresh processes, with the kernel's own ``keyed`` and
``source_key``: without the key, an edit of the callee's file leaves numba loading the
old machine code (the hazard is real); with it, the edit compiles afresh, and an
unchanged source still loads from the cache. Then the kernel's key covers every file it
compiles, and changes with any byte of them.
"""

from __future__ import annotations

import inspect
import os
import pickle
import subprocess
import sys
from pathlib import Path

import pytest

from bopreport.hydraulics import scalar
from bopreport.simulation import kernel

ROOT = Path(__file__).resolve().parents[1]

LAW = "def law(x):\n    return x + {}\n"
ENTRY = """\
import sys
from pathlib import Path

import numba

import toy_law
from bopreport.simulation.kernel import keyed, source_key

law = numba.njit(toy_law.law)


def entry(x):
    return law(x)


if sys.argv[1] == "keyed":
    keyed(entry, source_key((Path(toy_law.__file__), Path(__file__))))
entry = numba.njit(cache=True)(entry)
print(entry(1.0), sum(entry.stats.cache_hits.values()))
"""


def _run(folder: Path, mode: str) -> tuple[float, int]:
    """The toy entry's value and its cache hits (1: loaded from numba's disk cache)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(folder), str(ROOT)])
    env["NUMBA_CACHE_DIR"] = str(folder / "cache")
    out = subprocess.run(
        [sys.executable, str(folder / "toy_entry.py"), mode],
        cwd=folder, env=env, capture_output=True, text=True, check=True, timeout=300,
    )  # fmt: skip
    value, hits = out.stdout.split()
    return float(value), int(hits)


def test_an_edit_of_a_compiled_callee_recompiles_only_with_the_key(tmp_path: Path) -> None:
    pytest.importorskip("numba")
    (tmp_path / "toy_law.py").write_text(LAW.format("1.0"))
    (tmp_path / "toy_entry.py").write_text(ENTRY)
    assert _run(tmp_path, "plain") == (2.0, 0)  # compiled
    assert _run(tmp_path, "plain") == (2.0, 1)  # loaded from the disk cache
    assert _run(tmp_path, "keyed") == (2.0, 0)  # its own entry
    assert _run(tmp_path, "keyed") == (2.0, 1)
    (tmp_path / "toy_law.py").write_text(LAW.format("2.0"))  # edit the callee only
    assert _run(tmp_path, "plain") == (2.0, 1)  # numba alone: the old machine code
    assert _run(tmp_path, "keyed") == (3.0, 0)  # keyed: compiled afresh from the edit
    assert _run(tmp_path, "keyed") == (3.0, 1)  # and cached again


def _compiled_files() -> set[Path]:
    fns = [*scalar.LAWS.values()] + [getattr(kernel, name) for name in kernel._ORDER]
    return {Path(inspect.getfile(getattr(fn, "py_func", fn))).resolve() for fn in fns}


def test_the_key_covers_every_file_the_kernel_compiles() -> None:
    assert _compiled_files() == {p.resolve() for p in kernel.SOURCES}
    for name in kernel.ENTRY_POINTS:  # the names numba files their cache entries under
        obj = getattr(kernel, name)
        fn = getattr(obj, "py_func", obj)
        assert fn.__qualname__ == f"{name}_{kernel.SOURCE_KEY}"
        assert pickle.loads(pickle.dumps(fn)) is fn  # still found by its (keyed) name


def test_the_key_changes_with_any_edit_of_those_files(tmp_path: Path) -> None:
    copies = []
    for path in kernel.SOURCES:
        copy = tmp_path / path.name
        copy.write_bytes(path.read_bytes())
        copies.append(copy)
    assert kernel.source_key(tuple(copies)) == kernel.SOURCE_KEY
    for copy in copies:
        text = copy.read_bytes()
        copy.write_bytes(text.replace(b"0.5 *", b"0.5*", 1))  # one space less
        assert kernel.source_key(tuple(copies)) != kernel.SOURCE_KEY
        copy.write_bytes(text)
