"""Bad physics: inputs no BOP has, and inputs a BOP has but cannot close with.

Each case ends in one of three ways, decided here case by case (docs/robustness.md,
"Bad physics"):

* refused by validation: exit 2, the message names the sheet and the cell. For values
  no liquid, cylinder or control system can have (a rod wider than its piston, no
  stroke, a precharge above the charge, a fluid 1000 x thinner than water, a bulk
  modulus of 1 Pa or 1e15 Pa, a pressure above 30,000 psi);
* simulated to a clear result within the solver's budgets: closed, with its events and
  a closing time that is physically plausible, or not closed, with no time and a
  message that says why (a 1.5 mm line 10 km long, a ram of 1 g or 100 t, a regulator
  below the well's load);
* SimulationError: exit 3 with a message, never a traceback, when a budget is spent.

Every workbook here sets Solver.max_wall_time to 20 s, so no case can hang; the cases
take well under a second each through the API.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from bopreport.compliance.limits import governing_limits, horizon
from bopreport.constants import PSI
from bopreport.errors import SimulationError
from bopreport.simulation.results import Result
from bopreport.simulation.solver import simulate
from bopreport.studies.regulator import with_regulator
from bopreport.text.outcome import message as run_message
from bopreport.workbook.validate import load_workbook
from tests.conftest import THESIS, make_edited

WALL = 20.0  # [s] Solver.max_wall_time in every workbook here
SLACK = 10.0  # [s] model set-up and post-processing beyond the solver's own budget
CLOSING = ("scenario_1", "scenario_2")


# --------------------------------------------------------------------------- helpers


def workbook(folder: Path, params: dict | None = None, **kwargs) -> Path:
    """The thesis workbook with edits and a 20 s wall-clock budget per simulation."""
    params = {**(params or {})}
    params["Solver"] = {"max_wall_time": (WALL, "s"), **params.get("Solver", {})}
    return make_edited(folder, params, **kwargs)


def close_line(length: float, inner_diameter_mm: float) -> Callable:
    """Edit the close line's hydraulic hose (Piping row 11) to this length and bore."""

    def fn(wb) -> None:
        ws = wb["Piping"]
        for r in range(2, ws.max_row + 1):
            if ws.cell(r, 1).value == "close" and str(ws.cell(r, 2).value).startswith(
                "Hydraulic hose"
            ):
                ws.cell(r, 3).value = length
                ws.cell(r, 4).value = inner_diameter_mm
                return
        raise AssertionError("the thesis workbook has no close-line hose")

    return fn


def work_energy_error(r: Result, cylinder) -> float:
    """Work of the net force over the travel minus the kinetic energy gained, relative to
    the gross work of the chamber pressures and the shear force (Newton's law, integrated
    on the output grid).

    An accurate run gives ~1e-5; an integrator that strides across the pipe without
    seeing it (the ram keeps its speed through a 2 MN net force) gives ~1. The scale is
    the gross work (close and open chamber separately) because the net force of a
    frictionless ram is a small difference of large pressure forces that ring at the
    fluid-spring frequency; the output grid does not resolve that ringing, and relative
    to the net work alone its sampling error would look like a violation.
    """
    t, x, v, F = (np.asarray(a) for a in (r.t, r.series["x"], r.series["v"], r.series["F_net"]))
    end = r.closing_time if r.closing_time is not None else float(t[-1])
    k = int(np.searchsorted(t, end, side="right"))
    x, v, F = x[:k], v[:k], F[:k]
    work = float(np.trapezoid(F, x))
    gained = 0.5 * cylinder.moving_mass * (v[-1] ** 2 - v[0] ** 2)
    pc = np.asarray(r.series["p_close_chamber"][:k])
    po = np.asarray(r.series["p_open_chamber"][:k])
    scale = float(
        np.trapezoid(np.abs(pc) * cylinder.close_area, x)
        + np.trapezoid(np.abs(po) * cylinder.open_area, x)
        + np.trapezoid(np.abs(r.series["F_shear"][:k]), x)
    )
    return (work - gained) / max(scale, 1.0)


