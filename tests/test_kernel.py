"""The compiled kernel (simulation.kernel) against the Python reference (simulation.model).

Expected values: the reference's own derivatives and closing times (the kernel evaluates
the same equations in the same order, so agreement to round-off is the invariant); the
closing time to 1e-9 relative is the acceptance figure of the compiled path. The leaf laws
are not copied (both evaluate hydraulics.scalar): tests/test_kernel_laws.py checks them,
with derived values, on both evaluators.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bopreport.parameters import Friction, SolverSettings
from bopreport.simulation import kernel
from bopreport.simulation.model import Model
from bopreport.simulation.solver import simulate, simulate_times
from tests.simcases import (
    accumulator_supply,
    drill_pipe_2_375_e75,
    thesis_case,
    with_,
)

pytest.importorskip("numba")

CASES = {
    "close, regulated": (thesis_case(), "scenario_1"),
    "opening": (thesis_case(), "opening"),
    "shear": (thesis_case(drill_pipe=drill_pipe_2_375_e75()), "scenario_2"),
    "bank, isothermal": (with_(thesis_case(), supply=accumulator_supply()), "scenario_1"),
    "bank, real gas": (
        with_(thesis_case(), supply=accumulator_supply(gas_model="real_adiabatic")),
        "scenario_1",
    ),
    # the regulator's flow capacity: the supply line's flow solved with the outlet at it
    # (scalar.source_line_flow), the bank less the orifice below the set point mid-stroke
    "bank, regulator cv": (
        with_(thesis_case(), supply=with_(accumulator_supply(), regulator_cv=3.0)),
        "scenario_1",
    ),
    "bank, regulator cv, opening": (
        with_(thesis_case(), supply=with_(accumulator_supply(), regulator_cv=3.0)),
        "opening",
    ),
}


@pytest.mark.parametrize("name", CASES)
def test_rhs_and_jacobian_equal_the_reference(name: str) -> None:
    params, scenario = CASES[name]
    m = Model(params, scenario)
    rhs, jac = kernel.compiled_functions(m)
    rng = np.random.default_rng(14)
    for _ in range(100):
        y = m.y0 + 0.3 * rng.normal(size=m.n) * m.scales()
        y[0] = rng.uniform(-1e-3, 1.001 * m.S)  # through both end stops and the pipe
        t = rng.uniform(0.0, 2.0)  # across the SPM valve ramp
        ref, got = m.rhs(t, y), rhs(t, y)
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=0.0)
        J_ref, J = m.jac(t, y), jac(t, y)
        np.testing.assert_allclose(J, J_ref, rtol=1e-12, atol=1e-12 * np.abs(J_ref).max())


@pytest.mark.parametrize("name", CASES)
def test_the_closing_time_agrees_to_1e9(name: str) -> None:
    params, scenario = CASES[name]
    ref = simulate(params, scenario)
    got = simulate_times(params, scenario, kernel=True)
    assert got.termination == ref.termination
    for a, b in ((got.closing_time, ref.closing_time), (got.seal_time, ref.seal_time)):
        assert (a is None) == (b is None)
        if b is not None:
            assert math.isclose(a, b, rel_tol=1e-9)


def test_models_the_kernel_does_not_cover_fall_back_to_python() -> None:
    lugre = Friction(model="lugre", coulomb_force=5e3, static_force=6e3)
    params = with_(thesis_case(), friction=lugre)
    assert kernel.compiled_functions(Model(params, "scenario_1")) is None

    class Other(Model):  # e.g. the segmented lines: a subclass with its own equations
        pass

    assert kernel.compiled_functions(Other(thesis_case(), "scenario_1")) is None
    # and the solver then runs the reference: the same times as simulate()
    ref = simulate(params, "scenario_1")
    got = simulate_times(params, "scenario_1", kernel=True)
    assert got.closing_time == ref.closing_time


def test_other_methods_use_the_kernel_too() -> None:
    params = with_(thesis_case(), solver=SolverSettings(method="Radau"))
    ref = simulate(params, "scenario_1")
    got = simulate_times(params, "scenario_1", kernel=True)
    assert math.isclose(got.closing_time, ref.closing_time, rel_tol=1e-9)
    assert got.solver["method"] == "Radau"
