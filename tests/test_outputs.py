"""Atomic writes, safe output folders and all-or-nothing output sets (bopreport.outputs).

Expected behaviour comes from docs/contract.md section 3: files appear whole or not at all,
and a failed build leaves the previous report untouched.
"""

from __future__ import annotations

import csv
import errno
import hashlib
import json
import math
import os
import shutil
import signal
from pathlib import Path

import numpy as np
import pytest

from bopreport.errors import OutputError
from bopreport.output_folder import folder_lock, prepare_output_dir, verify_set
from bopreport.outputs import (
    OutputPathError,
    OutputSet,
    atomic_write_bytes,
    atomic_write_csv,
    atomic_write_json,
    atomic_write_text,
    safe_output_dir,
    sanitise_stem,
)


def _leftovers(folder: Path) -> list[str]:
    """Hidden files in ``folder``, and its staging, moved-aside and lock files beside it."""
    inside = [p.name for p in folder.iterdir() if p.name.startswith(".")]
    beside = [p.name for p in folder.parent.glob(f".{folder.name}.*")]
    return sorted(inside + beside)


# --------------------------------------------------------------------------- single files


def test_atomic_write_replaces_whole_file(tmp_path: Path) -> None:
    target = tmp_path / "report.pdf"
    target.write_bytes(b"old")
    atomic_write_bytes(target, b"new content")
    assert target.read_bytes() == b"new content"
    assert _leftovers(tmp_path) == []


def test_failed_json_write_leaves_old_file_and_no_temp(tmp_path: Path) -> None:
    target = tmp_path / "results.json"
    target.write_text('{"verdict": "PASS"}')
    with pytest.raises(TypeError):
        atomic_write_json(target, {"verdict": object()})  # not serialisable
    assert target.read_text() == '{"verdict": "PASS"}'
    assert _leftovers(tmp_path) == []


def test_failure_during_write_removes_temp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "report.pdf"
    target.write_bytes(b"previous report")

    def failing_fsync(fd: int) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", failing_fsync)
    with pytest.raises(OSError, match="disk full"):
        atomic_write_bytes(target, b"x" * 10_000)
    assert target.read_bytes() == b"previous report"
    assert _leftovers(tmp_path) == []


def test_json_refuses_nan(tmp_path: Path) -> None:
    # results.json carries null for a missing value; NaN is not JSON
    with pytest.raises(ValueError):
        atomic_write_json(tmp_path / "r.json", {"closing_time_s": math.nan})
    assert not (tmp_path / "r.json").exists()


def test_json_and_text_round_trip(tmp_path: Path) -> None:
    data = {"project": "Ærøy field \u2014 <b>", "t": 7.123456789012345, "none": None}
    atomic_write_json(tmp_path / "r.json", data)
    assert json.loads((tmp_path / "r.json").read_text(encoding="utf-8")) == data
    atomic_write_text(tmp_path / "a.txt", "line 1\nline 2\n")
    assert (tmp_path / "a.txt").read_bytes() == b"line 1\nline 2\n"


def test_csv_full_precision_and_row_length(tmp_path: Path) -> None:
    value = 0.1 + 0.2  # 0.30000000000000004: must survive the round trip exactly
    atomic_write_csv(tmp_path / "s.csv", ["t [s]", "x [m]"], [[0.0, value], [1.0, 2.5]])
    with (tmp_path / "s.csv").open(newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t [s]", "x [m]"]
    assert float(rows[1][1]) == value
    # numpy scalars (what a Result's series hold) are written as plain numbers
    atomic_write_csv(tmp_path / "n.csv", ["x [m]"], [[np.float64(value)], [np.float32(0.5)]])
    with (tmp_path / "n.csv").open(newline="") as fh:
        cells = [r[0] for r in csv.reader(fh)][1:]
    assert float(cells[0]) == value
    assert float(cells[1]) == 0.5
    with pytest.raises(ValueError, match="row 0"):
        atomic_write_csv(tmp_path / "bad.csv", ["a", "b"], [[1.0]])
    assert not (tmp_path / "bad.csv").exists()


# --------------------------------------------------------------------------- names


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("thesis_case", "thesis_case"),
        ("../../etc", "etc"),
        ("..", "workbook"),
        ("/etc/passwd", "etc_passwd"),
        ("BOP #1 (upper)", "BOP_1_upper"),
        ("a\\..\\b", "a_._b"),
        ("<img src=x>", "img_src_x"),
        ("CON", "_CON"),
        ("", "workbook"),
    ],
)
def test_sanitise_stem(name: str, expected: str) -> None:
    stem = sanitise_stem(name)
    assert stem == expected
    assert "/" not in stem and "\\" not in stem and stem not in (".", "..")


