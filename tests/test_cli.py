"""The command line through its real entry point (the installed console script)."""

from __future__ import annotations

import json

import openpyxl


def test_version(run_script):
    out = run_script("--version")
    assert out.returncode == 0 and "bopreport" in out.stdout


def test_template_writes_a_workbook(run_script, tmp_path):
    path = tmp_path / "blank.xlsx"
    out = run_script("template", path)
    assert out.returncode == 0, out.stderr
    assert openpyxl.load_workbook(path).sheetnames[:2] == ["About", "Project"]
    # refuses to overwrite without --force, exit 2
    again = run_script("template", path)
    assert again.returncode == 2 and "exists; use --force" in again.stderr
    assert "Traceback" not in again.stderr


def test_validate_thesis_case(run_script, thesis_xlsx):
    out = run_script("validate", thesis_xlsx)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "valid (0 errors" in out.stdout


def test_validate_broken_copy_lists_every_problem(run_script, edited):
    path = edited(
        {"Cylinder": {"rod_diameter": (0.35, "m")}, "Supply": {"regulator_pressure": (1500, "kg")}}
    )
    out = run_script("validate", path)
    assert out.returncode == 2
    assert (
        "Cylinder!B3: rod_diameter 0.35 m must be smaller than piston_diameter 0.3 m" in out.stdout
    )
    assert "Supply!C3: unit 'kg' is not a pressure" in out.stdout
    assert "invalid (2 errors" in out.stdout
    assert "Traceback" not in out.stdout + out.stderr


def test_validate_json(run_script, edited):
    path = edited({"Cylinder": {"rod_diameter": (0.35, "m")}})
    out = run_script("validate", "--json", path)
    assert out.returncode == 2
    data = json.loads(out.stdout)
    assert data["valid"] is False
    issue = [i for i in data["issues"] if i["severity"] == "error"][0]
    assert (issue["sheet"], issue["cell"], issue["key"]) == ("Cylinder", "B3", "rod_diameter")


def test_validate_not_a_workbook(run_script, tmp_path):
    path = tmp_path / "fake.xlsx"
    path.write_text("hello")
    out = run_script("validate", path)
    assert out.returncode == 2
    assert "fake.xlsx: is not an Excel workbook" in out.stdout
    assert "Traceback" not in out.stdout + out.stderr


def test_strict_turns_warnings_into_failure(run_script, edited):
    path = edited({"Project": {"bore_size": (30, "in")}})
    assert run_script("validate", path).returncode == 0
    assert run_script("validate", "--strict", path).returncode == 2


def test_schema_markdown(run_script):
    out = run_script("schema", "--markdown")
    assert out.returncode == 0 and "| `regulator_pressure` |" in out.stdout


def test_a_long_warning_is_shortened_at_a_clause_not_inside_a_number():
    """A warning over the terminal's width ends at its last whole clause and says where
    the rest is; before, '... at a reference set point of 1...' cut a pressure in two."""
    from bopreport.cli.console import MORE, WARNING_WIDTH, shorten_warning

    head = "seal-off assumed at 1349 psi; " * 6
    long = head + "at a reference set point of 1500 psi above the vent; enter Supply.mopflps"
    short = shorten_warning(long)
    assert len(short) <= WARNING_WIDTH and short.endswith(MORE)
    assert short[: -len(MORE)].endswith("1349 psi")  # a whole clause, its number whole
    assert shorten_warning("fits") == "fits"
