"""Interrupts and nothing lost; output paths; workbook text in the report.

One real build (``hostile``) of a thesis copy whose file name and text cells are hostile:
its PDF shows every string as text (escaped HTML, no fetch of /etc/passwd) and its
folder name stays inside the output folder. Its output folder is then copied, and
three more builds of a changed workbook of the same name are stopped in it: Ctrl-C
early, Ctrl-C while the outputs are being staged, SIGTERM while staged. Each must exit
non-zero with a message and no traceback, leave the earlier report.pdf and results.json
byte-identical and no staging folder behind (docs/robustness.md, "Nothing lost").
"""

from __future__ import annotations

import hashlib
import re
import shutil
import signal
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from types import SimpleNamespace

import pytest
from click.testing import CliRunner
from pypdf import PdfReader

from bopreport import cli
from bopreport.outputs import OutputPathError, OutputSet, safe_output_dir, sanitise_stem
from tests.conftest import NO_STUDY, cli_command, find_row, make_edited

# A file name with backslashes, a space, a shell separator and dots; its stem becomes
# the folder name "a_b_rm_x" inside the output folder.
HOSTILE_NAME = "..\\..\\a b;rm x.xlsx"
HOSTILE_DIR = "a_b_rm_x"
TEXT = {
    ("Project", "project_name"): "<script>alert(1)</script>",
    ("Project", "bop_id"): "</td></tr></table><h1>X",
    ("Project", "function"): "url(file:///etc/passwd)",
    ("Project", "prepared_by"): "]]></rdf:li></rdf:Seq><x>&amp; Ann",
    ("Project", "revision"): "<iframe src=https://example.invalid/>",
}
NOTE = "<style>body{background:url(file:///etc/passwd)}</style>"  # Fluid density source
COMPONENT = "<img src=file:///etc/passwd>"  # name of the close-line shuttle valve
SEGMENT = '<link rel=stylesheet href="file:///etc/passwd">'  # name of the hose run
EVERYTHING = (*TEXT.values(), NOTE, COMPONENT, SEGMENT)
PASSWD = b"root:x:0:0"
OUTPUTS = ("report.pdf", "results.json")


def _hostile_cells(wb) -> None:
    for (sheet, key), text in TEXT.items():
        wb[sheet].cell(find_row(wb[sheet], key), 2).value = text
    wb["Fluid"].cell(find_row(wb["Fluid"], "density"), 5).value = NOTE  # Source: printed
    for r in range(2, wb["Components"].max_row + 1):
        ws = wb["Components"]
        if ws.cell(r, 1).value == "close" and ws.cell(r, 2).value == "Shuttle valve":
            ws.cell(r, 2).value = COMPONENT
    ws = wb["Piping"]
    for r in range(2, ws.max_row + 1):
        if str(ws.cell(r, 2).value).startswith("Hydraulic hose"):
            ws.cell(r, 2).value = SEGMENT


