"""The Uncertainty sheet on a stack sequence's total time (studies/sequence_spread.py,
docs/uncertainty.md "A sequence's total time").

Expected values are derived, never read off a run: zero spread reproduces the
deterministic sequence (the same Parameters, the same floats); a larger loss factor on
the stack workbook's own lines only adds loss at every flow, so its close is slower and
every sample's total time is later than the workbook values' (and the high corner the
latest of all); three bottles cannot seal the second close whatever the viscosity
(Boyle's law after one swept volume, as tests/test_stack_sequence.py derives), so every
sample fails step 2 and none has a time.
The stacks are tests/test_stack_sequence.py's (thesis rams on one surface bank).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import openpyxl
import pytest

from bopreport import pipeline
from bopreport.outcome import SequenceResult
from bopreport.parameters import UncertainInput, UncertaintyStudy
from bopreport.report.stack import spread_line, spread_lines
from bopreport.studies.sequence_spread import (
    SEQUENCE_SAMPLES_CAP,
    sequence_count,
    sequence_spread,
    sequence_spreads,
    summarise,
    use,
)
from tests.conftest import make_edited
from tests.test_stack_sequence import (
    BANKS_HEADER,
    DRY,
    EDS,
    FUNCTIONS_HEADER,
    GAL,
    SEQUENCES_HEADER,
    SWEPT_CLOSE,
    _table,
    boyle,
    stack_folder,
)

# slow: the spread runs a sequence per sample; the fast subset leaves them out (README)
pytestmark = pytest.mark.slow

# the stack workbook's own ram (the simulated row) closes, then the ram of bsr.xlsx one
# second after it has sealed
OWN_THEN_BSR = [
    ["pair", "1", "own", "close", "at", None, 0, None, None, "test"],
    ["pair", "2", "bsr", "close", "after", None, 1.0, None, None, ""],
]


def own_stack(folder: Path, bottles: int = 12) -> Path:
    """The stack workbook's own thesis ram (simulated row, no workbook) and the thesis ram
    of bsr.xlsx on one surface bank through a 1500 psi regulator; no pipe in the bore."""
    make_edited(folder, {"DrillPipe": {"present": "no"}}, name="bsr.xlsx")
    swept = SWEPT_CLOSE / GAL
    functions = [
        ["own", "ram", 1, None, None, None, None, True, True, "", "manifold", *[None] * 4, None],
        ["bsr", "ram", 1, swept, swept, None, None, True, False, "", "manifold",
         *[None] * 4, "bsr.xlsx"],
    ]  # fmt: skip
    banks = [["surface", "accumulator", "surface", bottles, 10, 1000, 3000, None,
              "isothermal", 20, "test bank"]]  # fmt: skip

    def fn(wb: openpyxl.Workbook) -> None:
        _table(wb, "Functions", FUNCTIONS_HEADER, functions)
        _table(wb, "Banks", BANKS_HEADER, banks)
        _table(wb, "Regulators", ["regulator", "bank", "set_point [psi]", "cv", "source"],
               [["manifold", "surface", 1500, None, ""]])  # fmt: skip
        _table(wb, "Sequences", SEQUENCES_HEADER, OWN_THEN_BSR)
        for sheet in ("Uncertainty", "Measurements", "Calibration"):
            if sheet in wb.sheetnames:
                del wb[sheet]

    return make_edited(folder, {"DrillPipe": {"present": "no"}}, fn=fn, name="stack.xlsx")


def row(name: str, path: str, low: float, high: float, nominal: float, dist: str = "uniform"):
    return UncertainInput(name, dist, low, high, nominal, "", "", str(low), str(high),
                          paths=(path,) if path else ())  # fmt: skip


def ran(path: Path):
    loaded, params = pipeline._load(path)
    (seq,) = pipeline.run_stack_sequences(loaded, params)
    return params, seq, pipeline.stack_loader(loaded, params)


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    return ran(own_stack(tmp_path_factory.mktemp("pair")))


def test_the_rule_applies_a_row_to_the_functions_it_describes(pair):
    """The stack workbook's rows describe its own function; a function with its own
    workbook takes a Fluid row only where that workbook has the same fluid; the Supply
    keys the Banks and Regulators rows set are applied to none."""
    params, _, load = pair
    functions = {f.function: f for f in params.stack.functions}
    own, bsr = functions["own"], functions["bsr"]
    nu = params.fluid.kinematic_viscosity
    fluid = row("Fluid.kinematic_viscosity", "fluid.kinematic_viscosity", nu, 2 * nu, nu)
    friction = row("Friction.coulomb_force", "friction.coulomb_force", 1e3, 9e3, 5e3)
    factor = row("Components.loss_factor", "", 0.7, 1.5, 1.0)
    sp = params.supply.regulator_pressure
    regulator = row("Supply.regulator_pressure", "supply.regulator_pressure", sp, 2 * sp, sp)
    delay = row("Supply.signal_delay", "supply.signal_delay", 0.0, 1.0, 0.5)
    theirs = load(bsr)
    for inp in (fluid, friction, factor, delay):
        assert use(inp, own, params, params)[0], inp.parameter
    assert use(fluid, bsr, theirs, params)[0]
    for inp in (friction, factor, delay):
        assert not use(inp, bsr, theirs, params)[0], inp.parameter
    assert not use(regulator, own, params, params)[0]
    assert not use(regulator, bsr, theirs, params)[0]
    # another fluid in the function's own workbook: the row does not describe it
    other = dataclasses.replace(
        theirs, fluid=dataclasses.replace(theirs.fluid, kinematic_viscosity=1.1 * nu)
    )
    assert not use(fluid, bsr, other, params)[0]


def test_zero_spread_gives_the_deterministic_total_time_in_every_sample(pair):
    params, seq, load = pair
    nu = params.fluid.kinematic_viscosity
    inputs = (
        row("Fluid.kinematic_viscosity", "fluid.kinematic_viscosity", nu, nu, nu),
        row("Components.loss_factor", "", 1.0, 1.0, 1.0),
    )
    u = sequence_spread(params.stack, seq, params, load, inputs, 2, 1, 0.95)
    assert seq.outcome == "PASS" and u.samples == 2 and u.reached == 2 and u.failed == 0
    # the same Parameters, the same floats: the same run, bit for bit
    assert u.total_times == (seq.total_time_s, seq.total_time_s)
    assert u.quantile_total_time == seq.total_time_s
    assert u.worst is not None and u.worst.runs == 4  # two rows: all four corners
    assert u.worst.total_time == seq.total_time_s
    assert [i.applied_to for i in u.inputs] == [("own", "bsr"), ("own",)]


@pytest.fixture(scope="module")
def lossier(pair):
    """Every K of the stack workbook's own lines from as entered up to twice it: more
    loss at every flow, so its close is slower (the bsr's lines are its own workbook's)."""
    params, seq, load = pair
    inputs = (row("Components.loss_factor", "", 1.0, 2.0, 1.0),)
    u = sequence_spread(params.stack, seq, params, load, inputs, 4, 7, 0.95)
    return seq, inputs, u


def test_a_monotone_input_puts_the_quantile_above_the_deterministic_total(lossier):
    seq, (inp,), u = lossier
    times = [t for t in u.total_times if t is not None]
    assert u.reached == 4 and len(times) == 4
    # every sample has more loss than the workbook's (the LHS strata lie inside (1, 2)),
    # so it is later; the quantile is one of them
    assert min(times) > seq.total_time_s
    assert u.quantile_total_time > seq.total_time_s
    assert u.quantile_total_time in times
    # inverted_cdf at 0.95 of 4 samples: the ceil(3.8) = 4th smallest, the largest
    assert u.quantile_total_time == max(times)
    # monotone: the high corner is the latest, at least every sample
    assert u.worst.corner == (("Components.loss_factor", "high", inp.high),)
    assert u.worst.total_time >= max(times)
    assert u.worst.bounded


def test_the_fields_are_in_results_json_in_si(lossier):
    seq, (inp,), u = lossier
    entry = dataclasses.replace(seq, uncertainty=u).to_dict()
    doc = json.loads(json.dumps(entry, allow_nan=False))
    d = doc["uncertainty"]
    assert set(d) >= {
        "samples", "seed", "confidence", "method", "basis", "nominal_total_time_s",
        "total_time_s", "quantile_total_time_s", "reached_end", "failed_step",
        "failed_steps", "not_simulated", "total_times_s", "inputs", "worst_case",
        "simulations", "wall_time_s",
    }  # fmt: skip
    # seconds, and the input's value in SI (a factor: 1)
    assert d["nominal_total_time_s"] == seq.total_time_s
    assert d["total_time_s"]["p95"] == max(d["total_times_s"])
    assert d["worst_case"]["corner"][0]["value_si"] == inp.high
    assert d["inputs"][0]["applied_to"] == ["own"]  # bsr.xlsx has its own lines
    assert d["simulations"] == 4 + 2  # the samples and the two corners
    # every existing field is still there
    assert {"id", "total_time_s", "outcome", "steps", "checks", "minimum_banks"} <= set(doc)


def test_the_sentence_says_the_quantile_the_count_and_that_it_is_no_verdict(lossier):
    seq, _, u = lossier
    line = spread_line(dataclasses.replace(seq, uncertainty=u))
    assert line.startswith(f"total time p95 {u.quantile_total_time:.2f} s over 4 samples")
    assert "no sample failed a step" in line and "not a verdict" in line
    assert spread_lines([seq]) == []  # none without a spread


def test_a_failed_step_is_counted_and_never_a_time(tmp_path):
    params, seq, load = ran(stack_folder(tmp_path, DRY, EDS[:2]))
    one = seq.steps[0]
    # whatever the viscosity, the second close draws at least its swept volume from a
    # bank already below the seal pressure after it: it cannot seal (Boyle)
    assert boyle(DRY, SWEPT_CLOSE + SWEPT_CLOSE) < one.seal_pressure_pa
    nu = params.fluid.kinematic_viscosity
    inputs = (row("Fluid.kinematic_viscosity", "fluid.kinematic_viscosity", nu / 2, 2 * nu, nu),)
    u = sequence_spread(params.stack, seq, params, load, inputs, 3, 1, 0.95)
    assert u.failed == 3 and u.failed_steps == (("2", 3),) and u.reached == 0
    assert u.total_times == (None, None, None)
    assert u.quantile_total_time is None and u.total.count == 0 and u.total.mean is None
    assert u.worst.total_time is None and u.worst.first_failed_step == "2"
    line = spread_line(dataclasses.replace(seq, uncertainty=u))
    assert "none of 3 samples reached its end" in line and "3 samples failed step 2" in line


def test_a_mix_keeps_the_failed_samples_out_of_the_statistics(pair):
    _, seq, _ = pair
    outcomes = [
        (10.0, "PASS", None, ""),
        (99.0, "FAIL", "2", "no seal"),  # a time that must not enter the statistics
        (12.0, "PASS", None, ""),
        (None, "failed", None, "solver"),
        (11.0, "PASS", None, ""),
    ]
    s = summarise(seq, outcomes, 0.95)
    assert s["reached"] == 3 and s["failed"] == 1 and s["not_simulated"] == 1
    assert s["failed_steps"] == (("2", 1),)
    assert s["total"].mean == pytest.approx(11.0) and s["total"].count == 3
    assert s["quantile_total_time"] == 12.0  # of the three that reached their end
    assert s["total_times"] == (10.0, None, 12.0, None, 11.0)
    assert s["failures"] == ("solver",)


def test_the_sample_count():
    assert sequence_count(32, None) == min(32, SEQUENCE_SAMPLES_CAP)
    assert sequence_count(8, None) == 8
    assert sequence_count(32, 5) == 5 and sequence_count(32, 0) == 0


def test_no_row_applies_and_zero_samples_run_nothing(pair):
    params, seq, load = pair
    friction = row("Friction.coulomb_force", "friction.coulomb_force", 1e3, 9e3, 5e3)
    # a sequence of bsr.xlsx alone: the stack workbook's friction does not describe it
    only_bsr = dataclasses.replace(
        params.stack, sequences=tuple(s for s in params.stack.sequences if s.function == "bsr")
    )
    spec = dataclasses.replace(only_bsr.sequences[0], start="at", reference="", delay=0.0)
    stack = dataclasses.replace(only_bsr, sequences=(spec,))
    u = sequence_spread(stack, seq, params, load, (friction,), 4, 1, 0.95)
    assert not u.ran and u.simulations == 0 and "no Uncertainty row applies" in u.note
    study = UncertaintyStudy((friction,), samples=4, sequence_samples=0)
    (out,) = sequence_spreads(params.stack, (seq,), params, load, study)
    assert out.uncertainty is not None and not out.uncertainty.ran
    assert "sequence_samples is 0" in out.uncertainty.note
    assert sequence_spreads(params.stack, (seq,), params, load, None) == (seq,)
    not_run = SequenceResult("x", (), (), None, "NOT RUN", None, "why")
    assert sequence_spreads(params.stack, (not_run,), params, load, study) == (not_run,)


@pytest.mark.slow
def test_a_build_writes_the_spread_beside_the_sequence(tmp_path):
    """The whole build: an Uncertainty row and Study.sequence_samples on the stack
    workbook give sequences[].uncertainty, the verdict unchanged by it."""
    path = own_stack(tmp_path)
    wb = openpyxl.load_workbook(path)
    ws = wb.create_sheet("Uncertainty")
    ws.append(["parameter", "distribution", "low", "high", "unit", "source"])
    ws.append(["Fluid.kinematic_viscosity", "uniform", 17.7, 30, "cSt", "test"])
    study = wb["Study"]
    for r in range(2, study.max_row + 1):
        key = study.cell(r, 1).value
        if key in ("samples", "seed"):
            study.cell(r, 2).value = 2 if key == "samples" else 1
    study.append(["sequence_samples", 2, None, ""])
    wb.save(path)
    build = pipeline.build(path)
    (seq,) = build.sequences
    u = seq.uncertainty
    assert u is not None and u.samples == 2 and u.reached + u.failed + u.not_simulated == 2
    assert all(t is None or t >= seq.total_time_s for t in u.total_times)  # 17.7 is low
    from bopreport.results_json import results_json

    doc = results_json(build)
    assert doc["sequences"][0]["uncertainty"]["samples"] == 2
    assert doc["uncertainty"]["samples"] == 2  # the scenario study, as before
    assert math.isfinite(u.wall_time) and u.nominal_total_time == seq.total_time_s
