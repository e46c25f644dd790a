"""Steps and start states (bopreport.simulation.experiment, .state).

A one-step experiment is today's scenario, bit for bit. A close-open-close of the
thesis ram (scenario 1, free ram) on one accumulator bank: each step starts from the
state the last one left, and the bank between steps is the gas law's for the fluid
drawn, derived here from the workbook's bank (precharge, charge, bottles) with the
ideal-gas polytropic law or CoolProp, not with the tool's gas code.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from bopreport.errors import SimulationError
from bopreport.hydraulics.aeration import effective_bulk_modulus
from bopreport.parameters import Parameters
from bopreport.simulation.experiment import (
    Experiment,
    ExperimentResult,
    Stack,
    Step,
    StepsOverlap,
    run_experiment,
    scenario_experiment,
)
from bopreport.simulation.model import Model
from bopreport.simulation.results import Result
from bopreport.simulation.solver import simulate
from bopreport.simulation.state import State, mixed_pressure
from bopreport.workbook.validate import load_parameters
from tests.conftest import THESIS, make_edited

# Units, from their definitions (independent of the tool's constants)
PSI = 0.45359237 * 9.80665 / 0.0254**2  # lbf / in^2 [Pa]
GAL = 231.0 * 0.0254**3  # US gallon [m^3]
P_ATM = 101325.0  # the gauge reference of the workbook's pressures [Pa]
GAMMA = 1.4  # nitrogen as an ideal diatomic gas: cp / cv = 7/5

# The bank of the test workbook (Supply sheet edits below), as the test's own numbers
PRECHARGE, CHARGE = 1000.0 * PSI, 3000.0 * PSI  # gauge [Pa]
BOTTLE = 10.0 * GAL  # gas volume of one bottle [m^3]
T0 = 293.15  # precharge and charge temperature, 20 degC [K]
# The thesis ram (table 4-2): piston 0.3 m, stroke 0.5 m, one operator, no tail rod
STROKE = 0.5
SWEPT_CLOSE = math.pi / 4.0 * 0.3**2 * STROKE  # close chamber's swept volume [m^3]

CLOSE_OPEN_CLOSE = Experiment(
    [Step("shear ram", "close"), Step("shear ram", "open"), Step("shear ram", "close")],
    name="close-open-close",
)


def bank_workbook(folder: Path, bottles: int, gas_model: str) -> Parameters:
    """The thesis case fed from an accumulator bank instead of its ideal 1500 psi
    regulated supply (the regulator stays at 1500 psi, fed by the bank)."""
    supply = {
        "supply_mode": "accumulator",
        "accumulator_precharge_pressure": (PRECHARGE / PSI, "psi"),
        "accumulator_charge_pressure": (CHARGE / PSI, "psi"),
        "bottle_volume": (BOTTLE / GAL, "gal"),
        "bottle_count": bottles,
        "gas_model": gas_model,
        "precharge_temperature": (T0 - 273.15, "degC"),
    }
    path = make_edited(folder, {"Supply": supply}, name=f"bank_{bottles}_{gas_model}.xlsx")
    return load_parameters(path).parameters


def gas_law(bottles: int, gas_model: str, drawn: float) -> tuple[float, float]:
    """Gauge pressure [Pa] and temperature [K] of the bank after ``drawn`` [m^3] left it:
    precharged to PRECHARGE in N BOTTLE of gas at T0, pumped up isothermally (slowly)
    to CHARGE, then expanded adiabatically (reversibly: no time for heat exchange in a
    few seconds) by the fluid drawn."""
    V0 = bottles * BOTTLE
    p0, p1 = PRECHARGE + P_ATM, CHARGE + P_ATM
    if gas_model == "adiabatic":  # ideal gas: p V = m R T, p V^gamma const
        V1 = V0 * p0 / p1  # Boyle at T0
        V = V1 + drawn
        return p1 * (V1 / V) ** GAMMA - P_ATM, T0 * (V1 / V) ** (GAMMA - 1.0)
    from CoolProp.CoolProp import PropsSI  # real nitrogen, Span et al. (2000)

    mass = V0 * PropsSI("Dmass", "P", p0, "T", T0, "Nitrogen")
    V1 = mass / PropsSI("Dmass", "P", p1, "T", T0, "Nitrogen")
    s1 = PropsSI("Smass", "P", p1, "T", T0, "Nitrogen")
    rho = mass / (V1 + drawn)
    p = PropsSI("P", "Dmass", rho, "Smass", s1, "Nitrogen")
    return p - P_ATM, PropsSI("T", "Dmass", rho, "Smass", s1, "Nitrogen")


# The bank's pressure: the ideal law is evaluated in closed form by the tool too (only
# rounding differs: 1e-9 is a million times the double's 1e-16 and far below any
# physical meaning); the real gas is a monotone cubic fit of CoolProp within about 1e-6
# (tests/test_gas.py), so 1e-5 of the absolute pressure.
GAS_TOLERANCE = {"adiabatic": 1e-9, "real_adiabatic": 1e-5}
# 10 bottles: the bank falls below the 1500 psi set point after the close and runs down
# in the third step. 27 bottles (the surface example's bank): it stays above it.
CASES = [(10, "adiabatic"), (27, "adiabatic"), (10, "real_adiabatic")]


@pytest.fixture(scope="module")
def thesis() -> Parameters:
    return load_parameters(THESIS).parameters


@pytest.fixture(scope="module", params=CASES, ids=[f"{n}_{g}" for n, g in CASES])
def sequence(request, tmp_path_factory) -> tuple[int, str, Parameters, ExperimentResult]:
    bottles, gas_model = request.param
    params = bank_workbook(tmp_path_factory.mktemp("bank"), bottles, gas_model)
    return bottles, gas_model, params, run_experiment(params, CLOSE_OPEN_CLOSE)


def start_of(result: Result, name: str) -> pytest.approx:
    """The series' value at the step's start, to compare with a state: the output grid
    is the integrator's interpolant, which gives its initial state back to rounding."""
    return pytest.approx(float(result.series[name][0]), rel=1e-12, abs=1e-15)


