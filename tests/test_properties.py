"""Property test: workbooks drawn within the schema's ranges never crash validation or the
simulation, and every result is a closing time with its events or a stall with its
message (docs/robustness.md, "Valid workbooks").

Each example starts from the thesis workbook and redraws a handful of its inputs (the
regulator pressure, the cylinder's diameters, stroke and mass, the seal friction, the
fluid's viscosity and bulk modulus, the well pressure, the close line's hose, and
whether a drill pipe is in the bore), once within the schema's VALID ranges and once
within its USUAL ranges. A valid range open at one end is drawn over an envelope inside
it, far beyond the usual range (checked against the schema below, so the two cannot
drift apart). Then:

* ``load_workbook`` raises nothing (file-level problems alone raise InputError, and
  these are all well-formed workbooks); an invalid draw (a rod wider than its piston, a
  stroke shorter than the pipe's radius) is an error with its sheet;
* a valid one is simulated (scenario_1, and scenario_2 when a pipe is present) with a
  5 s wall-clock budget: the result passes ``assert_clear_result`` (a time only when it
  was reached, a 'closed' event at it, seal after close, Newton's law on the output,
  no negative shortfall), or the run ends in SimulationError with its message.

Reproducible: ``derandomize=True`` draws the same examples on every run and machine.
"""

from __future__ import annotations

import math
from pathlib import Path

import hypothesis.strategies as st
import pytest
from hypothesis import HealthCheck, Phase, event, given, note, settings

from bopreport.compliance.limits import governing_limits, horizon
from bopreport.constants import PSI
from bopreport.errors import InputError, SimulationError
from bopreport.simulation.solver import simulate
from bopreport.workbook import schema as S
from bopreport.workbook.validate import load_workbook
from tests.conftest import make_edited
from tests.test_bad_physics import assert_clear_result

EXAMPLES = 25
WALL = 5.0  # [s] Solver.max_wall_time of every drawn workbook

# key -> (sheet, SI unit written in the Unit cell, valid envelope, usual envelope, log)
# The envelope is the schema's own range where it has one (None below).
KEYS: dict[str, tuple[str, str, tuple | None, tuple | None, bool]] = {
    "regulator_pressure": ("Supply", "Pa", (1e3, None), None, True),
    "piston_diameter": ("Cylinder", "m", (0.06, 1.5), None, True),
    "stroke": ("Cylinder", "m", (0.01, 3.0), None, True),
    "moving_mass": ("Cylinder", "kg", (1e-3, 1e5), None, True),
    "kinematic_viscosity": ("Fluid", "m^2/s", None, None, True),
    "bulk_modulus": ("Fluid", "Pa", None, None, True),
    "well_pressure": ("Well", "Pa", (0.0, None), (0.0, 10_000 * PSI), False),
    "viscous_coefficient": ("Friction", "N s/m", (0.0, 1e6), (0.0, 1e3), False),
}
# drawn with their partner so the pair stays consistent (rod < piston, F_s >= F_c):
# (rod / piston ratio), (coulomb force [N], static / coulomb ratio)
ROD_RATIO = {"valid": (0.02, 0.95), "usual": (0.1, 0.5)}
FRICTION = {"valid": ((0.0, 2e6), (1.0, 3.0)), "usual": ((0.0, 3e4), (1.0, 2.0))}
# the close line's 31 m, 1 in hose (Piping row 11): length [m] and bore [mm]
HOSE = {"valid": ((0.1, 10_000.0), (0.1, 300.0)), "usual": ((1.0, 500.0), (3.0, 200.0))}


def _key(name: str) -> S.Key:
    return S.parameter_sheet(KEYS[name][0]).key(name)


def _range(name: str, which: str) -> tuple[float, float]:
    """The draw range of a key: the schema's range, clipped to the envelope."""
    sheet, _, valid_env, usual_env, _ = KEYS[name]
    key = _key(name)
    lo, hi = key.valid if which == "valid" else key.usual
    env = valid_env if which == "valid" else usual_env
    if env is not None:
        lo = env[0] if env[0] is not None else lo
        hi = env[1] if env[1] is not None else hi
    assert lo is not None and hi is not None, f"{sheet}.{name}: no {which} range to draw"
    return float(lo), float(hi)


def test_draw_ranges_lie_within_the_schema():
    """The envelopes stay inside the schema's valid ranges (and usual inside valid)."""
    for name in KEYS:
        key = _key(name)
        vlo, vhi = key.valid
        for which in ("valid", "usual"):
            lo, hi = _range(name, which)
            assert lo < hi, name
            assert vlo is None or lo > vlo or (lo == vlo and not key.open_low), (name, which)
            assert vhi is None or hi <= vhi, (name, which)
    rod = S.CYLINDER.key("rod_diameter")
    # the ratio to the piston bounds it, and the physical bound of every cylinder size
    assert rod.valid[1] == S.CYLINDER_SIZE[1]
    col = S.PIPING.column("inner_diameter")
    assert col.usual == (HOSE["usual"][1][0] * 1e-3, HOSE["usual"][1][1] * 1e-3)