def assert_clear_result(r: Result, params, t_end: float) -> None:
    """A closing result says what happened, and a time only when it happened.

    Closed: a closing time inside the simulated span, a 'closed' event at that time, the
    ram at full stroke then, and a seal time (when sealed) not before it. Not closed: no
    times, a message that says why, and the ram never at full stroke. Both: the motion
    obeys Newton's law (work of the net force = kinetic energy gained, within 1 %), and
    a message never states a negative shortfall.
    """
    stroke = params.cylinder.stroke
    assert run_message(r).strip(), "every result carries a message"
    assert "short by -" not in run_message(r), run_message(r)
    names = [e.name for e in r.events]
    t, x = np.asarray(r.t), np.asarray(r.series["x"])
    assert np.all(np.isfinite(x)) and t[-1] <= t_end * (1 + 1e-9)
    if r.closed:
        ct = r.closing_time
        assert ct is not None and math.isfinite(ct) and 0.0 < ct <= t_end
        assert ct <= float(t[-1]) + 1e-9, "closing time beyond the simulated span"
        assert "closed" in names and r.event_time("closed") == pytest.approx(ct)
        assert not r.stalled
        assert r.seal_time is None or r.seal_time >= ct
        if r.seal_time is not None:
            assert "sealed" in names and r.event_time("sealed") == pytest.approx(r.seal_time)
            assert r.seal_time <= float(t[-1]) + 1e-9
        x_at = float(np.interp(ct, t, x))
        assert x_at == pytest.approx(stroke, rel=1e-3), "closed, but the ram is not at its end"
    else:
        assert r.closing_time is None and r.seal_time is None
        assert "closed" not in names and "sealed" not in names
        assert r.stalled
        assert float(np.max(x)) < stroke * (1.0 - 1e-4) + 1e-9, "at full stroke, yet not closed"
    err = work_energy_error(r, params.cylinder)
    assert abs(err) < 0.01, f"{r.scenario}: work-energy error {err:+.3g} ({run_message(r)[:80]})"


def load_ok(path: Path):
    loaded = load_workbook(path)
    assert loaded.ok, [str(i) for i in loaded.errors]
    return loaded


def run_closing(loaded, scenarios=CLOSING) -> dict[str, Result]:
    """Simulate the closing scenarios as a build does (same horizon), timing each."""
    params = loaded.parameters
    t_end = horizon(params, governing_limits(params)[1])
    out = {}
    for sid in scenarios:
        if sid == "scenario_2" and not params.drill_pipe.present:
            continue
        t0 = time.perf_counter()
        r = simulate(params, sid, t_end=t_end)
        elapsed = time.perf_counter() - t0
        assert elapsed < WALL + SLACK, f"{sid} took {elapsed:.1f} s"
        assert_clear_result(r, params, t_end)
        out[sid] = r
    return out


@pytest.fixture(scope="module")
def thesis_closing_time() -> float:
    r = simulate(load_workbook(THESIS).parameters, "scenario_1")
    assert r.closed
    return r.closing_time


def _issue(loaded, severity: str, sheet: str, cell: str, text: str):
    found = [
        i for i in loaded.issues if i.severity == severity and (i.sheet, i.cell) == (sheet, cell)
    ]
    assert any(text in i.message for i in found), (
        f"no {severity} at {sheet}!{cell} containing {text!r}; issues: "
        + "; ".join(str(i) for i in loaded.issues)
    )


# --------------------------------------------------------------------------- refused

