"""simulation.lines: the line loss law (hydraulics.scalar.line_loss) on a line's merged
segment groups is the per-segment Darcy-Weisbach loss.

Expected values: :func:`bopreport.simulation.requirement.line_pressure_drop`, which is
built per segment from the hydraulics functions that tests/test_hydraulics.py checks
against fluids and hand calculations (Darcy-Weisbach with Colebrook, minor losses).
"""

from __future__ import annotations

import math

import pytest

from bopreport.simulation.lines import LineModel, Lines, line_flow, line_loss
from bopreport.simulation.requirement import line_pressure_drop
from tests.simcases import ob200, thesis_circuit


@pytest.mark.parametrize("name", ["supply", "close", "open", "vent"])
@pytest.mark.parametrize("flow", [1e-6, 3e-4, 2e-3, 1.5e-2, -4e-3])
def test_line_loss_equals_the_per_segment_darcy_weisbach(name, flow):
    # Laminar, transitional and turbulent flows in the thesis lines, both directions;
    # the SPM valve fully open (ramp factor 1). 1e-9: the two evaluate the same laws,
    # in a different order (merged segments) and with Newton steps of the same count.
    fluid = ob200()
    line = getattr(thesis_circuit(), name)
    ln = LineModel(line, 1, True, fluid.density, fluid.dynamic_viscosity, 1000.0)
    dp, _ = line_loss(flow, ln.groups, ln.kq_fixed + ln.kq_spm)
    assert dp == pytest.approx(line_pressure_drop(line, fluid, flow), rel=1e-9)


def test_line_loss_derivative_against_finite_differences():
    fluid = ob200()
    ln = LineModel(thesis_circuit().close, 1, True, fluid.density, fluid.dynamic_viscosity, 1e3)
    for q in (1e-5, 1e-3, 1e-2):
        h = q * 1e-6
        fd = (
            line_loss(q + h, ln.groups, ln.kq_fixed)[0]
            - line_loss(q - h, ln.groups, ln.kq_fixed)[0]
        ) / (2 * h)
        assert line_loss(q, ln.groups, ln.kq_fixed)[1] == pytest.approx(fd, rel=1e-5)


def test_steady_flow_has_no_impedance_term():
    # At Q_t = Q the wave impedance carries nothing: the flow is the one whose loss
    # equals the driving pressure (invariant of Z (Q_t - Q) + loss(Q_t) = dp0).
    fluid = ob200()
    ln = LineModel(thesis_circuit().close, 1, False, fluid.density, fluid.dynamic_viscosity, 1e3)
    q = 4e-3
    dp0 = line_loss(q, ln.groups, ln.kq_fixed)[0]
    qt, _ = line_flow(q, dp0, ln.groups, ln.kq_fixed, ln.Z)
    assert qt == pytest.approx(q, rel=1e-9)


def test_inertance_and_wave_impedance():
    # I = rho L / A; Z = I c / L = rho c / A for one segment.
    fluid = ob200()
    ln = LineModel(thesis_circuit().vent, 1, False, fluid.density, fluid.dynamic_viscosity, 1200.0)
    A = math.pi / 4 * 0.1**2
    assert ln.inertance == pytest.approx(fluid.density * 50.0 / A, rel=1e-12)
    impedance = ln.Z
    assert impedance == pytest.approx(fluid.density * 1200.0 / A, rel=1e-12)


def test_opening_swaps_the_function_lines():
    fluid = ob200()
    lines = Lines(thesis_circuit(), False, fluid.density, fluid.dynamic_viscosity, 1e3, 0.0)
    assert (lines.b.name, lines.c.name) == ("open", "close")
    assert lines.b.sign == lines.c.sign == -1
    assert lines.c.kq_spm == 0.0  # the return line's SPM valve is not ramped
