"""End to end through the command line: bopreport build.

Three builds run once per module, two at a time: the shipped thesis workbook, a copy
without drill pipe whose project name is hostile HTML (a passing case), and a copy
whose regulator is below the break-away requirement (a failing case). Expected values
come from the contract (the PDF carries the verdict and times of results.json) and from
invariants (a pipe the ram cannot shear gives a stall and no time; a regulator below
the break-away requirement cannot close the ram).
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import pytest
from pypdf import PdfReader

from bopreport.report.format import fmt_time
from tests.cli_inprocess import invoke
from tests.conftest import NO_STUDY, THESIS, make_edited

SECTIONS = ("Summary", "Pressure margins", "Inputs", "Method")
HOSTILE = '<img src="file:///etc/passwd">'


@pytest.fixture(scope="module")
def builds(tmp_path_factory):
    src = tmp_path_factory.mktemp("src")
    out = tmp_path_factory.mktemp("out")
    hostile = make_edited(
        src,
        {"Project": {"project_name": HOSTILE}, "DrillPipe": {"present": "no"}},
        drop=NO_STUDY,  # the thesis build below runs the study; these two need none
        name="hostile.xlsx",
    )
    # 800 kN of seal friction is more than the 1500 psi regulator gives on the thesis
    # piston (10.34 MPa x 0.0707 m^2 = 731 kN): it cannot close. (A 5 psi regulator, used
    # before, is now refused as a unit slip: did you mean 5 MPa?)
    weak = make_edited(
        src,
        {
            "Friction": {"coulomb_force": (800, "kN"), "static_force": (800, "kN")},
            "DrillPipe": {"present": "no"},
        },
        drop=NO_STUDY,
        name="weak.xlsx",
    )
    thesis_hash = hashlib.sha256(THESIS.read_bytes()).hexdigest()
    jobs = {
        "thesis": [str(THESIS), "-o", str(out)],
        "hostile": [str(hostile), "-o", str(out), "--quiet", "--fail-on-noncompliance"],
        "weak": [str(weak), "-o", str(out), "--quiet", "--fail-on-noncompliance"],
    }

    # in this process (tests/cli_inprocess.py): what is tested is the build's outputs and
    # exit codes, not the interpreter's start-up
    procs = {name: invoke(["build", *args]) for name, args in jobs.items()}
    return {"procs": procs, "out": out, "src": src, "thesis_hash": thesis_hash}


def _text(pdf: Path) -> str:
    reader = PdfReader(pdf)
    return re.sub(r"\s+", " ", "\n".join(page.extract_text() or "" for page in reader.pages))


def test_build_writes_every_output(builds):
    proc = builds["procs"]["thesis"]
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    folder = builds["out"] / "thesis_case"
    names = {p.name for p in folder.iterdir()}
    assert {
        "report.pdf",
        "results.json",
        "scenario_1.csv",
        "scenario_2.csv",
        "opening.csv",
        "plots",
    } <= names
    assert not [n for n in names if n.startswith(".")], "staging files left behind"
    assert any((folder / "plots").glob("scenario_1_*.svg"))
    header = (folder / "scenario_1.csv").read_text().splitlines()[0]
    assert header.startswith("t [s],x [m],v [m/s]")


def test_build_never_modifies_the_input(builds):
    assert hashlib.sha256(THESIS.read_bytes()).hexdigest() == builds["thesis_hash"]


def test_results_json_follows_the_contract(builds):
    doc = json.loads((builds["out"] / "thesis_case" / "results.json").read_text())
    assert doc["tool"]["name"] == "bopreport"
    assert doc["input"] == {"file": "thesis_case.xlsx", "sha256": builds["thesis_hash"]}
    by_id = {s["id"]: s for s in doc["scenarios"]}
    s1 = by_id["scenario_1"]
    assert s1["closed"] is True and s1["closing_time_s"] > 0
    assert s1["seal_time_s"] >= s1["closing_time_s"]
    # Thesis pipe, corrected (docs/model.md section 8: 786,800 lbf tensile yield): the 0.3 m piston
    # at 1500 psi gives 731 kN, far below the ~2 MN shear force: a stall, never a time.
    s2 = by_id["scenario_2"]
    assert s2["closed"] is False and s2["closing_time_s"] is None and s2["stalled"] is True
    assert "cannot shear" in s2["message"]
    for check in doc["checks"]:
        for key in (
            "standard",
            "edition",
            "clause",
            "scenario",
            "quantity",
            "limit",
            "value",
            "unit",
            "margin",
            "pass",
        ):
            assert key in check
    assert any(c["scenario"] == "scenario_2" and c["pass"] is False for c in doc["checks"])
    assert doc["verdict"] == "FAIL"  # a failed check fails the verdict
    margin = {m["scenario"]: m for m in doc["pressure_margins"]}
    assert margin["scenario_1"]["minimum_regulator_pressure_pa"] is not None
    assert margin["scenario_2"]["minimum_regulator_pressure_pa"] is None


def test_pdf_carries_the_verdict_checks_and_times(builds):
    folder = builds["out"] / "thesis_case"
    doc = json.loads((folder / "results.json").read_text())
    flat = _text(folder / "report.pdf")
    for section in SECTIONS:
        assert section in flat
    assert f"OVERALL VERDICT: {doc['verdict']}" in flat
    for check in doc["checks"]:
        assert check["standard"] in flat
    s1 = next(s for s in doc["scenarios"] if s["id"] == "scenario_1")
    # the report prints times to 3 significant figures, trailing zeros kept (4.80 s)
    assert fmt_time(s1["closing_time_s"]) in flat
    assert fmt_time(s1["seal_time_s"]) in flat
    assert "cannot shear" in flat


def test_pdf_embeds_its_evidence_and_is_pdfa(builds):
    folder = builds["out"] / "thesis_case"
    reader = PdfReader(folder / "report.pdf")
    attachments = reader.attachments
    assert attachments["thesis_case.xlsx"][0] == THESIS.read_bytes()
    assert attachments["results.json"][0] == (folder / "results.json").read_bytes()
    raw = reader.xmp_metadata.stream.get_data().decode("utf-8", "replace")
    assert re.search(r"pdfaid:part\W*3", raw)


def test_hostile_project_name_is_text_and_passing_case_exits_0(builds):
    proc = builds["procs"]["hostile"]
    assert proc.returncode == 0, proc.stdout + proc.stderr  # PASS with the flag: exit 0
    pdf = builds["out"] / "hostile" / "report.pdf"
    text = _text(pdf)
    assert HOSTILE in text.replace("< img", "<img")
    assert "root:x:0:0" not in text
    assert b"root:x:0:0" not in pdf.read_bytes()
    doc = json.loads((builds["out"] / "hostile" / "results.json").read_text())
    assert doc["verdict"] == "PASS"
    s2 = next(s for s in doc["scenarios"] if s["id"] == "scenario_2")
    assert "not run" in s2["message"]


def test_low_regulator_pressure_fails_and_exits_1(builds):
    proc = builds["procs"]["weak"]
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "FAIL" in proc.stdout
    folder = builds["out"] / "weak"
    doc = json.loads((folder / "results.json").read_text())
    assert doc["verdict"] == "FAIL"
    s1 = next(s for s in doc["scenarios"] if s["id"] == "scenario_1")
    assert s1["closed"] is False and s1["closing_time_s"] is None
    assert "OVERALL VERDICT: FAIL" in _text(folder / "report.pdf")


def test_invalid_workbook_exits_2_and_keeps_the_previous_report(builds, run_cli):
    # same stem as the hostile build, so its output folder already holds a report
    pdf = builds["out"] / "hostile" / "report.pdf"
    before = pdf.read_bytes()
    bad = make_edited(
        builds["src"] / "..", {"Cylinder": {"rod_diameter": (0.35, "m")}}, name="hostile.xlsx"
    )
    proc = run_cli("build", bad, "-o", builds["out"])
    assert proc.returncode == 2
    assert "Cylinder!B3: rod_diameter 0.35 m must be smaller than piston_diameter" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert pdf.read_bytes() == before


def test_simulate_json(run_cli):
    proc = run_cli("simulate", "--json", THESIS)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    ids = [s["id"] for s in doc["scenarios"]]
    assert ids[:2] == ["scenario_1", "scenario_2"]
    assert doc["scenarios"][0]["closing_time_s"] > 0
    assert doc["verdict"] == "FAIL"