def assert_same_result(a: Result, b: Result) -> None:
    """Every field equal, the arrays bit for bit; only the wall time may differ."""
    for f in dataclasses.fields(Result):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if f.name == "t":
            assert np.array_equal(x, y)
        elif f.name == "series":
            assert x.keys() == y.keys()
            for k in x:
                assert np.array_equal(x[k], y[k]), k
        elif f.name == "solver":
            assert {**x, "wall_time_s": 0} == {**y, "wall_time_s": 0}
        else:
            assert x == y, f.name


# ----------------------------------------------------------------- one-step experiments


@pytest.mark.parametrize("scenario", ["scenario_1", "scenario_2", "opening"])
def test_one_step_experiment_is_todays_scenario(thesis, scenario):
    today = simulate(thesis, scenario)  # from rest: the golden results pin this run
    ex = run_experiment(thesis, scenario_experiment(scenario))
    assert len(ex.steps) == 1 and ex.steps[0].start is None
    assert ex.steps[0].step.scenario.id == scenario
    assert_same_result(ex.steps[0].result, today)
    assert ex.end == today.end_state


# ----------------------------------------------------------------- close-open-close


def test_the_opening_starts_from_the_closed_state_and_the_bank_it_left(sequence):
    bottles, gas_model, _, ex = sequence
    close, opening, _ = ex.steps
    assert close.reached and opening.reached
    end = close.end
    assert opening.start is end
    r = opening.result
    # the ram where the close left it (at its closed stop), the chambers' pressures
    assert end.x >= STROKE * (1.0 - 1e-4)  # closed: within 1e-4 of the stroke
    assert end.x == start_of(r, "x") and end.v == start_of(r, "v")
    assert end.p_close_chamber == start_of(r, "p_close_chamber")
    assert end.p_open_chamber == start_of(r, "p_open_chamber")
    assert end.delivered == start_of(r, "V_delivered") and end.delivered == close.fluid_drawn
    # the bank before the opening is the gas law's for the fluid the close drew
    p, T = gas_law(bottles, gas_model, close.fluid_drawn)
    tol = GAS_TOLERANCE[gas_model]
    assert end.bank.fluid_drawn == close.fluid_drawn
    assert end.bank.gas_pressure + P_ATM == pytest.approx(p + P_ATM, rel=tol)
    assert r.series["p_bank"][0] + P_ATM == pytest.approx(p + P_ATM, rel=tol)
    assert end.bank.gas_temperature == pytest.approx(T, rel=tol)
    assert p < CHARGE and T < T0  # it did draw: the gas expanded and cooled
    # the close drew at least the close chamber's swept volume (continuity)
    assert close.fluid_drawn > SWEPT_CLOSE