@pytest.mark.parametrize("name", ["../../etc", "..", "/etc", "a/../../b", "~root", "x\x00y"])
def test_safe_output_dir_stays_inside(tmp_path: Path, name: str) -> None:
    base = tmp_path / "output"
    out = safe_output_dir(base, name)
    assert out.resolve().parent == base.resolve()


def test_safe_output_dir_refuses_symlink_out(tmp_path: Path) -> None:
    base = tmp_path / "output"
    base.mkdir()
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    (base / "case").symlink_to(outside, target_is_directory=True)
    with pytest.raises(OutputPathError):
        safe_output_dir(base, "case")
    assert issubclass(OutputPathError, OutputError)  # the CLI maps it to an exit code


# --------------------------------------------------------------------------- output sets


def test_output_set_commits_all_files(tmp_path: Path) -> None:
    out = tmp_path / "output" / "case"
    with OutputSet(out) as files:
        files.write_json("results.json", {"verdict": "PASS"})
        files.write_csv("scenario_1.csv", ["t [s]"], [[0.0]])
        files.write_bytes("plots/scenario_1_response.png", b"\x89PNG")
        files.path("report.pdf").write_bytes(b"%PDF-1.7")
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()) == [
        "manifest.json",
        "plots/scenario_1_response.png",
        "report.pdf",
        "results.json",
        "scenario_1.csv",
    ]
    assert verify_set(out) == []
    assert _leftovers(out) == []


def test_failed_build_leaves_previous_set_untouched(tmp_path: Path) -> None:
    out = tmp_path / "case"
    with OutputSet(out) as files:
        files.write_bytes("report.pdf", b"report rev A")
        files.write_json("results.json", {"rev": "A"})
    with pytest.raises(RuntimeError, match="render failed"), OutputSet(out) as files:
        files.write_json("results.json", {"rev": "B"})  # written first ...
        raise RuntimeError("render failed")  # ... then the PDF render fails
    assert (out / "report.pdf").read_bytes() == b"report rev A"
    assert json.loads((out / "results.json").read_text()) == {"rev": "A"}
    assert _leftovers(out) == []


def test_commit_refuses_a_file_never_written(tmp_path: Path) -> None:
    out = tmp_path / "case"
    (out).mkdir()
    (out / "report.pdf").write_bytes(b"old")
    files = OutputSet(out)
    files.path("report.pdf")  # asked for, never written
    with pytest.raises(FileNotFoundError, match=r"report\.pdf"):
        files.commit()
    assert (out / "report.pdf").read_bytes() == b"old"
    assert _leftovers(out) == []