REFUSED = {
    "rod larger than the piston": (
        {"Cylinder": {"rod_diameter": (0.35, "m")}},
        ("Cylinder", "B3", "rod_diameter 0.35 m must be smaller than piston_diameter 0.3 m"),
    ),
    "zero stroke": (
        {"Cylinder": {"stroke": (0, "m")}},
        ("Cylinder", "B5", "stroke 0 m must be greater than 0 m"),
    ),
    "precharge above charge": (
        {"Supply": {"accumulator_precharge_pressure": (3500, "psi")}},
        (
            "Supply",
            "B8",
            "accumulator_precharge_pressure 3500 psi must be below "
            "accumulator_charge_pressure 3000 psi",
        ),
    ),
    # 1000 x thinner than water: no liquid at -50..150 degC is below 0.1 cSt
    "fluid 1000 x thinner than water": (
        {"Fluid": {"kinematic_viscosity": (1e-9, "m^2/s")}},
        ("Fluid", "B3", "kinematic_viscosity 1e-09 m^2/s must be at least 1e-07 m^2/s"),
    ),
    # 1 Pa: softer than any gas at the operating pressure; the ram would not move
    "bulk modulus 1 Pa": (
        {"Fluid": {"bulk_modulus": (1, "Pa")}},
        ("Fluid", "B4", "bulk_modulus 1 Pa must be at least 10000000 Pa"),
    ),
    # 1e15 Pa: 35,000 x mercury, which is the stiffest liquid
    "bulk modulus 1e15 Pa": (
        {"Fluid": {"bulk_modulus": (1e15, "Pa")}},
        ("Fluid", "B4", "bulk_modulus 1000000000000000 Pa must be at most 50000000000 Pa"),
    ),
    # 1e9 Pa would close the ram through the shut SPM valve's leak in 0.5 s
    "regulator above any BOP rating": (
        {"Supply": {"regulator_pressure": (1e9, "Pa")}},
        ("Supply", "B3", "regulator_pressure 1000000000 Pa must be at most 206843000 Pa"),
    ),
    "well pressure above any BOP rating": (
        {"Well": {"well_pressure": (40000, "psi"), "well_depth": None}},
        ("Well", "B2", "well_pressure 40000 psi must be at most 30000 psi"),
    ),
}


@pytest.mark.parametrize("case", list(REFUSED))
def test_refused_with_sheet_and_cell(tmp_path, case):
    params, (sheet, cell, text) = REFUSED[case]
    loaded = load_workbook(workbook(tmp_path, params))
    assert not loaded.ok and loaded.parameters is None
    _issue(loaded, "error", sheet, cell, text)
    # the refused value is the only error: the rest of the thesis workbook is fine
    assert [(i.sheet, i.cell) for i in loaded.errors] == [(sheet, cell)]


def test_every_refusal_at_once_through_build(tmp_path, run_cli):
    """One workbook with every refused value: build lists each with its cell, exit 2,
    no traceback, nothing written."""
    cases = [c for c in REFUSED if c != "bulk modulus 1 Pa"]  # one value per cell
    params: dict = {}
    for case in cases:
        for sheet, keys in REFUSED[case][0].items():
            params.setdefault(sheet, {}).update(keys)
    path = workbook(tmp_path, params, name="everything.xlsx")
    out = tmp_path / "out"
    t0 = time.perf_counter()
    proc = run_cli("build", path, "-o", out, "--quiet")
    assert time.perf_counter() - t0 < 60
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout
    assert f"invalid input: {len(cases)} errors" in proc.stderr
    for case in cases:
        sheet, cell, text = REFUSED[case][1]
        assert f"{sheet}!{cell}: {text}" in proc.stderr, (sheet, cell, proc.stderr)
    assert not out.exists() or not any(out.rglob("*")), "a refused build wrote something"


@pytest.mark.parametrize(
    ("case", "args"),
    [
        ("rod", {"Cylinder": {"rod_diameter": (0.35, "m")}}),
        ("bulk", {"Fluid": {"bulk_modulus": (1, "Pa")}}),
    ],
)
def test_validate_cli_names_the_cell(tmp_path, run_cli, case, args):
    proc = run_cli("validate", workbook(tmp_path, args, name=f"{case}.xlsx"))
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    text = REFUSED["rod larger than the piston" if case == "rod" else "bulk modulus 1 Pa"][1]
    assert f"{text[0]}!{text[1]}: {text[2]}" in proc.stdout


# --------------------------------------------------------------------------- simulated


def test_edges_of_the_valid_ranges_simulate(tmp_path):
    """The bounds themselves are valid and give clear results (no refusal at the edge)."""
    for name, params in {
        "visc_low": {"Fluid": {"kinematic_viscosity": (1e-7, "m^2/s")}},
        "bulk_low": {"Fluid": {"bulk_modulus": (1e7, "Pa")}},
        "bulk_high": {"Fluid": {"bulk_modulus": (5e10, "Pa")}},
    }.items():
        results = run_closing(load_ok(workbook(tmp_path, params, name=f"{name}.xlsx")))
        assert results["scenario_1"].closed, (name, run_message(results["scenario_1"]))