def test_the_second_close_starts_from_the_opened_state_and_is_no_faster(sequence):
    bottles, gas_model, params, ex = sequence
    first, opening, second = ex.steps
    assert second.start is opening.end
    assert opening.end.x == start_of(second.result, "x") and opening.end.x <= STROKE * 1e-4
    assert second.result.series["p_bank"][0] < first.result.series["p_bank"][0]
    assert first.result.closed and second.result.closed
    assert second.result.closing_time >= first.result.closing_time
    # Sealing needs the close chamber at the seal pressure, which the bank can hold only
    # if its own pressure is above it (the regulator only reduces; the thesis close
    # line rises, so the static head takes some more). The second close draws at least
    # the swept volume, so by its end of stroke the bank is at most
    p_after, _ = gas_law(bottles, gas_model, opening.end.delivered + SWEPT_CLOSE)
    if p_after < first.result.seal_pressure:  # 10 bottles: the bank has run down
        assert bottles == 10
        assert not second.reached and ex.first_unmet == 2
    else:  # 27 bottles: the regulator holds its set point all through
        assert bottles == 27 and second.reached and ex.first_unmet is None
    # the bank stays above the set point all through with 27 bottles (derived)
    p_end, _ = gas_law(bottles, gas_model, ex.fluid_drawn)
    assert (p_end > params.supply.regulator_pressure) == (bottles == 27)


def test_fluid_drawn_is_the_sum_of_the_steps_and_the_integral_of_the_supply_flow(sequence):
    _, _, params, ex = sequence
    total = 0.0
    for i, step in enumerate(ex.steps):
        series = step.result.series
        before = 0.0 if i == 0 else ex.steps[i - 1].end.delivered
        assert before == start_of(step.result, "V_delivered")  # the bank's account goes on
        assert start_of(step.result, "V_chamber_in") == 0.0  # the chamber's is per step
        # the supply line's flow integrated over the step: the solver integrates the
        # same flow into V_src to its rtol (1e-4); the trapezoid on the output grid adds
        # about 1e-5 (measured): 10 x rtol
        flow = float(np.trapezoid(series["Q_supply"], step.result.t))
        assert flow == pytest.approx(step.fluid_drawn, rel=10 * params.solver.rtol)
        total += step.fluid_drawn
    assert ex.fluid_drawn == pytest.approx(total, rel=1e-12)
    assert ex.end.bank.fluid_drawn == pytest.approx(ex.fluid_drawn, rel=1e-12)
    assert ex.end_state.drawn == {"supply": ex.end.delivered}
    # each step is commanded when the one before reached its end on the timeline: the
    # close's seal, the opening's full open (each from its own command)
    first, opening, _ = ex.steps
    times = [s.command_time for s in ex.steps]
    assert times == [
        0.0,
        first.result.seal_time,
        first.result.seal_time + opening.result.closing_time,
    ]
    assert opening.result.termination == "opened"


def test_a_sequence_is_the_separate_runs_with_the_state_handed_on(sequence):
    _, _, params, ex = sequence
    opening = simulate(params, "opening", start=ex.steps[0].end)
    assert_same_result(opening, ex.steps[1].result)


# ----------------------------------------------------------------- the state record


def test_the_record_names_lines_physically_in_either_operation(sequence):
    _, _, params, ex = sequence
    end = ex.steps[0].end  # a closed state
    close = Model(params, "scenario_1", end)
    # the same operation again: the record's slots are the close's own, exactly
    assert State.from_model(close, close.y0) == end
    # an opening: its pressurised line b is the open line and carries flow toward the
    # open chamber, against the open line's nominal direction (chamber -> vent); its
    # return line c is the close line, flowing from the close chamber (against supply
    # -> chamber)
    opening = Model(params, "opening", end)
    y = opening.y0
    assert opening.state_names[opening.iQb] == "Q_b" and y[opening.iQb] == -end.Q_open
    assert y[opening.iQc] == -end.Q_close
    back = State.from_model(opening, y)
    for name in ("x", "v", "p_close_chamber", "p_open_chamber", "Q_close", "Q_open"):
        assert getattr(back, name) == getattr(end, name), name
    assert back.Q_supply == end.Q_supply and back.Q_vent == end.Q_vent
    assert back.delivered == end.delivered and back.bank == end.bank
    # the SPM valve switched: the supply line now meets the open line (node U), the
    # close line the vent line (node D), each node at the pressure of the fluid its
    # halves held
    assert end.p_spm_open < back.p_spm_open == back.p_spm_supply < end.p_spm_supply
    assert end.p_spm_vent < back.p_spm_close == back.p_spm_vent < end.p_spm_close


