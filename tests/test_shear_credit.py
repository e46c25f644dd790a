"""The conservative shear verdict (issue 10.1): a shear counts only if the pressure the
supply holds quasi-statically at the close chamber holds the peak shear force.

Expected values are derived by hand from the thesis workbook's inputs (piston 0.3 m, rod
0.05 m, static seal friction 7.5 kN, well pressure from 1198 kg/m^3 mud over 75 m, no
elevation change, vent to a surface reservoir): at rest the close chamber must carry

    p_need = (F_peak + F_s + p_well A_rod) / A_close      (thesis eq. 49, no flow)

and the regulator gives 1500 psi at the chamber (no head). The 1500 psi capacity is
1500 psi x A_close = 731 kN.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re

import pytest
from pypdf import PdfReader

from bopreport import pipeline
from bopreport.compliance.checks import final_verdict, shear_check, time_checks
from bopreport.compliance.limits import governing_limits
from bopreport.constants import PSI
from bopreport.report.context import build_context
from bopreport.simulation.credit import quasi_static_speed
from bopreport.simulation.requirement import chamber_pressures
from bopreport.simulation.solver import simulate
from bopreport.studies.regulator import minimum_regulator_pressure
from bopreport.text.outcome import message as run_message
from bopreport.workbook.validate import load_parameters
from tests.conftest import NO_STUDY, make_edited

GIVEN_780 = {"DrillPipe": {"shear_method": "given", "shear_force": (780, "kN")}}


def _hand_need(params, force: float) -> float:
    """p_need at rest [Pa], from the inputs (thesis eq. 49 with no flow)."""
    cyl, well = params.cylinder, params.well
    a_close = math.pi / 4 * cyl.piston_diameter**2  # no tail rod in the thesis case
    a_rod = math.pi / 4 * cyl.rod_diameter**2
    return (force + params.friction.static_force + well.well_pressure * a_rod) / a_close


def _inputs_are_the_simple_case(params) -> None:
    """The hand formula holds: no head, no tail rod, no sea on the vent."""
    c = params.circuit
    assert c.supply.elevation_change == c.close.elevation_change == 0.0
    assert c.open.elevation_change == c.vent.elevation_change == 0.0
    assert params.cylinder.tail_rod_diameter == 0.0
    assert params.supply.vent_location == "reservoir"


def _normal(text: str) -> str:
    return re.sub(r"\s+", " ", text)


def test_capacity_of_the_thesis_ram_at_1500_psi(edited) -> None:
    params = load_parameters(edited(GIVEN_780)).parameters
    capacity = 1500 * PSI * math.pi / 4 * 0.3**2
    assert capacity == pytest.approx(731.0e3, abs=0.1e3)  # the "capacity ~731 kN"
    assert params.supply.regulator_pressure == pytest.approx(1500 * PSI)


def test_780_kN_is_not_credited(edited) -> None:
    """The simulation shears it by the surge at contact; statically 1500 psi is short."""
    params = load_parameters(edited(GIVEN_780)).parameters
    _inputs_are_the_simple_case(params)
    r = simulate(params, "scenario_2")
    c = r.shear_credit
    need = _hand_need(params, 780e3)
    assert need / PSI == pytest.approx(1619.4, abs=0.5)  # (780 + 7.5 + 1.73) kN / A_close
    assert c is not None and not c.quasi_static and not c.credited
    assert c.chamber_needed == pytest.approx(need, rel=1e-9)
    assert c.chamber_available == pytest.approx(1500 * PSI, rel=1e-9)
    assert c.required_regulator_pressure == pytest.approx(need, rel=1e-9)  # no head, no flow
    assert c.quasi_static_speed is None
    # not closed: no time, a termination that says why, the surge's times kept aside
    assert (r.closed, r.stalled, r.closing_time, r.seal_time) == (False, True, None, None)
    assert r.termination == "not_credited"
    assert c.dynamic_closing_time > 0 and c.dynamic_seal_time > c.dynamic_closing_time
    assert "sheared only by a transient surge of" in run_message(r)
    assert "not credited" in run_message(r)
    assert "1,619 psi" in run_message(r)  # the pressure that would shear statically
    d = r.to_dict(message="", warnings=())
    assert d["closing_time_s"] is None and d["termination"] == "not_credited"
    assert d["shear_credit"]["credited"] is False


def test_a_shear_the_static_pressure_holds_is_credited(edited) -> None:
    """650 kN is 89 % of the 731 kN capacity: credited, with a steady shearing speed at
    which the held and needed chamber pressures balance (the invariant that defines it)."""
    params = load_parameters(
        edited({"DrillPipe": {"shear_method": "given", "shear_force": (650, "kN")}})
    ).parameters
    r = simulate(params, "scenario_2")
    c = r.shear_credit
    assert c is not None and c.quasi_static and c.credited and not c.dynamic_credit
    assert r.termination == "closed" and r.closing_time is not None and r.seal_time is not None
    assert c.chamber_needed == pytest.approx(_hand_need(params, 650e3), rel=1e-9)
    v = c.quasi_static_speed
    assert v is not None and v > 0.0
    flow = params.cylinder.close_area * v
    held, needed = chamber_pressures(params, 650e3, flow, c.supply_pressure)
    assert held - needed == pytest.approx(0.0, abs=1e-3 * needed)


def test_quasi_static_speed_needs_the_balance_at_rest(edited) -> None:
    params = load_parameters(edited(GIVEN_780)).parameters
    need = _hand_need(params, 780e3)
    assert quasi_static_speed(params, 780e3, 0.99 * need) is None
    assert quasi_static_speed(params, 780e3, 1.10 * need) > 0.0


def test_the_research_option_credits_the_surge_and_says_so(edited) -> None:
    path = edited({**GIVEN_780, "Solver": {"credit_dynamic_shear": "yes"}})
    params = load_parameters(path).parameters
    assert params.solver.credit_dynamic_shear is True
    r = simulate(params, "scenario_2")
    c = r.shear_credit
    assert c is not None and c.credited and c.dynamic_credit and not c.quasi_static
    assert r.termination == "closed" and r.closing_time == c.dynamic_closing_time
    assert "credited only because Solver.credit_dynamic_shear = yes" in run_message(r)
    _, reason = final_verdict([], (), params.supply.gas_model, {"scenario_2": r})
    assert "research option" in reason


def test_a_bank_that_droops_during_the_shear_is_judged_at_the_shear(edited) -> None:
    """Six 11 gal bottles at 1700 psi (precharge 1000 psi) feeding the 1500 psi regulator:
    at the start the supply holds 694 kN (1443 psi needed), but by the shear the bank
    has fallen below 1500 psi. Boyle (isothermal, absolute pressures) with the swept
    volume gives the bounds: at contact (0.0707 m^2 x 0.430 m = 30.4 L) 1,402 psi, at full
    stroke (35.3 L plus the 0.5 L dead volume) 1,366 psi; the run's bank state during the
    shear lies between (the lines hold some fluid, so not at a bound)."""
    path = edited(
        {
            "Supply": {
                "supply_mode": "accumulator",
                "accumulator_charge_pressure": (1700, "psi"),
                "accumulator_precharge_pressure": (1000, "psi"),
                "bottle_volume": (11, "gal"),
                "bottle_count": 6,
                "gas_model": "isothermal",
            },
            "DrillPipe": {"shear_method": "given", "shear_force": (694, "kN")},
        }
    )
    params = load_parameters(path).parameters
    need = _hand_need(params, 694e3)
    assert need / PSI == pytest.approx(1443, abs=1)
    atm = 14.696
    gas0 = 6 * 11 * (1000 + atm) / (1700 + atm)  # [gal] gas at charge
    l_per_gal = 3.785411784

    def boyle(litres: float) -> float:
        return (1700 + atm) * gas0 / (gas0 + litres / l_per_gal) - atm

    r = simulate(params, "scenario_2")
    c = r.shear_credit
    sheet = shear_check(params, r)
    assert sheet is not None
    given = next(row for row in sheet.rows if row.selected)
    assert given.reaches_at_regulator  # statically at the start: yes
    if c is None:  # stalled: never a time
        assert r.closing_time is None
    else:
        assert boyle(35.8) < c.supply_pressure / PSI < boyle(30.4)
        assert c.supply_pressure < need and not c.credited
        assert r.closing_time is None and r.termination == "not_credited"
    assert sheet.simulated_verdict in ("not_credited", "not_sheared")


def test_minimum_regulator_pressure_does_not_count_a_surge_shear(edited) -> None:
    """At 1500 psi the run 'seals' in 5.5 s through the surge; the search must still put
    the minimum above the static requirement (within its 1 % bracket)."""
    params = load_parameters(edited(GIVEN_780)).parameters
    need = _hand_need(params, 780e3)
    applicable, strictest = governing_limits(params)
    limit = strictest.limit
    floor = 0.5 * need
    p_min, tol, _ = minimum_regulator_pressure(params, "scenario_2", limit, floor, 3 * limit)
    assert p_min is not None
    assert p_min >= need - 1.0
    assert tol <= 0.01 * p_min
    # and the run at 1500 psi fails every check
    r = simulate(params, "scenario_2")
    checks = time_checks(params, applicable, {"scenario_2": r})
    assert checks and not any(c.passed for c in checks)
    assert all("not credited" in c.message for c in checks)


def test_the_same_answer_in_json_cli_and_pdf(tmp_path, run_cli) -> None:
    """Done-when of issue 10: the 780 kN workbook fails with "not credited" and the same
    numbers in results.json, the CLI's output and the PDF."""
    # no uncertainty study: this test reads the shear answer (speed; the study is tested apart)
    wb = make_edited(tmp_path, GIVEN_780, drop=NO_STUDY, name="given780.xlsx")
    out = tmp_path / "out"
    proc = run_cli("build", wb, "-o", out)
    assert proc.returncode == 0, proc.stderr
    folder = out / "given780"
    doc = json.loads((folder / "results.json").read_text())
    s2 = next(s for s in doc["scenarios"] if s["id"] == "scenario_2")
    assert doc["verdict"] == "FAIL"
    assert s2["termination"] == "not_credited" and s2["closing_time_s"] is None
    assert s2["seal_time_s"] is None and s2["closed"] is False
    credit = s2["shear_credit"]
    assert credit["credited"] is False and credit["surge_pa"] > 0.0
    assert doc["shear_check"]["simulated_verdict"] == "not_credited"
    # the figures as the messages print them: surge and static requirement
    surge = f"{credit['surge_pa'] / 1e6:.2f} MPa ({credit['surge_pa'] / PSI:,.0f} psi)"
    req = credit["required_regulator_pressure_pa"]
    static = f"{req / 1e6:.2f} MPa ({req / PSI:,.0f} psi)"
    cli = _normal(proc.stdout)
    pdf = _normal("\n".join(p.extract_text() for p in PdfReader(folder / "report.pdf").pages))
    for where, text in (("results.json", json.dumps(doc)), ("CLI", cli), ("PDF", pdf)):
        assert "not credited" in text, where
        assert f"transient surge of {surge}" in text, where
        assert static in text, where
    assert "FAIL" in cli and "scenario_2: not credited:" in cli
    summary = pdf[: pdf.index("2 Pressure margins")]
    assert "NOT CREDITED" in summary and "OVERALL VERDICT: FAIL" in summary
    # the shear table's static requirement for the method used is the same figure
    given = next(m for m in doc["shear_check"]["methods"] if m["selected"])
    assert given["regulator_pressure_needed_pa"] == pytest.approx(req, rel=1e-12)
    assert given["reaches_at_regulator"] is False
    margin = next(m for m in doc["pressure_margins"] if m["scenario"] == "scenario_2")
    assert margin["required_pressure_pa"] > margin["available_pressure_pa"]
    assert margin["minimum_regulator_pressure_pa"] >= req - 1.0


def test_page_one_states_the_research_option(edited) -> None:
    params_path = edited(
        {"Solver": {"credit_dynamic_shear": "yes"}, "DrillPipe": {"present": "no"}}
    )
    build = pipeline.build(params_path)
    ctx = build_context(build)
    assert ctx.research_options and "credit_dynamic_shear = yes" in ctx.research_options[0]
    off = dataclasses.replace(
        build,
        parameters=dataclasses.replace(
            build.parameters,
            solver=dataclasses.replace(build.parameters.solver, credit_dynamic_shear=False),
        ),
    )
    assert build_context(off).research_options == ()
