"""The line model a build trusts: the line number 2T/t, and a coarse segmented check of
the lumped times where it is above the threshold (compliance/line_model.py,
docs/model.md "Which line model a build trusts")."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

from bopreport.compliance.line_model import (
    CHECK_SEGMENTS,
    LINE_NUMBER_THRESHOLD,
    TOLERANCE,
    LineCheck,
    cell_notes,
    line_checks,
    line_number,
    lumped_line_warnings,
    page_one_line,
    round_trip,
)
from bopreport.outcome import Check
from bopreport.simulation.solver import simulate, simulate_times
from bopreport.workbook.validate import load_parameters
from tests.conftest import ROOT, make_edited


def _params(path: Path):
    loaded = load_parameters(path)
    assert loaded.parameters is not None
    return loaded.parameters


def _check(value: float, limit: float = 30.0, scenario: str = "scenario_1") -> Check:
    return Check(
        "API Std 53",
        "5th ed.",
        "7.6.4",
        scenario,
        "response_time",
        limit,
        value,
        value,
        value <= limit,
    )


def test_round_trip_is_twice_the_longer_path_at_the_liquids_wave_speed() -> None:
    params = _params(ROOT / "input_sheets" / "thesis_case.xlsx")
    fl, circ = params.fluid, params.circuit
    c = math.sqrt(fl.bulk_modulus / fl.density)  # the shipped lines have no wall data

    def length(line) -> float:
        return sum(s.length for s in line.segments)

    # closing: supply + close line against open line + vent; opening: supply + open line
    close = 2.0 * max(
        length(circ.supply) + length(circ.close), length(circ.open) + length(circ.vent)
    )
    opening = 2.0 * max(
        length(circ.supply) + length(circ.open), length(circ.close) + length(circ.vent)
    )
    assert math.isclose(round_trip(params, "scenario_1"), close / c, rel_tol=1e-12)
    assert math.isclose(round_trip(params, "opening"), opening / c, rel_tol=1e-12)
    # 505 m + 83.5 m there and back at about 1,460 m/s: about 0.80 s
    assert 0.75 < round_trip(params, "scenario_1") < 0.85


def test_the_short_line_examples_are_below_the_threshold() -> None:
    # their converged segmented times moved by 0.25 % or less (docs/model.md): no check
    for name, times in (
        ("subsea_18_3_4_15k", {"scenario_1": 6.97, "opening": 6.0}),
        ("surface_13_5_8_10k", {"scenario_1": 4.11, "opening": 3.58}),
    ):
        params = _params(ROOT / "input_sheets" / f"{name}.xlsx")
        for sid, t in times.items():
            assert line_number(params, sid, t) < LINE_NUMBER_THRESHOLD, (name, sid)


def test_2000_m_lines_get_the_plain_warning(tmp_path: Path) -> None:
    # the thesis case with its two 500 m lines (Piping rows 2 and 13) made 2,000 m
    path = make_edited(tmp_path, cells={"Piping": {"C2": 2000.0, "C13": 2000.0}})
    params = _params(path)
    results = {sid: simulate(params, sid) for sid in ("scenario_1", "opening")}
    # 2 x ~2,085 m at ~1,460 m/s is ~2.9 s against a ~7 s close: far above the threshold
    for sid, r in results.items():
        assert line_number(params, sid, r.closing_time) > 10 * LINE_NUMBER_THRESHOLD
    lines = line_checks(params, results, simulate_times)
    assert {lc.scenario for lc in lines} == {"scenario_1", "opening"}
    assert all(lc.segments == CHECK_SEGMENTS for lc in lines)
    warnings = lumped_line_warnings(params, [], lines)
    close = [w for w in warnings if w.startswith("lines: scenario_1 close")]
    opening = [w for w in warnings if w.startswith("lines: opening time")]
    assert len(close) == 1 and len(opening) == 1, warnings
    for w in close + opening:
        assert "OPTIMISTIC" in w and "Solver.line_segments = 32" in w
    # page 1 marks the reported closing time beside it (no check fails: no verdict-box line)
    notes = cell_notes(params, lines)
    assert notes[("scenario_1", "closing_time")].startswith("OPTIMISTIC: 7.")
    assert ("opening", "closing_time") in notes
    assert page_one_line(params, [], lines) is None
    # the segmented times are later than the lumped beyond the tolerance (the waves must
    # cross 2 km and come back before the chamber sees the full supply)
    by = {lc.scenario: lc for lc in lines}
    for sid in ("scenario_1", "opening"):
        lc = by[sid]
        seg = lc.segmented["closing_time"]
        assert seg is not None and seg > lc.lumped["closing_time"] * (1.0 + TOLERANCE)


def test_a_check_the_segmented_time_fails_is_named() -> None:
    params = _params(ROOT / "input_sheets" / "thesis_case.xlsx")
    lc = LineCheck(
        "scenario_1",
        0.4,
        CHECK_SEGMENTS,
        {"closing_time": 28.0, "seal_time": 29.0},
        {"closing_time": 29.5, "seal_time": 31.0},
    )
    # seal 29.0 -> 31.0 s: 6.9 % later, and past the 30 s limit the lumped seal passes
    (close, seal) = lumped_line_warnings(params, [_check(29.0)], [lc])
    assert "close 28.00 s is OPTIMISTIC" in close and "FAILS" not in close
    assert "seal 29.00 s is OPTIMISTIC: segmented lines (N = 16) give 31.00 s" in seal
    assert "6.90 % later and FAILS API Std 53 7.6.4 (30 s)" in seal
    # page 1's short form names the same two times and the failed check
    line = page_one_line(params, [_check(29.0)], [lc])
    assert line is not None
    assert "scenario_1 close 28.00 s (segmented 29.50 s, +5.4 %)" in line
    assert (
        "scenario_1 seal 29.00 s (segmented 31.00 s, +6.9 %, FAILS API Std 53 7.6.4 (30 s))" in line
    )


def test_within_tolerance_below_threshold_and_segmented_builds_are_quiet() -> None:
    params = _params(ROOT / "input_sheets" / "thesis_case.xlsx")
    inside = LineCheck(
        "scenario_1",
        0.4,
        CHECK_SEGMENTS,
        {"closing_time": 10.0},
        {"closing_time": 10.0 * (1.0 + 0.99 * TOLERANCE)},
    )
    earlier = LineCheck(
        "scenario_1", 0.4, CHECK_SEGMENTS, {"closing_time": 10.0}, {"closing_time": 9.0}
    )
    below = LineCheck("scenario_1", 0.01, None, {"closing_time": 10.0}, {})
    assert lumped_line_warnings(params, [], [inside, earlier, below]) == ()
    assert page_one_line(params, [], [inside, earlier, below]) is None
    beyond = replace(inside, segmented={"closing_time": 10.0 * (1.0 + 1.01 * TOLERANCE)})
    assert len(lumped_line_warnings(params, [], [beyond])) == 1
    segmented = replace(params, solver=replace(params.solver, line_segments=32))
    assert lumped_line_warnings(segmented, [], [beyond]) == ()
    assert line_checks(segmented, {}, simulate_times) == []