def test_a_start_state_must_fit_the_circuit(sequence, thesis):
    bottles, gas_model, params, ex = sequence
    end = ex.steps[0].end
    with pytest.raises(SimulationError, match="accumulator bank"):
        simulate(thesis, "opening", start=end)  # regulated: no bank
    if bottles == 10 and gas_model == "adiabatic":
        other = dataclasses.replace(
            params, supply=dataclasses.replace(params.supply, bottle_count=27)
        )
        with pytest.raises(SimulationError, match="another bank"):
            simulate(other, "opening", start=end)
        segmented = dataclasses.replace(
            params, solver=dataclasses.replace(params.solver, line_segments=4)
        )
        with pytest.raises(SimulationError, match="lumped line model"):
            simulate(segmented, "opening", start=end)


def test_steps_and_experiments_refuse_what_is_not_built():
    with pytest.raises(ValueError, match="not built"):
        Step("ram", "open", until="sealed")
    with pytest.raises(ValueError, match="only a close"):
        Step("ram", "open", drill_pipe=True)
    two = Experiment([Step("upper ram", "close"), Step("lower ram", "close")])
    with pytest.raises(ValueError, match="several functions"):
        run_experiment(load_parameters(THESIS).parameters, two)  # one Parameters, one function
    with pytest.raises(ValueError, match="at least one"):
        Experiment([])
    with pytest.raises(ValueError, match="'after', 'at' or 'with'"):
        Step("ram", "close", start="together")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="not a step before it"):
        Experiment([Step("ram", "close", reference="later"), Step("ram", "open", name="later")])
    with pytest.raises(ValueError, match="named 'a'"):
        Experiment([Step("ram", "close", name="a"), Step("ram", "open", name="a")])
    assert Step("ram", "close").until == "sealed" and Step("ram", "open").until == "opened"


# ----------------------------------------------------------------- the valve switch


def test_mixed_pressure_without_air_is_the_volume_weighted_mean():
    # constant beta: a node of volume V takes in V dp / beta as its pressure rises by
    # dp, so sum V_i (p' - p_i) / beta = 0
    beta = 1.83e9
    parts = ((0.49, 12.0e6), (0.20, 0.0), (0.05, -0.05e6))
    mean = sum(V * p for V, p in parts) / sum(V for V, _ in parts)
    assert mixed_pressure(parts, beta, 0.0) == pytest.approx(mean, rel=1e-11)
    assert mixed_pressure(((0.3, 5.0e6), (0.4, 5.0e6)), beta, 0.0) == 5.0e6


@pytest.mark.parametrize("air", [1e-3, 1e-2])
def test_mixed_pressure_with_air_holds_the_fluid(air):
    # each volume takes in V_i int_{p_i}^{p'} dp / beta_eff (the model's node law
    # dp/dt = beta_eff / V q); the node keeps the fluid: the sum is zero
    beta = 1.83e9
    parts = ((0.49, 10.3e6), (0.49, -0.05e6), (0.01, 0.2e6))
    pm = mixed_pressure(parts, beta, air)

    def inv(p: float) -> float:
        return 1.0 / effective_bulk_modulus(p, beta, air)[0]

    taken = sum(V * quad(inv, p, pm, epsabs=0.0, epsrel=1e-12, limit=200)[0] for V, p in parts)
    # The closed-form G of the mixing regularises P near vacuum as beta_eff does (P ->
    # (P + sqrt(P^2 + eps^2)) / 2, eps = 1 kPa), which leaves dG/dp short of 1/beta_eff
    # by about eps^2 / (4 P^2): over p > P_min that is at most, per unit volume,
    # eps^2 / (4 beta P_min) + eps^2 c / (12 P_min^3), c = air x P_atm
    eps, P_min, c = 1.0e3, -0.05e6 + P_ATM, air * P_ATM
    bound = sum(V for V, _ in parts) * (eps**2 / (4 * beta * P_min) + eps**2 * c / (12 * P_min**3))
    assert abs(taken) <= bound
    # air is compliant at low pressure: the vented halves take in more than
    # constant-modulus liquid would, so the node ends lower
    assert pm < mixed_pressure(parts, beta, 0.0)


# ----------------------------------------------------------------- functions on one bank