def test_commit_rolls_back_when_the_swap_fails(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "case"
    with OutputSet(out) as files:
        files.write_bytes("a.txt", b"old a")
        files.write_bytes("b.txt", b"old b")
    files = OutputSet(out)
    files.write_bytes("a.txt", b"new a")
    files.write_bytes("b.txt", b"new b")
    real_rename = os.rename

    def rename(src: os.PathLike[str], dst: os.PathLike[str]) -> None:
        if ".staging-" in str(src):  # the new folder cannot take the name (EBUSY)
            raise OSError(errno.EBUSY, os.strerror(errno.EBUSY), str(src))
        real_rename(src, dst)

    monkeypatch.setattr(os, "rename", rename)
    with pytest.raises(OutputError, match="could not write the output") as err:
        files.commit()
    monkeypatch.setattr(os, "rename", real_rename)
    assert err.value.exit_code == 4 and err.value.reason == os.strerror(errno.EBUSY)
    assert (out / "a.txt").read_bytes() == b"old a"  # the old folder is back
    assert (out / "b.txt").read_bytes() == b"old b"
    assert verify_set(out) == []
    assert _leftovers(out) == []


@pytest.mark.parametrize("name", ["../x", "/abs", "a/../b", ".hidden", "", "a\\b", "a/./b"])
def test_output_set_refuses_unsafe_names(tmp_path: Path, name: str) -> None:
    with OutputSet(tmp_path / "case") as files, pytest.raises(OutputPathError):
        files.path(name)


# --------------------------------------------------------------------------- one build, one set
# (issue 11, items 6-8: a manifest, no stale files, no symlink written through, a commit
# that is one swap under a lock, and recovery from a build killed at any point)


def _set(out: Path, tag: str, names: tuple[str, ...] = ("results.json", "report.pdf")) -> None:
    with OutputSet(out, input_file="x.xlsx", input_sha256="ab" * 32) as files:
        for name in names:
            files.write_text(name, f"{tag} {name}")


def _tags(out: Path) -> set[str]:
    return {p.read_text().split()[0] for p in out.rglob("*") if p.is_file() and p.suffix != ".json"}


def test_manifest_lists_every_file_the_input_and_the_tool(tmp_path: Path) -> None:
    from bopreport import __version__

    out = tmp_path / "case"
    _set(out, "A", ("results.json", "report.pdf", "plots/scenario_1_x.svg"))
    raw = (out / "manifest.json").read_text()
    doc = json.loads(raw)
    assert doc["tool"] == {"name": "bopreport", "version": __version__}
    assert doc["input"] == {"file": "x.xlsx", "sha256": "ab" * 32}
    assert [f["path"] for f in doc["files"]] == [
        "plots/scenario_1_x.svg",
        "report.pdf",
        "results.json",
    ]
    for f in doc["files"]:
        data = (out / f["path"]).read_bytes()
        assert f["sha256"] == hashlib.sha256(data).hexdigest() and f["bytes"] == len(data)
    assert list(doc)[-1] == "complete" and doc["complete"] is True  # the marker comes last
    assert raw.rstrip().endswith('"complete": true\n}')


def test_verify_set_tells_a_complete_set_from_a_broken_one(tmp_path: Path) -> None:
    out = tmp_path / "case"
    _set(out, "A")
    assert verify_set(out) == []
    (out / "report.pdf").write_text("B report.pdf")  # another build's file beside ours
    (out / "scenario_2.csv").write_text("stale")
    assert verify_set(out) == [
        "report.pdf: SHA-256 differs from the manifest",
        "scenario_2.csv: not in the manifest",
    ]
    (out / "results.json").unlink()
    assert "results.json: missing" in verify_set(out)
    doc = json.loads((out / "manifest.json").read_text())
    doc["complete"] = False
    (out / "manifest.json").write_text(json.dumps(doc))
    assert verify_set(out) == ["manifest.json: not marked complete"]
    (out / "manifest.json").unlink()
    assert verify_set(out)[0].startswith("manifest.json: cannot be read")


def test_a_rebuild_removes_the_files_of_the_earlier_build(tmp_path: Path) -> None:
    out = tmp_path / "case"
    # the earlier build had a drill pipe: scenario_2.csv and its plots
    _set(out, "A", ("results.json", "scenario_1.csv", "scenario_2.csv", "plots/scenario_2_x.svg"))
    (out / "notes.txt").write_text("dropped into the folder by hand")
    _set(out, "B", ("results.json", "scenario_1.csv", "plots/scenario_1_x.svg"))
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*")) == [
        "manifest.json",
        "plots",
        "plots/scenario_1_x.svg",
        "results.json",
        "scenario_1.csv",
    ]
    assert _tags(out) == {"B"} and verify_set(out) == []
    assert _leftovers(out) == []


def test_symlinks_inside_the_output_are_not_followed(tmp_path: Path) -> None:
    out = tmp_path / "output" / "case"
    _set(out, "A", ("results.json", "plots/scenario_1_x.svg"))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "scenario_1_x.svg").write_text("precious plot")
    (elsewhere / "results.json").write_text("precious results")
    shutil.rmtree(out / "plots")
    (out / "plots").symlink_to(elsewhere, target_is_directory=True)
    (out / "results.json").unlink()
    (out / "results.json").symlink_to(elsewhere / "results.json")
    _set(out, "B", ("results.json", "plots/scenario_1_x.svg"))
    assert (elsewhere / "scenario_1_x.svg").read_text() == "precious plot"
    assert (elsewhere / "results.json").read_text() == "precious results"
    assert not (out / "plots").is_symlink() and not (out / "results.json").is_symlink()
    assert _tags(out) == {"B"} and verify_set(out) == []


