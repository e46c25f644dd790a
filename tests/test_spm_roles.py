"""The SPM valve's ramp on both function lines: the close line's port ramps in a close,
the open line's in an opening (simulation/lines.py ramps the pressurised line's
spm_valve loss). A line without one opens the instant the operation starts."""

from __future__ import annotations

import pytest

from bopreport.workbook.validate import load_workbook
from tests.conftest import ROOT, make_edited


def _role(line: str, role: str):
    def fn(wb) -> None:
        ws = wb["Components"]
        for r in range(2, ws.max_row + 1):
            if ws.cell(r, 1).value == line and ws.cell(r, 7).value == "spm_valve":
                ws.cell(r, 7).value = role
                return
        raise AssertionError(f"no spm_valve on the {line} line")

    return fn


def _spm_warnings(path) -> list[str]:
    return [i.message for i in load_workbook(path).issues if "role spm_valve" in i.message]


@pytest.mark.parametrize("stem", ["thesis_case", "surface_13_5_8_10k", "subsea_18_3_4_15k"])
def test_the_shipped_examples_ramp_both_lines(stem):
    assert _spm_warnings(ROOT / "input_sheets" / f"{stem}.xlsx") == []


@pytest.mark.parametrize(("line", "operation"), [("open", "opening"), ("close", "closing")])
def test_a_function_line_without_an_spm_valve_is_warned(tmp_path, line, operation):
    found = _spm_warnings(make_edited(tmp_path, fn=_role(line, "fitting")))
    assert len(found) == 1, found
    assert f"on the {line} line" in found[0] and f"the {operation} time is understated" in found[0]


def test_the_ramp_on_the_open_line_is_what_slows_the_opening(tmp_path):
    """Without the open line's ramp the opening's fluid flows from t = 0, before the valve
    has shifted: it must come out faster (the understatement the warning names), and the
    close, whose pressurised line is the close line, must not change at all."""
    from bopreport.simulation.solver import simulate
    from bopreport.workbook.validate import load_parameters

    ramped = load_parameters(ROOT / "input_sheets" / "thesis_case.xlsx").parameters
    unramped = load_parameters(make_edited(tmp_path, fn=_role("open", "fitting"))).parameters
    t_ramped = simulate(ramped, "opening").closing_time
    t_unramped = simulate(unramped, "opening").closing_time
    assert t_unramped < t_ramped
    close = [simulate(p, "scenario_1").closing_time for p in (ramped, unramped)]
    assert close[0] == close[1]