def test_a_second_function_starts_at_rest_on_the_bank_the_first_left(tmp_path):
    """Two rams on one accumulator bank: the second is commanded when the first has
    sealed, at rest (open, lines vented) on the bank after the first's draw, whose
    pressure is the gas law's for that fluid (derived here)."""
    params = bank_workbook(tmp_path, 27, "adiabatic")
    stack = Stack({"upper": params, "lower": params}, {"upper": "b", "lower": "b"})
    ex = run_experiment(stack, Experiment([Step("upper"), Step("lower", delay=2.0)]))
    upper, lower = ex.steps
    assert upper.reached and lower.reached
    assert lower.command_time == upper.result.seal_time + 2.0
    assert lower.drawn_before == upper.end.delivered == upper.fluid_drawn
    start = lower.start
    # at rest: open (on its open stop, which yields a few micrometres under the rest
    # load), still, both chambers vented to the reservoir
    assert start is not None and abs(start.x) < 1e-5 and start.v == 0.0
    assert start.p_close_chamber == 0.0 and start.p_open_chamber == 0.0
    p, _ = gas_law(27, "adiabatic", upper.fluid_drawn)
    assert start.bank.gas_pressure + P_ATM == pytest.approx(p + P_ATM, rel=1e-9)
    assert lower.result.series["p_bank"][0] + P_ATM == pytest.approx(p + P_ATM, rel=1e-9)
    # the same ram from a lower bank is no faster; the bank's account goes on
    assert lower.result.closing_time >= upper.result.closing_time
    assert ex.end_state.drawn == {"b": lower.end.delivered}
    assert ex.fluid_drawn == pytest.approx(upper.fluid_drawn + lower.fluid_drawn, rel=1e-12)
    assert ex.duration == lower.end_time == lower.command_time + lower.result.seal_time


def test_a_step_that_would_overlap_is_refused_before_it_runs(tmp_path):
    params = bank_workbook(tmp_path, 27, "adiabatic")
    stack = Stack({"upper": params, "lower": params}, {"upper": "b", "lower": "b"})
    # "at" 1 s: the upper ram seals after about 5 s (its first step), so they overlap
    with pytest.raises(StepsOverlap) as caught:
        run_experiment(stack, Experiment([Step("upper"), Step("lower", start="at", delay=1.0)]))
    assert caught.value.index == 1 and caught.value.start == 1.0 and caught.value.busy > 1.0


def test_one_bank_described_two_ways_is_refused(thesis, tmp_path):
    banked = bank_workbook(tmp_path, 27, "adiabatic")
    with pytest.raises(ValueError, match="described two ways"):
        Stack({"a": thesis, "b": banked}, {"a": "bank", "b": "bank"})
    with pytest.raises(ValueError, match="no bank"):
        Stack({"a": thesis}, {})


# ----------------------------------------------------------------- steps that move together

# Times of the coupled run against a run alone: the same model and tolerances on a
# larger system, so the adaptive steps differ and the event times differ by the
# integration error, which LSODA's rtol 1e-4 bounds loosely (5e-4 s on a 5 s close);
# measured 3e-8 to 2e-6 of the time on these cases: 1e-5
TOGETHER = 1e-5


def test_two_rams_together_on_2n_bottles_are_one_ram_alone_on_n(tmp_path):
    """The bank's state is intensive: two identical rams, each on its own lines, drawing
    together from 2N bottles see the pressure of one ram alone on N (each bottle gives
    the same share). So they close and seal as one ram alone on N bottles, and each draws
    what that ram draws."""
    alone_n = bank_workbook(tmp_path, 10, "adiabatic")
    double = bank_workbook(tmp_path, 20, "adiabatic")
    alone = run_experiment(alone_n, Experiment([Step("ram")])).steps[0]
    stack = Stack({"upper": double, "lower": double}, {"upper": "b", "lower": "b"})
    ex = run_experiment(stack, Experiment([Step("upper"), Step("lower", start="with")]))
    for s in ex.steps:
        assert s.command_time == 0.0 and s.reached
        assert s.result.closing_time == pytest.approx(alone.result.closing_time, rel=TOGETHER)
        assert s.result.seal_time == pytest.approx(alone.result.seal_time, rel=TOGETHER)
    upper, lower = ex.steps
    assert upper.fluid_drawn == pytest.approx(lower.fluid_drawn, rel=1e-9)  # symmetric
    # the bank's account holds both draws; each drew what the ram alone drew by its seal
    assert ex.end_state.drawn["b"] == pytest.approx(upper.fluid_drawn + lower.fluid_drawn)
    p_end, _ = gas_law(20, "adiabatic", ex.end_state.drawn["b"])
    assert ex.end.bank.gas_pressure + P_ATM == pytest.approx(p_end + P_ATM, rel=1e-9)