def _build(args: list, **kwargs) -> subprocess.Popen:
    return subprocess.Popen(
        [*cli_command(), "build", *map(str, args), "--quiet"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kwargs,
    )


def _digest(folder: Path) -> dict[str, str]:
    return {n: hashlib.sha256((folder / n).read_bytes()).hexdigest() for n in OUTPUTS}


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    src = tmp_path_factory.mktemp("src")
    root = tmp_path_factory.mktemp("root")  # everything the build may touch is in here
    out = root / "out"
    params = {"DrillPipe": {"present": "no"}}  # one closing scenario: a shorter build
    # and no uncertainty study (speed: these builds are about text, paths and signals)
    path = make_edited(src, params, drop=NO_STUDY, fn=_hostile_cells, name=HOSTILE_NAME)
    proc = _build([path, "-o", out], cwd=root)
    stdout, stderr = proc.communicate(timeout=300)
    return SimpleNamespace(
        src=src, root=root, out=out, path=path, rc=proc.returncode, stdout=stdout, stderr=stderr
    )


def _pdf_text(pdf: Path) -> str:
    reader = PdfReader(pdf)
    return re.sub(r"\s+", "", "".join(page.extract_text() or "" for page in reader.pages))


# --------------------------------------------------------------------------- rendering


def test_hostile_build_writes_inside_the_output_folder(hostile):
    assert hostile.rc == 0, hostile.stdout + hostile.stderr
    assert "Traceback" not in hostile.stderr
    folder = hostile.out / HOSTILE_DIR
    assert (folder / "report.pdf").is_file() and (folder / "results.json").is_file()
    # nothing anywhere else: only out/a_b_rm_x/... under the build's working folder
    outside = [p for p in hostile.root.rglob("*") if folder not in (p, *p.parents)]
    assert outside == [hostile.out], outside
    assert [p.name for p in folder.iterdir() if p.name.startswith(".")] == []


def test_workbook_text_is_text_in_the_pdf(hostile):
    pdf = hostile.out / HOSTILE_DIR / "report.pdf"
    text = _pdf_text(pdf)
    for needle in EVERYTHING:
        assert re.sub(r"\s+", "", needle) in text, needle
    # the markup was shown, not obeyed: no heading 'X' of its own, nothing fetched
    data = pdf.read_bytes()
    assert PASSWD not in data
    assert PASSWD.decode() not in text
    reader = PdfReader(pdf)
    assert reader.metadata.title is not None and TEXT[("Project", "project_name")] in str(
        reader.metadata.title
    )
    xmp = reader.xmp_metadata  # parses: the text did not break the XMP packet
    assert xmp is not None
    raw = xmp.stream.get_data().decode("utf-8")
    assert "<script>" not in raw and "]]></rdf:li></rdf:Seq><x>" not in raw


def test_results_json_keeps_the_text_verbatim(hostile):
    import json

    doc = json.loads((hostile.out / HOSTILE_DIR / "results.json").read_text())
    assert doc["project"]["project_name"] == TEXT[("Project", "project_name")]
    assert doc["input"]["file"] == HOSTILE_NAME


# --------------------------------------------------------------------------- interrupts


def _stop_when_staging(proc: subprocess.Popen, folder: Path, sig: int, timeout: float = 120):
    """Send ``sig`` as soon as the build's staging folder appears (while it renders)."""
    t0 = time.monotonic()
    while proc.poll() is None and time.monotonic() - t0 < timeout:
        if any(folder.parent.glob(f".{folder.name}.staging-*")):
            proc.send_signal(sig)
            break
        time.sleep(0.005)
    else:
        proc.kill()
        pytest.fail(f"no staging folder within {timeout} s (exit {proc.returncode})")
    return proc.communicate(timeout=60)


def _stop_after(proc: subprocess.Popen, delay: float, sig: int):
    time.sleep(delay)
    proc.send_signal(sig)
    return proc.communicate(timeout=60)


@pytest.fixture(scope="module")
def interrupted(hostile, tmp_path_factory):
    """Three interrupted builds of a changed workbook of the same name, in copies of the
    hostile build's output folder (run side by side)."""
    assert hostile.rc == 0, hostile.stderr
    src2 = tmp_path_factory.mktemp("src2")
    changed = make_edited(
        src2,
        {"DrillPipe": {"present": "no"}, "Supply": {"regulator_pressure": (1400, "psi")}},
        drop=NO_STUDY,
        fn=_hostile_cells,
        name=HOSTILE_NAME,
    )
    cases = {
        "sigint_early": (signal.SIGINT, 1.5),
        "sigint_staging": (signal.SIGINT, None),
        "sigterm_staging": (signal.SIGTERM, None),
    }
    runs = {}
    for name in cases:
        out = tmp_path_factory.mktemp(name)
        shutil.copytree(hostile.out / HOSTILE_DIR, out / HOSTILE_DIR)
        runs[name] = SimpleNamespace(out=out, before=_digest(out / HOSTILE_DIR))

    def run(name):
        sig, delay = cases[name]
        folder = runs[name].out / HOSTILE_DIR
        t0 = time.monotonic()
        proc = _build([changed, "-o", runs[name].out])
        if delay is None:
            stdout, stderr = _stop_when_staging(proc, folder, sig)
        else:
            stdout, stderr = _stop_after(proc, delay, sig)
        return proc.returncode, stdout, stderr, time.monotonic() - t0

    with ThreadPoolExecutor(max_workers=3) as pool:
        for name, (rc, stdout, stderr, took) in zip(cases, pool.map(run, cases), strict=True):
            runs[name].rc, runs[name].stdout, runs[name].stderr = rc, stdout, stderr
            runs[name].took = took
    return runs


@pytest.mark.parametrize(
    ("name", "code", "word"),
    [
        ("sigint_early", 130, "interrupted"),
        ("sigint_staging", 130, "interrupted"),
        ("sigterm_staging", 143, "terminated"),
    ],
)
def test_interrupted_build_loses_nothing(interrupted, name, code, word):
    run = interrupted[name]
    assert run.rc == code, (run.rc, run.stdout, run.stderr)
    assert f"{word}: nothing was written" in run.stderr
    assert "Traceback" not in run.stderr
    folder = run.out / HOSTILE_DIR
    assert _digest(folder) == run.before, "an earlier output changed"
    leftovers = [p.name for p in folder.iterdir() if p.name.startswith(".")]
    leftovers += [p.name for p in folder.parent.glob(f".{folder.name}.*")]
    assert leftovers == [], f"staging left behind: {leftovers}"


def test_ctrl_c_stops_a_build_of_several_workbooks(monkeypatch, tmp_path):
    """Ctrl-C during the first of two workbooks stops the command (exit 130); the
    second is not built, and the user is told."""
    calls = []

    def fake_build_one(file, output, fail, quiet, *_):
        calls.append(file.name)
        raise KeyboardInterrupt

    monkeypatch.setattr(cli.building, "_build_one", fake_build_one)
    result = CliRunner().invoke(cli.main, ["build", "a.xlsx", "b.xlsx", "-o", str(tmp_path)])
    assert result.exit_code == 130
    assert calls == ["a.xlsx"]
    assert "interrupted: nothing was written" in result.output
    assert "a.xlsx and 1 more not built" in result.output


# --------------------------------------------------------------------------- output paths


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("..%2F..%2Fetc", "2F._2Fetc"),
        ("../../etc", "etc"),
        ("..\\..\\x", "x"),
        ("a b;rm", "a_b_rm"),
        ("a b;rm -rf ~", "a_b_rm_-rf"),
        ("/etc/passwd", "etc_passwd"),
        ("x/../../y", "x_._._y"),
        ("..", "workbook"),
        ("", "workbook"),
        ("\x00\u202e", "workbook"),
        ("CON", "_CON"),
        ("nul.tar", "_nul.tar"),
        ("a" * 300, "a" * 100),
    ],
)
def test_safe_output_dir_stays_inside(tmp_path, name, expected):
    target = safe_output_dir(tmp_path, name)
    assert target.parent == tmp_path.resolve()
    assert target.name == expected == sanitise_stem(name)
    assert target.resolve().parent == tmp_path.resolve()