def test_capillary_line_10_km_long_does_not_close(tmp_path):
    """A 1.5 mm line 10 km long passes a few nanolitres a second: the ram cannot close
    within the horizon (a 0.1 mm bore is now refused as a slip of the unit, issue 12.4).
    A clear 'not closed within' result, no time, in a fraction of a second."""
    loaded = load_ok(workbook(tmp_path, fn=close_line(10_000, 1.5)))
    _issue(loaded, "warning", "Piping", "D11", "inner_diameter 1.5 mm is outside the usual")
    t0 = time.perf_counter()
    r = run_closing(loaded, ("scenario_1",))["scenario_1"]
    assert time.perf_counter() - t0 < WALL
    assert not r.closed
    assert "not closed within 90 s" in run_message(r)
    assert float(np.max(r.series["x"])) < 1e-3  # the ram barely moves


# Found by this suite: LSODA (the default) stopped with "Unexpected istate in LSODA" on
# these valid inputs where Radau finishes in 0.2 s; an integrator failure now restarts
# the run with Radau (solver.FALLBACK_METHOD) before it is reported as a failure.
@pytest.mark.parametrize(
    ("params", "fn", "regulator_psi"),
    [
        ({"Cylinder": {"moving_mass": (0.001, "kg")}}, None, 200.0),
        (
            {
                "Fluid": {"kinematic_viscosity": (0.02426, "m^2/s")},
                "Well": {"well_pressure": (1.449e8, "Pa"), "well_depth": None},
                "Friction": {"viscous_coefficient": (0.4804, "N s/m")},
                "DrillPipe": {"present": "no"},
            },
            close_line(2.235, 7.3),
            None,
        ),
    ],
    ids=["1 g ram at 200 psi", "24260 cSt, 145 MPa well, 7.3 mm hose"],
)
def test_valid_inputs_simulate_with_the_default_solver(tmp_path, params, fn, regulator_psi):
    params_in = load_ok(workbook(tmp_path, params, fn=fn)).parameters
    if regulator_psi is not None:
        params_in = with_regulator(params_in, regulator_psi * PSI)
    t_end = horizon(params_in, governing_limits(params_in)[1])
    r = simulate(params_in, "scenario_1", t_end=t_end)
    assert_clear_result(r, params_in, t_end)


@pytest.mark.parametrize(
    "edit",
    [
        {"fn": close_line(10_000, 1.5)},
        {"params": {"Fluid": {"kinematic_viscosity": (0.03, "m^2/s")}}},
    ],
    ids=["capillary line", "30000 cSt"],
)
def test_slow_ram_short_of_the_pipe_is_not_stalled_with_a_negative_shortfall(tmp_path, edit):
    """Found by this suite and since fixed in the solver: a ram creeping slower than
    10 x smoothing_velocity before it reached the pipe was declared stalled at the valve
    opening (0.5 s, 0.0 mm), as the drive bound (731 kN) is below the pipe's peak shear
    (2170 kN), with the message 'short by -10.212 MPa (-721.8 kN)'."""
    loaded = load_ok(workbook(tmp_path, edit.get("params"), fn=edit.get("fn")))
    r = run_closing(loaded, ("scenario_2",))["scenario_2"]  # asserts: no "short by -"
    assert not r.closed


def test_slow_ram_does_not_shear_a_pipe_its_force_cannot(tmp_path):
    """Found by this suite and since fixed in the solver: at rtol 1e-4 a 3000 cSt ram
    (5.6 mm/s) was integrated across the 50 mm of pipe in steps that never saw the
    shear force (v kept 5.571 mm/s under a -2.1 MN net force) and reported 'severed'
    at 84.6 s and 'closed in 88.36 s' with a third of the force needed. The
    work-energy check in assert_clear_result catches that (error -0.93)."""
    loaded = load_ok(workbook(tmp_path, {"Fluid": {"kinematic_viscosity": (3e-3, "m^2/s")}}))
    r = run_closing(loaded, ("scenario_2",))["scenario_2"]  # asserts the work-energy balance
    assert not r.closed and "cannot shear" in run_message(r)


@pytest.mark.parametrize("mass", [0.001, 100_000.0])
def test_ram_of_one_gram_or_100_tonnes_closes_in_a_flow_limited_time(
    tmp_path, thesis_closing_time, mass
):
    """Mass only shapes the start and the impact: the thesis close is flow-limited, so a
    1 g or 100 t ram closes within 10 % of the 10 kg one (100 t at 731 kN needs only
    0.37 s to cross 0.5 m). Valid, with the 'usual range' warning."""
    loaded = load_ok(workbook(tmp_path, {"Cylinder": {"moving_mass": (mass, "kg")}}))
    _issue(loaded, "warning", "Cylinder", "B6", "is outside the usual range")
    r = run_closing(loaded)["scenario_1"]
    assert r.closed and r.seal_time is not None, run_message(r)
    assert r.closing_time == pytest.approx(thesis_closing_time, rel=0.10)