def test_rams_together_on_an_ideal_source_are_each_a_ram_alone(thesis):
    """The thesis supply is a regulated source that holds its set point at any flow and
    the stack names no shared conduit: nothing couples them."""
    alone = simulate(thesis, "scenario_1")
    stack = Stack({"a": thesis, "b": thesis}, {"a": "hpu", "b": "hpu"})
    ex = run_experiment(stack, Experiment([Step("a"), Step("b", start="with", delay=0.5)]))
    b = ex.steps[1]
    assert b.command_time == 0.5
    for s in ex.steps:
        assert s.result.seal_time == pytest.approx(alone.seal_time, rel=TOGETHER)
        assert s.result.closing_time == pytest.approx(alone.closing_time, rel=TOGETHER)


@pytest.mark.slow  # runs several simulations or reads workbooks
def test_rams_together_on_one_bank_slow_each_other(tmp_path):
    """Two rams on one bank of N bottles are one ram on N/2 (the intensive state): later
    than one ram alone on N, whose bank falls half as fast."""
    bank = bank_workbook(tmp_path, 10, "adiabatic")
    half = bank_workbook(tmp_path, 5, "adiabatic")
    alone = run_experiment(bank, Experiment([Step("ram")])).steps[0].result
    on_half = run_experiment(half, Experiment([Step("ram")])).steps[0].result
    stack = Stack({"a": bank, "b": bank}, {"a": "b", "b": "b"})
    ex = run_experiment(stack, Experiment([Step("a"), Step("b", start="with")]))
    for s in ex.steps:
        assert s.result.closing_time > alone.closing_time
        assert s.result.closing_time == pytest.approx(on_half.closing_time, rel=TOGETHER)
        assert (s.result.seal_time is None) == (on_half.seal_time is None)


def test_a_function_cannot_move_twice_at_once(thesis):
    stack = Stack({"a": thesis}, {"a": "hpu"})
    with pytest.raises(ValueError, match="twice at once"):
        run_experiment(stack, Experiment([Step("a"), Step("a", "close", start="with")]))


def test_steps_with_delays_out_of_order_keep_their_own_results(tmp_path):
    """Steps "with" the first, listed with the later command first: each step's result
    is its own (the one commanded at 1 s has times from its own command, and its start
    bank is the one the first step had drawn by then: lower than at charge)."""
    bank = bank_workbook(tmp_path, 27, "adiabatic")
    stack = Stack({f: bank for f in "abc"}, {f: "b" for f in "abc"})
    ex = run_experiment(
        stack,
        Experiment(
            [
                Step("a", name="a"),
                Step("b", start="with", reference="a", delay=1.0),
                Step("c", start="with", reference="a", delay=0.0),
            ]
        ),
    )
    a, b, c = ex.steps
    assert (a.step.function, b.step.function, c.step.function) == ("a", "b", "c")
    assert (a.command_time, b.command_time, c.command_time) == (0.0, 1.0, 0.0)
    assert a.drawn_before == c.drawn_before == 0.0  # commanded at once on the full bank
    assert b.drawn_before > 0.0  # a and c had drawn for 1 s
    p0, _ = gas_law(27, "adiabatic", 0.0)
    assert b.result.series["p_bank"][0] < p0 - 1.0
    # a and c are the same ram commanded together on the same bank: the same times
    assert a.result.seal_time == pytest.approx(c.result.seal_time, rel=1e-9)


# ----------------------------------------------------------------- the coupled run's workings


@pytest.mark.slow  # runs several simulations or reads workbooks
def test_a_member_commanded_later_joins_the_bank_as_the_others_left_it(tmp_path):
    """One bank, one account: a member commanded d seconds after its group's lead starts
    from the fluid the bank has delivered by then (the lead's account at its own t = d),
    at the gas law's pressure for it, at rest (no start state) or from its last state;
    every member ends with the same account, which is what the bank held before the group
    plus each member's own draw (conservation of the fluid)."""
    params = bank_workbook(tmp_path, 27, "adiabatic")
    stack = Stack({f: params for f in ("upper", "middle", "lower")}, dict.fromkeys(
        ("upper", "middle", "lower"), "b"))  # fmt: skip
    ex = run_experiment(stack, Experiment([
        Step("upper"),
        Step("middle", start="with", delay=1.0),  # at rest, on the bank the upper drew on
        Step("lower"),
        Step("upper", "open"),
        Step("lower", "open", start="with", delay=0.5),  # from its closed state
    ]))  # fmt: skip
    groups = [(ex.steps[0], ex.steps[1]), (ex.steps[3], ex.steps[4])]
    for lead, late in groups:
        d = late.command_time - lead.command_time
        assert d > 0.0
        lead_V = lead.result.series["V_delivered"]
        at_join = float(np.interp(d, lead.result.t, lead_V))
        assert lead_V[-1] > at_join > lead_V[0]  # the lead drew before the late one came
        assert late.result.series["V_delivered"][0] == pytest.approx(at_join, rel=1e-9)
        assert late.drawn_before == pytest.approx(at_join, rel=1e-9)  # before *its* step
        p, _ = gas_law(27, "adiabatic", at_join)
        assert late.result.series["p_bank"][0] + P_ATM == pytest.approx(p + P_ATM, rel=1e-9)
        # one account, and what went into it is what each drew
        assert late.end.delivered == pytest.approx(lead.end.delivered, rel=1e-9)
        assert lead.end.delivered == pytest.approx(
            lead.drawn_before + lead.fluid_drawn + late.fluid_drawn, rel=1e-6
        )
    assert ex.steps[4].start is not None and ex.steps[1].start is None


