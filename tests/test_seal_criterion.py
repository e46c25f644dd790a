"""Seal-off never follows a collapsing supply (issue 11.1, docs/model.md section 3).

The seal pressure is a fixed close-chamber pressure: ``Supply.seal_pressure``; else
``Supply.mopflps + p_well / closing ratio``; else ``seal_pressure_fraction`` x the static
close-chamber pressure at a reference set point of 1500 psi above the vent, whatever the
regulator. The thesis lines have no elevation change and vent to the reservoir, so that
static pressure is 1500 psi itself (checked in each test).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bopreport.compliance.checks import time_checks
from bopreport.compliance.limits import governing_limits
from bopreport.constants import PSI
from bopreport.simulation.requirement import seal_criterion
from bopreport.simulation.solver import simulate
from bopreport.studies.regulator import search_ceiling, with_regulator
from bopreport.text.outcome import message as run_message
from bopreport.workbook.validate import load_parameters
from tests.conftest import ROOT

# The red-team case of issue 11.1: one 11 gal bottle, no drill pipe.
ONE_BOTTLE = {
    "Supply": {
        "supply_mode": "accumulator",
        "accumulator_charge_pressure": (3000, "psi"),
        "accumulator_precharge_pressure": (1000, "psi"),
        "bottle_volume": (11, "gal"),
        "bottle_count": 1,
    },
    "DrillPipe": {"present": "no"},
}


def _no_head(params) -> None:
    c = params.circuit
    assert c.supply.elevation_change == c.close.elevation_change == 0.0


def _crossing(r, level: float) -> float:
    """First time after the closing time at which p_close_chamber reaches ``level`` [s],
    interpolated between samples (an independent reading of the series)."""
    t, p = r.t, r.series["p_close_chamber"]
    after = np.nonzero((t >= r.closing_time) & (p >= level))[0]
    i = int(after[0])
    return float(np.interp(level, [p[i - 1], p[i]], [t[i - 1], t[i]]))


def test_a_bank_that_runs_dry_does_not_seal_and_fails(edited) -> None:
    """Boyle: 11 gal at 3000 psi over a 1000 psi precharge stores 11 (1 - 1014.7/3014.7)
    = 7.30 gal = 27.6 L, less than the 35.3 L the 0.3 m x 0.5 m piston sweeps: the bank
    empties before the close ends, and the ram stops short of full stroke (the fluid
    compressed in the lines cannot make up 7.7 L). Sealing needs 0.9 x 1500 psi =
    1350 psi at the chamber (the set point, no head), which an empty bank cannot hold."""
    params = load_parameters(edited(ONE_BOTTLE)).parameters
    _no_head(params)
    stored = 11 * (1 - (1000 + 14.696) / (3000 + 14.696)) * 3.785411784e-3
    swept = math.pi / 4 * 0.3**2 * 0.5
    assert stored < swept
    r = simulate(params, "scenario_1")
    assert r.seal_pressure == pytest.approx(0.9 * 1500 * PSI, rel=1e-12)
    assert r.seal_basis == "reference_fraction"
    assert r.seal_time is None and r.closing_time is None and not r.closed
    assert run_message(r).startswith("does not close: the ram stopped at")
    assert "the bank has run down to" in run_message(r) and "-0.000" not in run_message(r)
    assert f"it has delivered all {stored * 1e3:.1f} L it holds above its precharge" in run_message(
        r
    )
    applicable, _ = governing_limits(params)
    checks = time_checks(params, applicable, {"scenario_1": r})
    assert checks and not any(c.passed for c in checks)
    assert all("the bank has run down" in c.message for c in checks)


def test_a_regulated_supply_is_unchanged(thesis_xlsx) -> None:
    """A regulator holds its set point: 0.9 x 1500 psi, as before, and the seal time is
    where the chamber pressure crosses it (read off the series independently)."""
    params = load_parameters(thesis_xlsx).parameters
    _no_head(params)
    r = simulate(params, "scenario_1")
    assert r.seal_pressure == pytest.approx(0.9 * 1500 * PSI, rel=1e-12)
    assert r.seal_time is not None and r.seal_time > r.closing_time
    # the output grid is 400 points over ~6 s, 15 ms apart: the event lies within one
    assert _crossing(r, r.seal_pressure) == pytest.approx(r.seal_time, abs=0.02)


def test_mopflps_plus_well_over_closing_ratio(edited) -> None:
    """MOPFLPS 1000 psi; well 1198.26 kg/m^3 x g x 75 m = 0.8813 MPa; closing ratio
    0.3^2 / 0.05^2 = 36: seal at 1000 psi + 0.8813 MPa / 36 = 7.0193 MPa."""
    params = load_parameters(edited({"Supply": {"mopflps": (1000, "psi")}})).parameters
    p_well = 1198.2642731689666 * 9.80665 * 75.0
    assert params.well.well_pressure == pytest.approx(p_well, rel=1e-6)
    expected = 1000 * PSI + p_well / (0.3**2 / 0.05**2)
    crit = seal_criterion(params)
    assert crit.basis == "mopflps"
    assert crit.pressure == pytest.approx(expected, rel=1e-6)
    r = simulate(params, "scenario_1")
    assert r.seal_basis == "mopflps" and r.seal_pressure == pytest.approx(expected, rel=1e-6)
    # lower than 0.9 x 1500 psi: seals sooner than the fraction criterion would
    assert _crossing(r, expected) == pytest.approx(r.seal_time, abs=0.02)


def test_a_given_seal_pressure_wins_and_one_above_the_supply_never_seals(edited) -> None:
    params = load_parameters(
        edited({"Supply": {"seal_pressure": (1600, "psi"), "mopflps": (1000, "psi")}})
    ).parameters
    r = simulate(params, "scenario_1")
    assert r.seal_basis == "given"
    assert r.seal_pressure == pytest.approx(1600 * PSI, rel=1e-12)
    assert r.closing_time is not None and r.seal_time is None  # 1600 > 1500 psi set point
    assert "the supply holds at most 10.34 MPa (1,500 psi) there" in run_message(r)


def test_the_fraction_is_of_the_reference_not_of_the_drooping_bank() -> None:
    """The subsea example's bank droops during the close, but both closing scenarios seal
    against the same pressure: the sea it vents to (1025 kg/m^3 x g x 1500 m = 15.08 MPa)
    plus 0.9 x the static chamber pressure above it at the reference set point, 1500 psi
    above that sea."""
    params = load_parameters(ROOT / "input_sheets" / "subsea_18_3_4_15k.xlsx").parameters
    crit = seal_criterion(params)
    r1 = simulate(params, "scenario_1")
    r2 = simulate(params, "scenario_2")
    assert r1.seal_pressure == r2.seal_pressure == crit.pressure
    assert crit.reference == pytest.approx(1500 * PSI + 1025 * 9.80665 * 1500, rel=1e-9)
    sea = 1025 * 9.80665 * 1500
    expected = sea + 0.9 * (crit.static_at_reference - sea)
    assert crit.pressure == pytest.approx(expected, rel=1e-9)
    assert float(np.min(r1.series["p_bank"])) < params.supply.accumulator_charge_pressure


def test_studies_keep_the_workbooks_seal_pressure() -> None:
    """The seal pressure belongs to the ram: the regulator studies try other set points
    against the workbook's seal pressure (0.9 x its 1500 psi set point, no head). At
    the surface example's 3000 psi ceiling the regulator passes the bank straight
    through; 0.9 x 3000 psi would be out of reach of the drooping bank, the workbook's
    1350 psi is not."""
    params = load_parameters(ROOT / "input_sheets" / "surface_13_5_8_10k.xlsx").parameters
    expected = seal_criterion(params).pressure
    assert params.supply.regulator_pressure == pytest.approx(1500 * PSI)
    at_ceiling = with_regulator(params, search_ceiling(params))
    assert at_ceiling.supply.seal_pressure == expected
    r = simulate(at_ceiling, "scenario_1")
    assert r.seal_pressure == expected and r.seal_time is not None
    low = with_regulator(params, 60 * PSI)  # far below the seal pressure: never seals
    assert low.supply.seal_pressure == expected