def test_regulator_below_the_well_load_stalls_with_the_shortfall(tmp_path):
    """200 psi on the 0.3 m piston gives 97.5 kN; 10,000 psi on the 0.05 m rod takes
    135 kN: the ram cannot move. validate warns; the simulation stalls at 0 mm and says
    by how much the supply falls short."""
    loaded = load_ok(
        workbook(
            tmp_path,
            {
                "Supply": {"regulator_pressure": (200, "psi")},
                "Well": {"well_pressure": (10_000, "psi"), "well_depth": None},
            },
        )
    )
    _issue(
        loaded,
        "warning",
        "Supply",
        "B3",
        "regulator_pressure 200 psi on the close area gives 97.5 kN, no more than the well "
        "pressure 10000 psi gives on the rod (135.4 kN): the ram cannot close",
    )
    results = run_closing(loaded)
    for r in results.values():
        assert not r.closed and r.stalled
        assert r.event_time("stalled") is not None
        assert "does not close" in run_message(r) and "short by" in run_message(r)
        assert float(np.max(r.series["x"])) < 1e-3


def test_well_pressure_above_the_rating_is_a_warning(tmp_path):
    loaded = load_ok(
        workbook(
            tmp_path,
            {
                "Project": {"rated_working_pressure": (5000, "psi")},
                "Well": {"well_pressure": (10_000, "psi"), "well_depth": None},
            },
        )
    )
    _issue(
        loaded,
        "warning",
        "Well",
        "B2",
        "the well pressure 10000 psi is above the preventer's rated_working_pressure 5000 psi",
    )


def test_spent_budget_is_a_simulation_error(tmp_path):
    loaded = load_ok(workbook(tmp_path, {"Solver": {"max_wall_time": (1e-6, "s")}}))
    with pytest.raises(SimulationError, match=r"scenario_1: simulation abandoned at t = .* s"):
        run_closing(loaded, ("scenario_1",))


# --------------------------------------------------------------------------- the CLI


def test_simulate_cli_reports_stall_and_slow_line(tmp_path, run_cli):
    cases = {
        "well.xlsx": (
            {
                "Supply": {"regulator_pressure": (200, "psi")},
                "Well": {"well_pressure": (10_000, "psi"), "well_depth": None},
            },
            {},
            ("scenario_1", "scenario_2"),
            "did not complete: does not close",
        ),
        # scenario_2 here: see test_slow_ram_short_of_the_pipe_is_not_stalled_...
        "capillary.xlsx": (
            {},
            {"fn": close_line(10_000, 1.5)},
            ("scenario_1",),
            "did not complete: not closed within 90 s",
        ),
    }
    for name, (params, kwargs, scenarios, text) in cases.items():
        path = workbook(tmp_path, params, name=name, **kwargs)
        t0 = time.perf_counter()
        proc = run_cli("simulate", path)
        assert time.perf_counter() - t0 < 2 * (WALL + SLACK)
        assert proc.returncode == 0, proc.stdout + proc.stderr
        assert "Traceback" not in proc.stderr
        lines = [ln.strip() for ln in proc.stdout.splitlines()]
        for sid in scenarios:
            line = next(ln for ln in lines if ln.startswith(sid))
            assert text in line, proc.stdout


def test_spent_budget_exits_3_without_traceback(tmp_path, run_cli):
    path = workbook(tmp_path, {"Solver": {"max_wall_time": (1e-6, "s")}})
    for command in ("simulate", "build"):
        out = tmp_path / f"out_{command}"
        args = [command, path] + (["-o", out, "--quiet"] if command == "build" else [])
        proc = run_cli(*args)
        assert proc.returncode == 3, proc.stdout + proc.stderr
        assert "Traceback" not in proc.stderr
        assert "error: scenario_1: simulation abandoned at t = " in proc.stderr
        assert "s of computing time" in proc.stderr
        assert not out.exists() or not any(out.rglob("*"))
