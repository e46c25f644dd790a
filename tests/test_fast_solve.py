"""The studies' integration loop (simulation.stepper) against scipy's solve_ivp.

Invariant: stepper.integrate drives the same scipy OdeSolver and handles events as
solve_ivp does, so the steps, the event times, the end state and the counters must be
equal bit for bit; only the intermediate states are not kept. Checked on a small ODE
with every event kind (terminal or not, each direction), and on every scenario of the
three shipped examples through the lean solve, against the same lean solve with
solve_ivp put back.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bopreport.simulation import solver, stepper
from bopreport.simulation.scenarios import SCENARIOS
from bopreport.simulation.solver import simulate_times
from bopreport.workbook.validate import load_parameters
from tests.simcases import times_summary as _summary

EXAMPLES = Path(__file__).resolve().parents[1] / "input_sheets"


def _event(fun, terminal, direction):
    fun.terminal, fun.direction = terminal, direction
    return fun


def _events():
    # a damped oscillator: x crosses zero both ways, several times
    return [
        _event(lambda t, y: y[0], False, 0.0),  # every crossing
        _event(lambda t, y: y[0] - 0.2, False, -1.0),  # falling through 0.2
        _event(lambda t, y: y[1] - 0.5, False, 1.0),  # rising through v = 0.5
        _event(lambda t, y: t - 7.3, True, 1.0),  # stop at t = 7.3
    ]


def _oscillator(t, y):
    return np.array([y[1], -4.0 * y[0] - 0.3 * y[1]])


def _jac(t, y):
    return np.array([[0.0, 1.0], [-4.0, -0.3]])


@pytest.mark.parametrize("method", ["LSODA", "BDF", "Radau"])
@pytest.mark.parametrize("dense", [False, True])
def test_integrate_equals_solve_ivp_bit_for_bit(method: str, dense: bool) -> None:
    y0 = np.array([1.0, 0.0])
    kw = {"method": method, "jac": _jac, "rtol": 1e-6, "atol": np.array([1e-9, 1e-9])}
    ref = solve_ivp(_oscillator, (0.0, 20.0), y0, events=_events(), dense_output=dense, **kw)
    got = stepper.integrate(
        _oscillator, (0.0, 20.0), y0, events=_events(), dense_output=dense, **kw
    )
    assert ref.status == got.status == 1  # the terminal event at t = 7.3
    assert list(ref.t) == got.t
    assert np.array_equal(ref.y[:, -1], got.y[:, -1])
    assert len(ref.t_events) == len(got.t_events) == 4
    for a, b in zip(ref.t_events, got.t_events, strict=True):
        assert list(a) == list(b)
    assert len(got.t_events[0]) >= 4  # several crossings both ways: the test has teeth
    assert (ref.nfev, ref.njev, ref.nlu) == (got.nfev, got.njev, got.nlu)
    assert ref.message == got.message
    if dense:
        tt = np.linspace(0.0, float(ref.t[-1]), 37)
        assert np.array_equal(ref.sol(tt), got.sol(tt))
    else:
        assert got.sol is None


def test_integrate_without_events_reaches_the_end() -> None:
    y0 = np.array([1.0, 0.0])
    kw = {"method": "LSODA", "jac": _jac, "rtol": 1e-6, "atol": np.array([1e-9, 1e-9])}
    ref = solve_ivp(_oscillator, (0.0, 3.0), y0, **kw)
    got = stepper.integrate(_oscillator, (0.0, 3.0), y0, events=None, dense_output=False, **kw)
    assert ref.status == got.status == 0
    assert list(ref.t) == got.t and np.array_equal(ref.y[:, -1], got.y[:, -1])


def _example_cases():
    for book in ("thesis_case", "subsea_18_3_4_15k", "surface_13_5_8_10k"):
        params = load_parameters(EXAMPLES / f"{book}.xlsx").parameters
        for sid, sc in SCENARIOS.items():
            if sc.drill_pipe and not params.drill_pipe.present:
                continue
            yield pytest.param(params, sid, id=f"{book}-{sid}")


@pytest.mark.parametrize(("params", "sid"), list(_example_cases()))
def test_lean_solve_on_the_examples_is_solve_ivps(params, sid, monkeypatch) -> None:
    fast = simulate_times(params, sid, t_end=90.0)
    monkeypatch.setattr(solver.stepper, "integrate", solve_ivp)
    reference = simulate_times(params, sid, t_end=90.0)
    assert _summary(fast) == _summary(reference)
