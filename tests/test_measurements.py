"""The Measurements and Calibration sheets (issue 16): rows, trace files and their guards,
and the build's comparison of the model with the runs."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from bopreport import pipeline
from bopreport.constants import PSI
from bopreport.errors import InputError
from bopreport.report.context import build_context
from bopreport.report.plots import build_figures, to_svg
from bopreport.report.render import render_html
from bopreport.results_json import results_json
from bopreport.workbook import traces
from bopreport.workbook.validate import load_workbook
from tests import synthetic_fat as sf
from tests.conftest import THESIS

RUN = {"reference": "R1", "regulator_pressure [psi]": "1500", "closing_time [s]": "5.0",
       "seal_time [s]": "5.2", "trace_file": ""}  # fmt: skip
FIT = [("Components.loss_factor", 0.5, 3, 1, "-")]


def _workbook(folder: Path, runs: list[dict], calibration=(), name: str = "fat.xlsx") -> Path:
    return sf.base_workbook(folder, name, fn=lambda wb: sf.add_sheets(wb, runs, list(calibration)))


def _errors(path: Path) -> list[str]:
    return [str(i) for i in load_workbook(path).errors]


def _trace(folder: Path, text: str, name: str = "t.csv") -> dict:
    (folder / name).write_text(text)
    return {**RUN, "trace_file": name}


def test_the_shipped_examples_runs_are_read_in_si():
    test = load_workbook(THESIS).parameters.acceptance
    assert [r.reference for r in test.runs] == ["SYNTHETIC-1", "SYNTHETIC-2", "SYNTHETIC-3"]
    # 1200 psi as entered in input_sheets/thesis_case.py, converted with constants.PSI
    assert test.runs[0].regulator_pressure == pytest.approx(1200 * PSI, rel=1e-12)
    assert test.runs[0].seal_time is None  # blank: not measured
    assert "SYNTHETIC" in test.runs[0].note
    assert [p.parameter for p in test.calibration.parameters] == ["Components.loss_factor"]


def test_a_seal_before_full_stroke_is_an_error_at_its_cell(tmp_path):
    path = _workbook(tmp_path, [{**RUN, "seal_time [s]": "4.0"}])
    assert any(e.startswith("Measurements!E2:") and "seal comes after" in e for e in _errors(path))


def test_the_synthetic_trace_is_read_past_its_line_of_origin():
    trace = traces.read_trace("trace_1500psi.csv", sf.DATA / "runs.csv")
    assert len(trace.time) == sf.TRACE_SAMPLES  # 0 .. 6 s every 0.1 s (tests/synthetic_fat.py)
    assert trace.time[1] == pytest.approx(0.1)
    pressure = trace.channel("close_pressure")
    assert pressure is not None and max(pressure) > 1000 * PSI  # psi read, Pa kept


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("time [s],close_pressure [psi]\n0,=1+2\n", "row 2: '=1+2' is a formula"),
        ("time [s],close_pressure [psi]\n0,10\n0,20\n", "row 3: time 0 s does not increase"),
        ("time [s],close_pressure\n0,10\n1,20\n", "row 1: header 'close_pressure' needs [unit]"),
        ("time [s],close_pressure [psi]\n0,10\n1,ten\n", "row 3: close_pressure 'ten' is not"),
        ("time [s],close_pressure [psi]\n0,10\n1,1e9\n", "row 3: close_pressure 1e9 psi is"),
        ("# logger X\ntime [s],flow [gpm]\n0,1\n1,2\n", "row 2: no channel"),
        ("close_pressure [psi],time [s]\n0,1\n", "the first column must be 'time [s]'"),
        # a logger's gap or overflow: a sample, not a crash (float() reads both)
        ("time [s],close_pressure [psi]\n0,10\n1,nan\n", "row 3: close_pressure 'nan' is not a"),
        ("time [s],close_pressure [psi]\n0,10\n1,-inf\n", "row 3: close_pressure '-inf' is not"),
        # one quoted field over the csv module's 131,072-character field limit
        ('time [s],close_pressure [psi]\n0,"' + "1" * 140_000 + '"\n', "row 2: not a CSV row"),
    ],
)
def test_a_bad_trace_is_an_error_naming_file_and_row(tmp_path, text, says):
    path = _workbook(tmp_path, [_trace(tmp_path, text)])
    found = [e for e in _errors(path) if e.startswith("Measurements!F2:")]
    assert any("trace file 't.csv'" in e and says in e for e in found), found


def test_a_trace_outside_the_workbook_folder_or_missing_is_refused(tmp_path):
    (tmp_path / "sub").mkdir()
    outside = tmp_path / "out.csv"
    outside.write_text("time [s],position [in]\n0,0\n1,1\n")
    path = _workbook(tmp_path / "sub", [{**RUN, "trace_file": "../out.csv"}, {
        **RUN, "reference": "R2", "trace_file": "absent.csv"}])  # fmt: skip
    errors = _errors(path)
    assert any("must lie in the workbook's folder" in e for e in errors)
    assert any("'absent.csv' does not exist" in e for e in errors)


def test_a_trace_over_the_size_limit_is_refused_unread(tmp_path, monkeypatch):
    monkeypatch.setattr(traces, "MAX_TRACE_BYTES", 100)
    path = _workbook(tmp_path, [_trace(tmp_path, "time [s],position [in]\n" + "0,0\n" * 60)])
    assert any("bytes; at most 100 are read" in e for e in _errors(path))


def test_a_trace_of_blank_lines_is_refused_at_the_row_limit_without_holding_it(tmp_path):
    """4.9 MB of blank lines (under the byte limit): refused for its rows. Held as a list of
    rows it took about 470 MB; read row by row the reader stops at the limit. The bound:
    100,001 empty rows as lists are about 6 MB, so 60 MB is well above the streamed cost
    and far below the old one."""
    import tracemalloc

    trace = tmp_path / "blank.csv"
    trace.write_text("time [s],position [in]\n" + "\n" * 4_900_000)
    tracemalloc.start()
    try:
        with pytest.raises(traces.Bad, match="more than 100,000 rows"):
            traces.read_trace("blank.csv", tmp_path / "w.xlsx")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 60e6, peak


@pytest.mark.parametrize(
    ("row", "says"),
    [
        (("Friction.seal_colour", 1, 2, 1.5, ""), "is not a number bopreport can vary"),
        (("Supply.regulator_pressure", 1000, 2000, 1500, "psi"), "set by each Measurements run"),
        (("Components.loss_factor", 0.5, 3, 4, "-"), "initial value 4 lies outside low .. high"),
        (("Components.loss_factor", 3, 0.5, 1, "-"), "low must be below high"),
    ],
)
def test_invalid_calibration_rows_name_their_cells(tmp_path, row, says):
    path = _workbook(tmp_path, [RUN], [row])
    assert any(e.startswith("Calibration!") and says in e for e in _errors(path)), _errors(path)


def test_a_calibrated_friction_keeps_below_an_entered_static_friction(tmp_path):
    # the thesis enters static_force 7.5 kN: the Uncertainty sheet's order rule applies
    def edit(wb):
        sf.add_sheets(wb, [RUN], [("Friction.coulomb_force", 1, 20, 5, "kN")])

    path = sf.make_edited(tmp_path, fn=edit)
    assert any("must not exceed Friction.static_force" in e for e in _errors(path))


def test_calibration_rows_without_runs_are_an_error(tmp_path):
    path = _workbook(tmp_path, [], FIT)
    assert any("no run to fit" in e for e in _errors(path))


def test_the_build_compares_each_run_and_fills_the_test_record(tmp_path):
    shutil.copy(sf.DATA / "trace_1500psi.csv", tmp_path)
    runs = [r for r in sf.read_runs() if r["role"] == "fit"]
    path = sf.base_workbook(
        tmp_path, fn=lambda wb: (sf.add_sheets(wb, runs, FIT), wb.remove(wb["Uncertainty"]))
    )
    build = pipeline.build(path)
    m = build.measurements
    at_set_point = next(r for r in m.runs if r.regulator_pressure == pytest.approx(1500 * PSI))
    # invariant: the run at the workbook's own set point is scenario 1 itself
    assert at_set_point.predicted_closing_time == pytest.approx(
        build.scenarios["scenario_1"].closing_time, rel=1e-9
    )
    assert at_set_point.overlays and at_set_point.overlays[0].channel == "close_pressure"
    doc = results_json(build)["measurements"]
    assert doc["calibrated"] == []  # listed on the Calibration sheet, but not fitted yet
    run = doc["runs"][0]
    assert run["residual_s"] == pytest.approx(
        run["predicted_closing_time_s"] - run["measured_closing_time_s"]
    )
    context = build_context(build)
    assert context.measurements.traces_key is not None
    assert "SYN-1000" in context.measurements.record.reference
    figures = {k: to_svg(f) for k, f in build_figures(build).items()}
    html = render_html(context, figures)
    assert "Model against the acceptance test" in html
    assert "has not been calibrated" in html
    assert "from the Measurements sheet" in html  # the FAT/SAT record is filled


def test_an_invalid_measurements_sheet_is_exit_2_through_the_cli(tmp_path, run_cli):
    path = _workbook(tmp_path, [{**RUN, "trace_file": "absent.csv"}], FIT)
    out = run_cli("calibrate", path, "-o", tmp_path / "out")
    assert out.returncode == 2, out.stderr
    assert "Measurements!F2" in out.stderr and "absent.csv" in out.stderr
    assert not (tmp_path / "out" / "fat").exists()


def test_calibrate_without_a_calibration_sheet_is_exit_2(tmp_path, run_cli):
    out = run_cli("calibrate", _workbook(tmp_path, [RUN]), "-o", tmp_path / "out")
    assert out.returncode == 2 and "nothing to calibrate" in out.stderr
    with pytest.raises(InputError):
        pipeline.calibrate(_workbook(tmp_path, [RUN], name="b.xlsx"))


def test_an_invalid_fit_setting_is_an_issue_at_its_cell_not_a_crash(tmp_path):
    # found by the single-cell hypothesis test: a Study fit key in error is missing from
    # the sheet's values, and the Calibration check read it regardless (KeyError)
    def edit(wb):
        sf.add_sheets(wb, [RUN], FIT)
        sf.set_study(wb, {"fit_trace_points": (False, None)})

    path = sf.make_edited(tmp_path, fn=edit)
    assert any(e.startswith("Study!") and "fit_trace_points" in e for e in _errors(path))