def _fork(work) -> int:
    """Run ``work()`` in a forked child (exit 0 when it returns, 1 when it raises)."""
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        code = 1
        try:
            work()
            code = 0
        finally:
            os._exit(code)
    return pid


def _status(pid: int, flags: int = 0) -> int | None:
    """The child's exit status, negative for a signal; None while it runs (WNOHANG)."""
    done, status = os.waitpid(pid, flags)
    if done == 0:
        return None
    return -os.WTERMSIG(status) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)


def _in_child(work) -> int | None:
    return _status(_fork(work))


def test_a_killed_builds_staging_folder_goes_with_the_next_build(tmp_path: Path) -> None:
    out = tmp_path / "case"
    _set(out, "A")

    def killed_while_staging() -> None:
        files = OutputSet(out)
        files.write_text("results.json", "B half")
        os.kill(os.getpid(), signal.SIGKILL)

    assert _in_child(killed_while_staging) == -signal.SIGKILL
    assert len(list(tmp_path.glob(".case.staging-*"))) == 1
    running = OutputSet(out)  # a live build beside: its staging folder stays
    prepare_output_dir(out)
    assert list(tmp_path.glob(".case.staging-*")) == [running._stage]
    running.discard()
    assert _tags(out) == {"A"} and verify_set(out) == [] and _leftovers(out) == []


def test_kill_9_between_the_two_renames_is_recovered(tmp_path: Path) -> None:
    out = tmp_path / "case"
    _set(out, "A")

    def killed_mid_swap() -> None:
        real_rename = os.rename

        def rename(src, dst):
            if ".staging-" in str(src):  # the old folder is aside, the new one not in
                os.kill(os.getpid(), signal.SIGKILL)
            real_rename(src, dst)

        os.rename = rename
        _set(out, "B")

    assert _in_child(killed_mid_swap) == -signal.SIGKILL
    assert not out.exists()  # the half-done swap a reader would find: no set at all
    assert len(list(tmp_path.glob(".case.previous-*"))) == 1
    prepare_output_dir(out)  # what the next build does first
    assert _tags(out) == {"A"} and verify_set(out) == []  # the old set, whole
    assert _leftovers(out) == []
    _set(out, "C")
    assert _tags(out) == {"C"} and verify_set(out) == []


def test_two_builds_committing_at_once_never_mix(tmp_path: Path) -> None:
    out = tmp_path / "case"
    names = ("results.json", "report.pdf", "scenario_1.csv", "plots/a.svg")

    def commits(tag: str):
        return lambda: [_set(out, f"{tag}{i}", names) for i in range(15)]  # 15 builds each

    running = {_fork(commits(tag)) for tag in "AB"}
    codes = []
    while running:
        # a reader: read the manifest, then the files; when they match, one build's set
        try:
            doc = json.loads((out / "manifest.json").read_bytes())
            data = {f["path"]: (out / f["path"]).read_bytes() for f in doc["files"]}
            if all(
                hashlib.sha256(data[f["path"]]).hexdigest() == f["sha256"] for f in doc["files"]
            ):
                assert len({d.split()[0] for d in data.values()}) == 1, data
        except (OSError, ValueError):
            pass  # between the two renames, or replaced while read
        for pid in list(running):
            code = _status(pid, os.WNOHANG)
            if code is not None:
                running.discard(pid)
                codes.append(code)
    assert codes == [0, 0]
    assert verify_set(out) == [] and len(_tags(out)) == 1
    listed = [f["path"] for f in json.loads((out / "manifest.json").read_text())["files"]]
    assert listed == sorted(names)
    assert _leftovers(out) == []


def test_a_lock_held_by_another_build_is_exit_4_after_the_wait(tmp_path: Path) -> None:
    out = tmp_path / "case"
    _set(out, "A")
    files = OutputSet(out)
    files.write_text("report.pdf", "B")
    # another build committing (flock is per open file, so this process can play it)
    with (
        folder_lock(out),
        pytest.raises(OutputError, match="locked by another build") as err,
        folder_lock(out, timeout=0),
    ):
        pass
    assert err.value.exit_code == 4
    files.commit()
    assert _tags(out) == {"B"} and _leftovers(out) == []