def test_safe_output_dir_refuses_a_symlink_out(tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    base = tmp_path / "out"
    base.mkdir()
    (base / "case").symlink_to(elsewhere, target_is_directory=True)
    with pytest.raises(OutputPathError, match="would leave"):
        safe_output_dir(base, "case")


def test_output_set_refuses_names_that_leave_it(tmp_path):
    with OutputSet(tmp_path / "o") as out:
        for bad in ("../x.pdf", "/etc/x", "a\\b", "plots/../../x", "..", ".hidden/x"):
            with pytest.raises(OutputPathError):
                out.path(bad)
        out.write_bytes("ok.txt", b"1")
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["manifest.json", "ok.txt"]


@pytest.mark.parametrize(
    ("file", "folder"),
    [("..\\..\\x.xlsx", "x"), ("a b;rm.xlsx", "a_b_rm"), ("..%2F..%2Fetc.xlsx", "2F._2Fetc")],
)
def test_cli_output_folder_is_the_sanitised_stem_under_o(monkeypatch, tmp_path, file, folder):
    """build FILE -o DIR writes to DIR/<sanitised stem>: the CLI wiring, without a build."""
    seen = []
    stub = SimpleNamespace(verdict="PASS", scenarios={}, skipped={}, checks=(), uncertainty=None)
    monkeypatch.setattr("bopreport.pipeline.build", lambda path, progress=None, **_: stub)
    monkeypatch.setattr(
        "bopreport.pipeline.write_outputs",
        lambda result, out_dir, progress=None: seen.append(out_dir),
    )
    out = tmp_path / "o"
    result = CliRunner().invoke(cli.main, ["build", str(tmp_path / file), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert seen == [out.resolve() / folder]


def test_ctrl_c_outside_a_workbook_still_exits_130(monkeypatch, tmp_path):
    """Ctrl-C between workbooks (outside the per-file handler) is not click's 'Aborted!'
    with exit 1, which docs/contract.md reserves for a failed compliance check."""

    def interrupted_setup():
        raise KeyboardInterrupt

    monkeypatch.setattr(cli.building, "_sigterm_as_interrupt", interrupted_setup)
    result = CliRunner().invoke(cli.main, ["build", "a.xlsx", "-o", str(tmp_path)])
    assert result.exit_code == 130, result.output
    assert "interrupted" in result.output and "Aborted!" not in result.output
