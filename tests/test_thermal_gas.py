"""The thermal time-constant gas law (Pourmovahed and Otis 1990; bopreport.hydraulics.gas
``thermal``): the bank's gas temperature a state of the model, handed on between steps.

Expected values come from the ideal-gas laws written here: the bank precharged to p0 in
V0 and pumped up isothermally to p1 (V1 = V0 p0 / p1, absolute), then the fluid drawn
V_d expanding the gas to V = V1 + V_d: isothermal p1 V1 / V, adiabatic p1 (V1 / V)^gamma,
and at fixed volume the temperature's relaxation T_wall + (T - T_wall) exp(-t / tau).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bopreport.parameters import Parameters
from bopreport.simulation.experiment import Experiment, Step, run_experiment
from bopreport.simulation.model import Model
from bopreport.simulation.scenarios import OPENING, SCENARIO_1
from bopreport.simulation.segmented import SegmentedModel
from bopreport.simulation.solver import simulate
from bopreport.workbook.validate import load_workbook
from tests.conftest import make_edited
from tests.simcases import accumulator_supply, thesis_case
from tests.test_model import fd_jacobian, random_states

PSI = 0.45359237 * 9.80665 / 0.0254**2  # lbf / in^2 [Pa]
P_ATM = 101325.0  # the gauge reference [Pa]
GAMMA = 1.4  # nitrogen as an ideal diatomic gas [-]
BOTTLES, BOTTLE = 4, 0.05  # a small bank, so that one close draws it down visibly [m^3]
PRECHARGE, CHARGE = 1000.0 * PSI, 3000.0 * PSI  # gauge [Pa]
V0 = BOTTLES * BOTTLE
P1 = CHARGE + P_ATM
V1 = V0 * (PRECHARGE + P_ATM) / P1  # gas volume at charge (isothermal pump-up) [m^3]


def case(gas_model: str, tau: float | None = None, **supply) -> Parameters:
    """The thesis ram on the small bank, the regulator at the charge (the ram sees the
    bank's pressure)."""
    sup = accumulator_supply(BOTTLES, BOTTLE, PRECHARGE, CHARGE, CHARGE, gas_model)
    sup = dataclasses.replace(sup, gas_time_constant=tau, **supply)
    return thesis_case(supply=sup)


def isothermal(drawn: float) -> float:
    return P1 * V1 / (V1 + drawn) - P_ATM


def adiabatic(drawn: float) -> float:
    return P1 * (V1 / (V1 + drawn)) ** GAMMA - P_ATM


# ---------------------------------------------------------------- (a) the two limits
@pytest.mark.parametrize(
    ("tau", "limit", "law"), [(1e-6, "isothermal", isothermal), (1e6, "adiabatic", adiabatic)]
)
def test_limits_of_the_time_constant(tau, limit, law):
    """tau -> 0: the isothermal run; tau -> infinity: the adiabatic one, to 1e-4 of the
    closing time and of the bank pressure after the close (the integrator's rtol is
    1e-6; the tau error is O(tau / t_close) and O(t_close / tau), ~1e-6 here)."""
    ref = simulate(case(limit), SCENARIO_1)
    run = simulate(case("thermal", tau), SCENARIO_1)
    assert run.closed and ref.closed
    assert run.closing_time == pytest.approx(ref.closing_time, rel=1e-4)
    p_run = run.end_state.bank.gas_pressure
    assert p_run == pytest.approx(ref.end_state.bank.gas_pressure, rel=1e-4)
    # and the gas law itself, at the fluid the run drew
    assert p_run == pytest.approx(law(run.end_state.delivered), rel=1e-4)
    # the two limits are far apart, so 1e-4 tells them apart
    drawn = run.end_state.delivered
    assert abs(isothermal(drawn) - adiabatic(drawn)) > 0.1 * isothermal(drawn)


def test_a_finite_time_constant_lies_between_the_limits():
    run = simulate(case("thermal", 2.0), SCENARIO_1)
    drawn = run.end_state.delivered
    assert adiabatic(drawn) < run.end_state.bank.gas_pressure < isothermal(drawn)
    iso = simulate(case("isothermal"), SCENARIO_1)
    adi = simulate(case("adiabatic"), SCENARIO_1)
    assert iso.closing_time < run.closing_time < adi.closing_time


# ---------------------------------------------------------------- (b) relaxation
def test_temperature_relaxes_exponentially_at_fixed_volume():
    """With no flow, dT/dt = (T_wall - T) / tau: T_wall + (T0 - T_wall) exp(-t / tau)."""
    tau = 7.0
    model = Model(case("thermal", tau), SCENARIO_1)
    bank = model.bank
    T_wall = model.params.fluid.temperature  # the charge temperature (no precharge one)
    T0, drawn = T_wall - 40.0, 0.02

    def rate(t, y):
        return [bank.temperature_rate(y[0], drawn, 0.0)[0]]

    t = np.linspace(0.0, 5.0 * tau, 11)
    sol = solve_ivp(rate, (0.0, t[-1]), [T0], t_eval=t, rtol=1e-10, atol=1e-10)
    exact = T_wall + (T0 - T_wall) * np.exp(-t / tau)
    assert np.max(np.abs(sol.y[0] - exact)) < 1e-6
    for tk, Tk in zip(t, exact, strict=True):
        assert bank.relaxed(T0, tk) == pytest.approx(Tk, rel=1e-12)
    # the pressure at fixed volume follows T: p_abs proportional to T (ideal gas)
    p_abs = bank.pressure_at(drawn, T0)[0] + P_ATM
    assert p_abs == pytest.approx(P1 * V1 / (V1 + drawn) * T0 / T_wall, rel=1e-12)


# ---------------------------------------------------------------- (c) between steps
@pytest.mark.parametrize(("wait", "limit"), [(10.0, isothermal), (1e-3, adiabatic)])
def test_the_wait_between_steps_relaxes_the_gas(wait, limit):
    """A fast close (adiabatic: tau = 1e6 s), then an opening commanded ``wait`` x tau
    after the close's run ended: after 10 tau the bank is at the isothermal pressure for
    the fluid drawn, after 1e-3 tau still at the adiabatic one. The gap left is the
    part of the isothermal-adiabatic difference not yet relaxed, exp(-wait) (10 tau) or
    1 - exp(-wait) (1e-3 tau), bounded here by twice that."""
    tau = 1e6
    params = case("thermal", tau)
    close = simulate(params, SCENARIO_1)
    delay = wait * tau + close.t[-1] - close.seal_time  # from the close's run end
    exp = Experiment([Step("ram", "close"), Step("ram", "open", delay=delay)])
    res = run_experiment(params, exp)
    second = res.steps[1]
    drawn = second.start.delivered
    assert drawn == pytest.approx(res.steps[0].end.delivered, rel=1e-15)
    gap = abs(isothermal(drawn) - adiabatic(drawn))
    left = math.exp(-wait) if limit is isothermal else 1.0 - math.exp(-wait)
    p_start = second.start.bank.gas_pressure
    assert abs(p_start - limit(drawn)) < 2.0 * left * gap + 1e-6 * gap
    # the opening's model starts there: its first bank pressure is the start state's
    assert float(second.result.series["p_bank"][0]) == pytest.approx(p_start, rel=1e-12)


def test_steps_that_move_together_refuse_the_thermal_law():
    params = case("thermal", 5.0)
    from bopreport.simulation.experiment import Stack

    stack = Stack({"a": params, "b": params}, {"a": "bank", "b": "bank"})
    exp = Experiment([Step("a", "close"), Step("b", "close", start="with")])
    with pytest.raises(ValueError, match="thermal gas law"):
        run_experiment(stack, exp)


# ---------------------------------------------------------------- (d) energy
def test_adiabatic_expansion_keeps_T_V_gamma_minus_1():
    """No time for heat (tau = 1e6 s over a close of seconds): T V^(gamma - 1) is the
    charge's T_wall V1^(gamma - 1) along the run, to 1e-6 (rtol of the integrator)."""
    run = simulate(case("thermal", 1e6), SCENARIO_1)
    T = run.series["T_gas"]
    V = V1 + run.series["V_delivered"]
    T_wall = thesis_case().fluid.temperature
    invariant = T * V ** (GAMMA - 1.0) / (T_wall * V1 ** (GAMMA - 1.0))
    assert np.max(np.abs(invariant - 1.0)) < 1e-5
    assert T[-1] < T_wall - 20.0  # the gas did cool: the invariant is not trivially met


# ---------------------------------------------------------------- (e) Jacobian
JACOBIAN_CASES = {
    "close": (case("thermal", 3.0), SCENARIO_1, Model),
    "open": (case("thermal", 3.0), OPENING, Model),
    "regulator_cv": (
        case("thermal", 3.0, regulator_pressure=1500 * PSI, regulator_cv=20.0),
        SCENARIO_1,
        Model,
    ),
    "segmented": (case("thermal", 3.0), SCENARIO_1, SegmentedModel),
}


@pytest.mark.parametrize("name", list(JACOBIAN_CASES))
def test_jacobian_matches_central_differences(name):
    params, scenario, kind = JACOBIAN_CASES[name]
    model = kind(params, scenario) if kind is Model else kind(params, scenario, 3)
    assert model.state_names.count("T_gas") == 1
    rng = np.random.default_rng(2024)
    T_wall = params.fluid.temperature
    for k, y in enumerate(random_states(model, rng, 12)):
        y[model.iT] = rng.uniform(0.7, 1.05) * T_wall
        if k % 5 == 4:  # an emptied bank: the gas beyond V0, its pressure collapsing
            y[model.iVs] = V0 - V1 + rng.uniform(0.1, 0.9) * model.bank._dv_exhaust
        for t in (0.1 * model.t_ramp, 5.0):
            Ja = model.jac(t, y)
            Jf = fd_jacobian(model, t, y)
            tol = 1e-4 * np.abs(Jf) + 1e-7 * np.max(np.abs(Jf), axis=1, keepdims=True)
            bad = np.abs(Ja - Jf) > tol
            assert not bad.any(), (
                f"{name}: J[{np.argwhere(bad)[0]}] analytic {Ja[bad][0]:.6g} vs fd {Jf[bad][0]:.6g}"
            )
            # the temperature column is not empty: the lines see the bank's temperature
            assert np.any(Ja[:, model.iT][np.arange(model.n) != model.iT] != 0.0)


def test_other_gas_laws_keep_their_state_layout():
    for law in ("isothermal", "adiabatic", "real", "real_adiabatic"):
        model = Model(case(law), SCENARIO_1)
        assert model.iT == -1 and "T_gas" not in model.state_names
        regulated = Model(thesis_case(), SCENARIO_1)
        assert model.state_names == regulated.state_names


# ---------------------------------------------------------------- (f) the workbook
SUPPLY = {
    "supply_mode": "accumulator",
    "accumulator_precharge_pressure": (1000, "psi"),
    "accumulator_charge_pressure": (3000, "psi"),
    "bottle_volume": (10, "gal"),
    "bottle_count": 10,
    "gas_model": "thermal",
}


def _with_time_constant(value):
    def add(wb):
        ws = wb["Supply"]
        row = ws.max_row + 1
        ws.cell(row, 1).value = "gas_time_constant"
        ws.cell(row, 2).value = value
        ws.cell(row, 3).value = "s"

    return add


def test_workbook_refuses_the_thermal_law_without_its_time_constant(tmp_path: Path):
    path = make_edited(tmp_path, {"Supply": SUPPLY}, fn=_with_time_constant(None))
    loaded = load_workbook(path)
    assert not loaded.ok and loaded.parameters is None
    errors = [(i.sheet, i.cell) for i in loaded.errors]
    assert errors == [("Supply", "B26")]  # the row added after the template's 25
    assert "gas_time_constant is required when" in loaded.errors[0].message
    assert "gas_model is thermal" in loaded.errors[0].message


def test_workbook_with_the_time_constant_loads_it(tmp_path: Path):
    path = make_edited(tmp_path, {"Supply": SUPPLY}, fn=_with_time_constant(12.5))
    loaded = load_workbook(path)
    assert loaded.ok, [str(i) for i in loaded.errors]
    sup = loaded.parameters.supply
    assert sup.gas_model == "thermal" and sup.gas_time_constant == 12.5


def test_the_model_refuses_the_thermal_law_without_its_time_constant():
    with pytest.raises(ValueError, match="gas_time_constant"):
        Model(case("thermal", None), SCENARIO_1)
