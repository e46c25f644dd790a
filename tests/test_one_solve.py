"""One public solve with options (solver.solve), and one pair of control exceptions.

simulate and simulate_times are solve's shorthands: they must give what solve gives
with the options they stand for. The Python counter (_Counter) and the compiled one
(kernel.rhs_counted) stop a run with the same two exceptions, so the restart with
Radau and the abandon are handled once.
"""

from __future__ import annotations

import numpy as np
import pytest

from bopreport.simulation import kernel, solver
from bopreport.simulation.results import Result, Times
from bopreport.simulation.solver import simulate, simulate_times, solve
from tests.simcases import thesis_case, times_summary


def test_the_shorthands_are_the_one_solve() -> None:
    p = thesis_case()
    full = solve(p, "opening")
    lean = solve(p, "opening", lean=True)
    assert isinstance(full, Result) and isinstance(lean, Times)
    assert simulate(p, "opening").closing_time == full.closing_time
    assert times_summary(simulate_times(p, "opening")) == times_summary(lean)
    # the lean solve is the full one up to the last event (tests/test_solver.py)
    assert lean.closing_time == full.closing_time


def test_the_kernel_is_an_option_of_the_lean_solve_only() -> None:
    with pytest.raises(ValueError, match="lean"):
        solve(thesis_case(), kernel=True)


def test_the_python_counter_raises_the_kernels_pair() -> None:
    y = np.zeros(1)
    soft = solver._Counter(lambda t, y: y, max_calls=5, max_wall=60.0, soft_limit=1)
    soft(0.0, y)
    with pytest.raises(kernel.SoftLimitExceeded):
        soft(0.0, y)  # the 2nd call: past the soft limit of 1
    hard = solver._Counter(lambda t, y: y, max_calls=1, max_wall=60.0)
    hard(0.0, y)
    with pytest.raises(kernel.BudgetExceeded, match="more than 1 right-hand-side"):
        hard(0.0, y)


def test_the_solver_defines_no_control_exception_of_its_own() -> None:
    own = [
        name
        for name, value in vars(solver).items()
        if isinstance(value, type)
        and issubclass(value, BaseException)
        and value.__module__ == solver.__name__
    ]
    assert own == []


def test_a_start_state_is_an_option_of_the_full_solve_only() -> None:
    p = thesis_case()
    closed = solve(p, "scenario_1").end_state
    with pytest.raises(ValueError, match="full solve"):
        solve(p, "opening", lean=True, start=closed)
