"""The shipped thesis workbook against the thesis's reported results (its section 5).

The thesis reports about 7.2 s (scenario 1) and 20.5 s (scenario 2) at 1500 psi. What
"the same range" means here, and why scenario 2 differs, is derived in docs/model.md
section 7: scenario 1 is loss-limited (35.3 L through the lines at ~8 L/s: 4.4 s plus
start-up), so it must land within a factor 2 of 7.2 s; scenario 2, with the pipe data
corrected per docs/model.md section 8 (tensile yield 786,800 lbf), needs ~2 MN of shear force while
1500 psi on the 0.3 m piston gives 731 kN: the ram must stall with "cannot shear". With
the force the thesis evidently used (table 4-6's 91,280, the torsional yield, read as
lbf: 406 kN) the pipe is shearable and the close completes.
"""

from __future__ import annotations

import dataclasses

import pytest

from bopreport.simulation.solver import simulate
from bopreport.text.outcome import message as run_message
from bopreport.workbook.validate import load_parameters
from tests.conftest import THESIS

LBF = 4.4482216152605


@pytest.fixture(scope="module")
def params():
    return load_parameters(THESIS).parameters


def test_scenario_1_in_the_range_of_the_thesis(params):
    r = simulate(params, "scenario_1")
    assert r.closed and r.closing_time is not None
    assert 7.2 / 2 <= r.closing_time <= 7.2 * 2
    assert r.seal_time >= r.closing_time


def test_scenario_2_cannot_shear_the_corrected_pipe(params):
    r = simulate(params, "scenario_2")
    assert not r.closed and r.stalled and r.closing_time is None
    assert run_message(r).startswith("cannot shear")
    # the ram stops at the pipe: contact at S - OD/2 = 0.5 - 0.06985 = 0.430 m, and it
    # cannot pass the rise to the peak (0.15 OD = 21 mm further)
    assert 0.430 <= float(r.series["x"][-1]) <= 0.430 + 0.15 * 0.1397 + 1e-3


def test_scenario_2_with_the_thesis_shear_force_closes(params):
    pipe = dataclasses.replace(params.drill_pipe, shear_method="given", shear_force=91_280 * LBF)
    r = simulate(dataclasses.replace(params, drill_pipe=pipe), "scenario_2")
    assert r.closed and r.closing_time is not None
    # slower than the free ram (the shear costs time), but not by the thesis's 13 s,
    # because the force acts only over the cut (docs/model.md section 7)
    free = simulate(params, "scenario_1")
    assert r.closing_time > free.closing_time