def test_a_ram_beside_one_that_stalls_closes_as_alone_tail_included(thesis):
    """On a regulated source nothing couples the members: a close commanded with a shear
    that stalls on the pipe (the thesis case at 1500 psi, scenario 2) seals as it would
    alone, and its run has the settling tail a run alone has after its seal (the stall
    comes first, so the group ends at the seal); the group is commanded after an earlier
    step, so the tail is counted from the group's command, not from the first step's."""
    alone = simulate(thesis, "scenario_1")
    stalls = simulate(thesis, "scenario_2")
    assert stalls.stalled and stalls.event_time("stalled") < alone.seal_time  # the premise
    stack = Stack(dict.fromkeys("abc", thesis), dict.fromkeys("abc", "hpu"))
    ex = run_experiment(stack, Experiment([
        Step("a"), Step("b"), Step("c", drill_pipe=True, start="with"),
    ]))  # fmt: skip
    _, b, c = ex.steps
    assert b.command_time == c.command_time > 0.0
    assert b.result.seal_time == pytest.approx(alone.seal_time, rel=TOGETHER)
    assert b.duration == pytest.approx(alone.t[-1], rel=TOGETHER)
    assert c.result.stalled and not c.reached
    assert c.result.event_time("stalled") == pytest.approx(
        stalls.event_time("stalled"), rel=TOGETHER
    )


def test_rams_together_that_all_stall_end_at_the_stall_as_alone(thesis):
    """A run alone that stalls has no settling tail (there is no seal to settle): two
    shears on a regulated source that both stall end at the stall, as each alone."""
    stalls = simulate(thesis, "scenario_2")
    stack = Stack(dict.fromkeys("ab", thesis), dict.fromkeys("ab", "hpu"))
    ex = run_experiment(stack, Experiment([
        Step("a", drill_pipe=True), Step("b", drill_pipe=True, start="with"),
    ]))  # fmt: skip
    for s in ex.steps:
        assert s.result.stalled and not s.reached
        assert s.duration == pytest.approx(stalls.t[-1], rel=TOGETHER)
        assert s.duration == pytest.approx(s.result.event_time("stalled"), rel=TOGETHER)


def test_the_coupled_jacobian_is_the_derivative_of_the_coupled_rhs(tmp_path, monkeypatch):
    """The Jacobian the coupled run hands the integrator, against central differences of
    its right-hand side at a state mid-close of two rams on one bank: the bank's rows
    (each member's account moves with every member's supply flow) and each member's own
    draw row included. Step and tolerance as tests/test_model.py's check of Model.jac."""
    from bopreport.simulation import network

    params = bank_workbook(tmp_path, 10, "adiabatic")
    seen: list = []
    real = network.solve_ivp

    def spy(fun, span, y0, **kw):
        sol = real(fun, span, y0, **kw)
        seen.append((fun, kw["jac"], span[0], sol))
        return sol

    monkeypatch.setattr(network, "solve_ivp", spy)
    stack = Stack({"a": params, "b": params}, {"a": "b", "b": "b"})
    run_experiment(stack, Experiment([Step("a"), Step("b", start="with", delay=0.3)]))
    fun, jac, t0, sol = seen[1]  # both members in the state
    model = Model(params, "scenario_1")
    sc = model.scales()
    scales = np.concatenate([sc, [sc[model.iVs]], sc, [sc[model.iVs]]])
    t = 0.5 * (t0 + sol.t[-1])
    y = sol.sol(t)
    assert len(y) == len(scales)
    Ja = jac(t, y)
    Jf = np.empty_like(Ja)
    for j in range(len(y)):
        h = 1e-5 * max(abs(y[j]), scales[j])
        if j % (model.n + 1) == 0:  # x: resolve the stop's quadratic onset
            h = min(h, 1e-3 * model.stop_delta)
        yp, ym = y.copy(), y.copy()
        yp[j] += h
        ym[j] -= h
        Jf[:, j] = (fun(t, yp) - fun(t, ym)) / (2 * h)
    tol = 1e-4 * np.abs(Jf) + 1e-7 * np.max(np.abs(Jf), axis=1, keepdims=True)
    bad = np.abs(Ja - Jf) > tol
    assert not bad.any(), f"J{tuple(np.argwhere(bad)[0])}: {Ja[bad][0]:.6g} vs fd {Jf[bad][0]:.6g}"
    # the bank's rows move with both members' supply flows
    for k in (model.iVs, model.n + 1 + model.iVs):
        assert Jf[k, model.iQa] != 0.0 and Jf[k, model.n + 1 + model.iQa] != 0.0