def _number(lo: float, hi: float, log: bool) -> st.SearchStrategy[float]:
    if log and lo > 0.0:
        return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: float(f"{10**e:.4g}"))
    return st.floats(lo, hi).map(lambda v: float(f"{v:.4g}"))


def _labelled(draw, strategy: st.SearchStrategy, label: str):
    """One draw, named in the falsifying example's report: ``note`` is hypothesis's public
    way to do so (``draw(..., label=)`` was never public and 6.177 refuses it)."""
    value = draw(strategy)
    note(f"{label} = {value!r}")
    return value


@st.composite
def edits(draw, which: str) -> dict:
    """A handful of redrawn inputs, in SI, as make_edited arguments."""
    chosen = draw(
        st.lists(
            st.sampled_from([*KEYS, "rod_diameter", "friction", "hose"]),
            min_size=1,
            max_size=4,
            unique=True,
        )
    )
    params: dict = {}
    piston = 0.3  # the thesis piston
    for name in chosen:
        if name in KEYS:
            sheet, unit, *_, log = KEYS[name]
            value = _labelled(draw, _number(*_range(name, which), log), name)
            params.setdefault(sheet, {})[name] = (value, unit)
            if name == "piston_diameter":
                piston = value
            if name == "well_pressure":
                params["Well"]["well_depth"] = None
    if "rod_diameter" in chosen:
        ratio = _labelled(draw, st.floats(*ROD_RATIO[which]), "rod/piston")
        params.setdefault("Cylinder", {})["rod_diameter"] = (float(f"{ratio * piston:.4g}"), "m")
    if "friction" in chosen:
        (flo, fhi), ratio = FRICTION[which]
        fc = _labelled(draw, _number(flo, fhi, False), "coulomb_force")
        fs = fc * _labelled(draw, st.floats(*ratio), "static/coulomb")
        params["Friction"] = {"coulomb_force": (fc, "N"), "static_force": (round(fs, 6), "N")}
    hose = None
    if "hose" in chosen:
        (llo, lhi), (dlo, dhi) = HOSE[which]
        hose = (
            _labelled(draw, _number(llo, lhi, True), "hose length [m]"),
            _labelled(draw, _number(dlo, dhi, True), "hose bore [mm]"),
        )
    pipe = _labelled(draw, st.booleans(), "drill pipe present")
    params["DrillPipe"] = {"present": "yes" if pipe else "no"}
    params["Solver"] = {"max_wall_time": (WALL, "s")}
    return {"params": params, "hose": hose}


def _hose(length: float, bore_mm: float):
    def fn(wb) -> None:
        ws = wb["Piping"]
        for r in range(2, ws.max_row + 1):
            if str(ws.cell(r, 2).value).startswith("Hydraulic hose"):
                ws.cell(r, 3).value = length
                ws.cell(r, 4).value = bore_mm
                return
        raise AssertionError("no hose row")

    return fn


def check_workbook(folder: Path, edit: dict) -> None:
    fn = _hose(*edit["hose"]) if edit["hose"] else None
    path = make_edited(folder, edit["params"], fn=fn, name="drawn.xlsx")
    try:
        loaded = load_workbook(path)
    except InputError as exc:  # allowed by the contract, but none of these should
        pytest.fail(f"a well-formed workbook was refused as a file: {exc.message}")
    if not loaded.ok:
        event("refused by validation")
        for issue in loaded.errors:
            assert issue.sheet and issue.message.strip(), issue
        return
    params = loaded.parameters
    t_end = horizon(params, governing_limits(params)[1])
    for sid in ("scenario_1", "scenario_2"):
        if sid == "scenario_2" and not params.drill_pipe.present:
            continue
        try:
            r = simulate(params, sid, t_end=t_end)
        except SimulationError as exc:
            event(f"{sid}: SimulationError")
            assert exc.message.strip() and sid in exc.message
            continue
        event(f"{sid}: {'closed' if r.closed else 'not closed'}")
        assert_clear_result(r, params, t_end)


SETTINGS = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=True,
    database=None,
    # No shrinking or explain phase: each example costs up to seconds of simulation, and
    # a failure already prints the drawn workbook edits; shrinking would take minutes.
    phases=[Phase.explicit, Phase.reuse, Phase.generate],
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


@SETTINGS
@given(edit=edits("valid"))
def test_workbooks_within_valid_ranges(tmp_path, edit):
    check_workbook(tmp_path, edit)


@SETTINGS
@given(edit=edits("usual"))
def test_workbooks_within_usual_ranges(tmp_path, edit):
    check_workbook(tmp_path, edit)