# ----------------------------------------------------------------- the timeline of steps


def test_a_step_after_a_named_step_is_commanded_at_that_steps_end(thesis):
    """On a regulated source every close from rest is the same close (nothing is drawn
    down): a step "after" step 1, not after the step above it, is commanded at step 1's
    end plus its delay; a chain of steps "with" each other adds each delay to its own
    reference's command."""
    alone = simulate(thesis, "scenario_1")
    stack = Stack(dict.fromkeys("abcde", thesis), dict.fromkeys("abcde", "hpu"))
    ex = run_experiment(stack, Experiment([
        Step("a", name="1"),
        Step("b"),  # after 1: its end is the latest
        Step("c", reference="1", delay=20.0),  # after 1, 20 s on: clear of b's end
        Step("d", start="with", delay=0.5),  # with c
        Step("e", start="with", delay=0.25),  # with d
    ]))  # fmt: skip
    a, b, c, d, e = ex.steps
    assert a.end_time == pytest.approx(alone.seal_time, rel=1e-12)
    assert b.end_time == pytest.approx(2.0 * alone.seal_time, rel=1e-12)
    assert c.command_time == pytest.approx(a.end_time + 20.0, rel=1e-12)
    assert d.command_time == pytest.approx(c.command_time + 0.5, rel=1e-12)
    assert e.command_time == pytest.approx(d.command_time + 0.25, rel=1e-12)
    assert all(s.reached for s in ex.steps)


def test_a_step_between_two_ends_overlaps_the_later_one(thesis):
    """A step "at" a time after the first step's end but before the second's overlaps
    the second: refused, the busy time the later end (two closes from rest, one after
    the other, on a regulated source: twice the close alone)."""
    alone = simulate(thesis, "scenario_1")
    stack = Stack(dict.fromkeys("abc", thesis), dict.fromkeys("abc", "hpu"))
    at = 1.5 * alone.seal_time
    with pytest.raises(StepsOverlap) as caught:
        run_experiment(stack, Experiment([Step("a"), Step("b"), Step("c", start="at", delay=at)]))
    assert caught.value.index == 2 and caught.value.start == at
    assert caught.value.busy == pytest.approx(2.0 * alone.seal_time, rel=1e-12)


def test_a_step_with_one_that_has_ended_is_refused(thesis):
    stack = Stack(dict.fromkeys("abc", thesis), dict.fromkeys("abc", "hpu"))
    with pytest.raises(ValueError, match="already ended"):
        run_experiment(stack, Experiment([
            Step("a", name="1"), Step("b"), Step("c", start="with", reference="1"),
        ]))  # fmt: skip


def test_steps_together_run_until_the_latest_of_their_horizons(thesis):
    """Each step's horizon counts from its own command: a step commanded 3 s after its
    group's lead with a horizon of 6 s may run to 9 s after the lead, so it seals as a
    close alone does (about 5 s after its command), though the lead's own horizon ends
    at 6 s."""
    alone = simulate(thesis, "scenario_1")
    assert 3.0 < alone.seal_time < 6.0  # the premise: cut at 3 s into its run otherwise
    stack = Stack(dict.fromkeys("ab", thesis), dict.fromkeys("ab", "hpu"))
    ex = run_experiment(stack, Experiment([
        Step("a", horizon=6.0), Step("b", start="with", delay=3.0, horizon=6.0),
    ]))  # fmt: skip
    late = ex.steps[1]
    assert late.reached
    assert late.result.seal_time == pytest.approx(alone.seal_time, rel=TOGETHER)
