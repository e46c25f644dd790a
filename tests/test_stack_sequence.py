"""Sequences on a shared bank whose steps run one after another (docs/model.md,
"Sequences on a shared bank"): a sequence is the separate runs with the bank handed on,
the bank between steps is at Boyle's pressure for the fluid drawn, the fluid drawn is
the sum of the steps', and a bank that runs down is a FAIL naming the step and the
pressures. Every expected value is derived here: the bank by Boyle's law from the
test's own numbers, the runs by calling the one-function simulation directly."""

from __future__ import annotations

import dataclasses
import json
import math
import time
from pathlib import Path

import openpyxl
import pytest

from bopreport import pipeline
from bopreport.compliance.limits import governing_limits, horizon
from bopreport.parameters import (
    Bank,
    Parameters,
    Regulator,
    SequenceStep,
    StackFunction,
    StackSpec,
)
from bopreport.simulation.model import Model
from bopreport.simulation.solver import simulate
from bopreport.simulation.state import BankState, State
from bopreport.studies.sequences import run_sequence
from bopreport.text.findings import reason_text
from bopreport.units import quantity_text
from bopreport.workbook.validate import load_parameters
from tests.conftest import make_edited

# Units from their definitions (not the tool's constants)
INCH = 0.0254
PSI = 0.45359237 * 9.80665 / INCH**2  # lbf / in^2 [Pa]
GAL = 231.0 * INCH**3  # US gallon [m^3]
P_ATM = 101325.0  # the gauge reference [Pa]

# The shared bank of the test stack (Banks and Regulators rows below)
PRECHARGE, CHARGE, SET_POINT = 1000.0 * PSI, 3000.0 * PSI, 1500.0 * PSI  # gauge [Pa]
BOTTLE = 10.0 * GAL  # gas volume of one bottle [m^3]
T0 = 293.15  # 20 degC [K]
# The thesis ram (table 4-2): piston 0.3 m, stroke 0.5 m, no tail rod
SWEPT_CLOSE = math.pi / 4.0 * 0.3**2 * 0.5  # close chamber's swept volume [m^3]


def boyle(bottles: int, drawn: float) -> float:
    """Gauge pressure [Pa] of the bank after ``drawn`` [m^3]: isothermal ideal gas,
    precharged to PRECHARGE in the bottles' volume, so p V = p_pre V0 all along."""
    V0 = bottles * BOTTLE
    return (PRECHARGE + P_ATM) * V0 / (V0 - stored(bottles) + drawn) - P_ATM


def stored(bottles: int) -> float:
    """Fluid in the bank at charge [m^3]: V0 - V1, V1 = V0 p_pre / p_charge (Boyle)."""
    V0 = bottles * BOTTLE
    return V0 - V0 * (PRECHARGE + P_ATM) / (CHARGE + P_ATM)


def _table(wb: openpyxl.Workbook, name: str, header: list[str], rows: list[list]) -> None:
    if name in wb.sheetnames:
        del wb[name]
    ws = wb.create_sheet(name)
    ws.append(header)
    for row in rows:
        ws.append(row)


FUNCTIONS_HEADER = [
    "function", "kind", "count", "close_volume [gal]", "open_volume [gal]", "closing_ratio",
    "mopflps [psi]", "well_control", "simulated", "source", "supply", "piston_diameter [in]",
    "rod_diameter [in]", "stroke [in]", "closing_pressure [psi]", "workbook",
]  # fmt: skip
BANKS_HEADER = [
    "bank", "kind", "location", "bottle_count", "bottle_volume [gal]", "precharge [psi]",
    "charge [psi]", "minimum_operating_pressure [psi]", "gas_model", "temperature [degC]",
    "source",
]  # fmt: skip
SEQUENCES_HEADER = [
    "sequence", "step", "function", "action", "start", "reference", "delay [s]", "until",
    "duration [s]", "source",
]  # fmt: skip
# the blind shear ram closes, the casing shear ram 1 s after it has sealed, then the
# blind shear ram opens as soon as the casing shear ram has sealed
EDS = [
    ["eds", "1", "bsr", "close", "at", None, 0, None, None, "test"],
    ["eds", "2", "csr", "close", "after", None, 1.0, None, None, ""],
    ["eds", "3", "bsr", "open", "after", "2", 0, None, None, ""],
]
SECOND_CLOSE_DELAY = 1.0


def stack_folder(folder: Path, bottles: int, sequences: list[list] | None = None) -> Path:
    """Two functions, each the thesis ram in its own copy of the thesis workbook (no
    pipe in the bore: the free-ram close, which the thesis ram seals at 1500 psi), on
    one surface bank through a 1500 psi regulator; the stack workbook is a thesis copy
    without its studies (a quick build)."""
    for name in ("bsr.xlsx", "csr.xlsx"):
        make_edited(folder, {"DrillPipe": {"present": "no"}}, name=name)
    swept = SWEPT_CLOSE / GAL  # the sizing's close volume, gal
    functions = [
        [
            f,
            "ram",
            1,
            swept,
            swept,
            None,
            None,
            True,
            False,
            "",
            "manifold",
            *[None] * 4,
            f"{f}.xlsx",
        ]
        for f in ("bsr", "csr")
    ]
    banks = [["surface", "accumulator", "surface", bottles, 10, 1000, 3000, None,
              "isothermal", 20, "test bank"]]  # fmt: skip
    regulators = [["manifold", "surface", 1500, None, ""]]

    def fn(wb: openpyxl.Workbook) -> None:
        _table(wb, "Functions", FUNCTIONS_HEADER, functions)
        _table(wb, "Banks", BANKS_HEADER, banks)
        _table(wb, "Regulators", ["regulator", "bank", "set_point [psi]", "cv", "source"],
               regulators)  # fmt: skip
        _table(wb, "Sequences", SEQUENCES_HEADER, sequences or EDS)
        for sheet in ("Uncertainty", "Measurements", "Calibration"):
            if sheet in wb.sheetnames:
                del wb[sheet]

    return make_edited(folder, fn=fn, name="stack.xlsx")


def on_bank(path: Path, bottles: int, stack: StackSpec | None = None) -> Parameters:
    """A function workbook's Parameters on the test's bank, set here field by field.

    ``stack``: take the bank's pressures and volume as the stack workbook was read
    into SI (the same floats, so that a run on them is the sequence's run bit for bit;
    they are the test's numbers to 1e-12, asserted here)."""
    params = load_parameters(path).parameters
    charge, precharge, set_point, bottle = CHARGE, PRECHARGE, SET_POINT, BOTTLE
    if stack is not None:
        (bank,), (reg,) = stack.banks, stack.regulators
        charge, precharge, set_point = bank.charge, bank.precharge, reg.set_point
        bottle = bank.bottle_volume
        read = (charge, precharge, set_point, bottle)
        assert read == pytest.approx((CHARGE, PRECHARGE, SET_POINT, BOTTLE), rel=1e-12)
    supply = dataclasses.replace(
        params.supply,
        mode="accumulator",
        regulator_pressure=set_point,
        accumulator_charge_pressure=charge,
        accumulator_precharge_pressure=precharge,
        precharge_temperature=T0,
        bottle_volume=bottle,
        bottle_count=bottles,
        gas_model="isothermal",
        polytropic_exponent=None,
        minimum_operating_pressure=None,
        deck_temperature=None,
    )
    return dataclasses.replace(params, supply=supply)


def t_end(params: Parameters) -> float:
    return horizon(params, governing_limits(params)[1])


def sequences_of(path: Path):
    doc, _, _, _, sequences, _ = pipeline.simulate_run(path)
    return doc, sequences


# ------------------------------------------------------------------ rest on a drawn bank


@pytest.fixture(scope="module")
def bsr_on_bank(tmp_path_factory) -> Parameters:
    folder = tmp_path_factory.mktemp("rest")
    return on_bank(make_edited(folder, {"DrillPipe": {"present": "no"}}, name="bsr.xlsx"), 12)


def test_rest_on_a_fresh_bank_is_the_models_rest(bsr_on_bank):
    model = Model(bsr_on_bank, "scenario_1")
    assert State.at_rest(model, 0.0) == State.from_model(model, model.y0)
    with pytest.raises(ValueError, match=">= 0"):
        State.at_rest(model, -1e-3)


def test_rest_on_a_drawn_bank_holds_the_bank_and_leaves_the_ram_at_rest(bsr_on_bank):
    model = Model(bsr_on_bank, "scenario_1")
    fresh = State.at_rest(model, 0.0)
    drawn = 0.6 * stored(12)  # Boyle: about 1360 psi, below the 1500 psi set point
    assert boyle(12, drawn) < SET_POINT
    rest = State.at_rest(model, drawn)
    assert rest.delivered == drawn
    assert rest.bank.fluid_drawn == drawn
    assert rest.bank.gas_pressure + P_ATM == pytest.approx(boyle(12, drawn) + P_ATM, rel=1e-9)
    assert rest.bank.gas_temperature == T0  # isothermal
    # the function itself is at rest as on a fresh bank: ram, chambers, no flow
    for name in ("x", "v", "p_close_chamber", "p_open_chamber", "Q_close", "Q_open"):
        assert getattr(rest, name) == getattr(fresh, name), name
    # the supply line holds what the regulator gives on the drawn bank: less than its
    # set point now, so the node at the SPM valve starts lower
    assert rest.p_spm_supply < fresh.p_spm_supply
    # a run from it starts at the regulator outlet of the drawn bank: the bank's
    # pressure less the regulator's drop (the model's smooth minimum is within half of
    # its width, 1 % of the set point, of the exact one)
    r = simulate(bsr_on_bank, "scenario_1", start=rest)
    expect = min(SET_POINT, boyle(12, drawn) - bsr_on_bank.supply.regulator_drop)
    assert abs(r.series["p_regulator"][0] - expect) <= 0.005 * SET_POINT
    assert r.series["V_delivered"][0] == pytest.approx(drawn, rel=1e-12)


# ------------------------------------------------------------------ a sequence on a bank

BOTTLES = 12  # enough for the three steps: the bank ends above the seal pressure


@pytest.fixture(scope="module")
def eds(tmp_path_factory):
    folder = tmp_path_factory.mktemp("eds")
    path = stack_folder(folder, BOTTLES)
    doc, sequences = sequences_of(path)
    return folder, doc, sequences


def test_a_sequence_is_the_separate_runs_with_the_bank_handed_on(eds):
    folder, _, (seq,) = eds
    stack = load_parameters(folder / "stack.xlsx").parameters.stack
    bsr = on_bank(folder / "bsr.xlsx", BOTTLES, stack)
    csr = on_bank(folder / "csr.xlsx", BOTTLES, stack)
    # step 1: the blind shear ram from rest on the fresh bank (today's scenario 1)
    r1 = simulate(bsr, "scenario_1", t_end=t_end(bsr))
    d1 = r1.end_state.delivered
    # step 2: the casing shear ram at rest, on the bank as step 1 left it
    start2 = State.at_rest(Model(csr, "scenario_1"), d1)
    r2 = simulate(csr, "scenario_1", t_end=t_end(csr), start=start2)
    d2 = r2.end_state.delivered
    # step 3: the blind shear ram from where it sealed, on the bank as step 2 left it
    bank = BankState(d2, r2.end_state.bank.gas_pressure, T0)
    assert bank.gas_pressure + P_ATM == pytest.approx(boyle(BOTTLES, d2) + P_ATM, rel=1e-9)
    start3 = dataclasses.replace(r1.end_state, delivered=d2, bank=bank)
    r3 = simulate(bsr, "opening", t_end=t_end(bsr), start=start3)
    one, two, three = seq.steps
    assert seq.outcome == "PASS" and seq.first_failed_step is None
    # the same runs on the same floats: the same times, bit for bit
    for step, r in ((one, r1), (two, r2), (three, r3)):
        assert step.outcome == "PASS"
        assert step.closing_time_s == r.closing_time
    assert one.seal_time_s == r1.seal_time and two.seal_time_s == r2.seal_time
    assert three.seal_time_s is None
    assert one.fluid_drawn_m3 == d1 and two.fluid_drawn_m3 == d2 - d1
    assert three.fluid_drawn_m3 == r3.end_state.delivered - d2
    # the timeline: step 2 one second after step 1 sealed, step 3 when step 2 sealed
    assert one.start_s == 0.0 and one.end_s == pytest.approx(r1.seal_time, rel=1e-9)
    assert two.start_s == pytest.approx(r1.seal_time + SECOND_CLOSE_DELAY, rel=1e-9)
    assert two.end_s == pytest.approx(two.start_s + r2.seal_time, rel=1e-9)
    assert three.start_s == pytest.approx(two.end_s, rel=1e-12)
    total = r1.seal_time + SECOND_CLOSE_DELAY + r2.seal_time + r3.closing_time
    assert seq.total_time_s == pytest.approx(total, rel=1e-9)
    assert three.end_s == pytest.approx(total, rel=1e-9)


def test_the_bank_between_steps_is_at_boyles_pressure_for_the_fluid_drawn(eds):
    _, _, (seq,) = eds
    drawn = 0.0
    for step in seq.steps:
        before = boyle(BOTTLES, drawn)
        drawn += step.fluid_drawn_m3
        after = boyle(BOTTLES, drawn)
        # Boyle's law in closed form on both sides: only rounding differs
        assert step.bank_pressure_before_pa + P_ATM == pytest.approx(before + P_ATM, rel=1e-9)
        assert step.bank_pressure_after_pa + P_ATM == pytest.approx(after + P_ATM, rel=1e-9)
    for a, b in zip(seq.steps, seq.steps[1:], strict=False):
        assert b.bank_pressure_before_pa == a.bank_pressure_after_pa  # handed on as it is
    assert seq.steps[0].bank_pressure_before_pa == pytest.approx(CHARGE, rel=1e-9)


def test_the_fluid_drawn_from_the_bank_is_the_sum_of_the_steps(eds):
    _, doc, (seq,) = eds
    (bank,) = seq.banks
    total = sum(s.fluid_drawn_m3 for s in seq.steps)
    assert bank.fluid_drawn_m3 == pytest.approx(total, rel=1e-12)
    assert bank.initial_pressure_pa == pytest.approx(CHARGE, rel=1e-9)
    assert bank.final_pressure_pa + P_ATM == pytest.approx(boyle(BOTTLES, total) + P_ATM, rel=1e-9)
    # usable down to the precharge (no minimum operating pressure): all it stores
    assert bank.usable_m3 == pytest.approx(stored(BOTTLES), rel=1e-9)
    # each close draws at least its chamber's swept volume (continuity)
    assert all(s.fluid_drawn_m3 > SWEPT_CLOSE for s in seq.steps if s.action == "close")
    # results.json's sections, as docs/contract.md section 5 names them
    (entry,) = doc["sequences"]
    assert entry["id"] == "eds" and entry["total_time_s"] == seq.total_time_s
    keys = {"function", "action", "start_s", "closing_time_s", "seal_time_s", "end_s",
            "fluid_drawn_m3", "bank_pressure_before_pa", "bank_pressure_after_pa",
            "outcome", "message"}  # fmt: skip
    assert all(keys <= set(s) for s in entry["steps"])
    (b,) = doc["banks"]
    assert b["id"] == "surface" and b["fluid_drawn_m3"] == bank.fluid_drawn_m3
    assert set(b) >= {"initial_pressure_pa", "final_pressure_pa", "usable_m3"}
    json.dumps(doc, allow_nan=False)


# ------------------------------------------------------------------ a bank that runs down

DRY = 3  # bottles: the first close leaves too little for the second to seal


def test_a_bank_that_runs_down_is_a_fail_naming_the_step_and_pressures(tmp_path):
    path = stack_folder(tmp_path, DRY, EDS[:2])
    t = time.monotonic()
    doc, (seq,) = sequences_of(path)
    assert time.monotonic() - t < 120.0  # ends (a stall or the horizon), never hangs
    one, two = seq.steps
    seal = one.seal_pressure_pa
    assert seal is not None and two.seal_pressure_pa == seal
    # the second close draws at least its swept volume, after which the bank (so the
    # close chamber it feeds) is below the seal pressure: it cannot seal
    assert boyle(DRY, one.fluid_drawn_m3 + SWEPT_CLOSE) < seal
    assert two.outcome == "FAIL" and two.seal_time_s is None
    assert seq.outcome == "FAIL" and seq.first_failed_step == "2"
    assert two.bank_pressure_before_pa + P_ATM == pytest.approx(
        boyle(DRY, one.fluid_drawn_m3) + P_ATM, rel=1e-9
    )
    psi = lambda p: quantity_text(p, "psi", "pressure", 5)  # noqa: E731
    for p in (two.bank_pressure_before_pa, two.bank_pressure_after_pa, seal):
        assert psi(p) in two.message
    assert "step '2' (csr)" in seq.message and two.message in seq.message
    assert doc["sequences"][0]["outcome"] == "FAIL"
    # the build's verdict says so
    verdict, parts = pipeline.sequence_verdict(("PASS", ("all checks pass",)), (seq,))
    assert verdict == "FAIL" and "sequence 'eds'" in reason_text(parts)


# ------------------------------------------------------------------ what is not built


def _spec(steps: list[SequenceStep], **function) -> StackSpec:
    bank = Bank("surface", charge=CHARGE, bottle_count=12, bottle_volume=BOTTLE,
                precharge=PRECHARGE)  # fmt: skip
    fields = {"function": "bsr", "supply": "manifold", "workbook": "bsr.xlsx"} | function
    return StackSpec(
        banks=(
            bank,
            dataclasses.replace(bank, name="deep", location="subsea"),
            Bank("ideal", charge=CHARGE, kind="regulated"),
        ),
        regulators=(
            Regulator("manifold", "surface", SET_POINT),
            # a cv on a regulated bank: the source names no pressure upstream of it
            Regulator("ideal_droop", "ideal", SET_POINT, cv=2.5),
            Regulator("sea", "deep", SET_POINT),
        ),
        functions=(StackFunction(**fields),),
        sequences=tuple(steps),
    )


def _never(function: StackFunction) -> Parameters:
    raise AssertionError("a sequence that is not built loads no function")


CLOSE = SequenceStep("s", "1", "bsr", "close", "at")
OPEN = SequenceStep("s", "2", "bsr", "open", "after", "1")


@pytest.mark.parametrize(
    ("steps", "function", "words"),
    [
        ([CLOSE], {"kind": "annular"}, "annular"),
        ([CLOSE], {"workbook": ""}, "inline"),
        ([CLOSE], {"supply": "ideal_droop"}, "regulated bank"),
        ([dataclasses.replace(CLOSE, until="time", duration=3.0)], {}, "until = time"),
        ([dataclasses.replace(OPEN, reference="3"), dataclasses.replace(CLOSE, step="3")], {},
         "later"),
    ],
)  # fmt: skip
def test_what_is_not_built_is_refused_naming_the_row(steps, function, words):
    seq = run_sequence(_spec(steps, **function), "s", _never)
    assert seq.outcome == "NOT RUN" and seq.steps == () and seq.total_time_s is None
    assert "not built yet" in seq.message and words in seq.message
    assert "Sequences row 's' step" in seq.message


def test_steps_that_overlap_in_time_are_refused(tmp_path):
    # the second close commanded at 1 s, while the first (about 5 s) still runs
    late = dataclasses.replace(OPEN, start="at", reference="", delay=1.0)
    folder = tmp_path
    path = make_edited(folder, {"DrillPipe": {"present": "no"}}, name="bsr.xlsx")
    params = load_parameters(path).parameters
    seq = run_sequence(_spec([CLOSE, late]), "s", lambda f: params)
    assert seq.outcome == "NOT RUN"
    assert "overlap" in seq.message and "not built yet" in seq.message
    assert "step '2'" in seq.message


def test_a_one_function_workbook_has_no_stack_sections(tmp_path):
    path = make_edited(tmp_path, drop=("Uncertainty", "Measurements", "Calibration"))
    doc, sequences = sequences_of(path)
    assert sequences == () and "sequences" not in doc and "banks" not in doc


def test_simulate_prints_each_timeline(eds, run_cli):
    folder, _, _ = eds
    out = run_cli("simulate", folder / "stack.xlsx")
    assert out.returncode in (0, 1), out.stderr
    # no limit names a sequence, so a sequence that ran to its end is not called a PASS
    assert "sequence eds: every step reached its end" in out.stdout
    assert "no limit names this sequence" in out.stdout and "eds: PASS" not in out.stdout
    assert "2 csr close at" in out.stdout and "3 bsr open at" in out.stdout


def test_the_build_writes_the_sections_and_the_report_table(eds):
    from bopreport.report.context import build_context
    from bopreport.results_json import results_json

    folder, _, (seq,) = eds
    build = pipeline.build(folder / "stack.xlsx")
    doc = results_json(build)
    assert [s["id"] for s in doc["sequences"]] == ["eds"] and len(doc["banks"]) == 1
    assert doc["sequences"][0]["total_time_s"] == seq.total_time_s
    (table,) = build_context(build).sequences
    assert table.summary.startswith("every step reached its end") and len(table.rows) == 3
    assert [r[-1] for r in table.rows] == ["sealed", "sealed", "opened"]
    context = build_context(build)
    # page 1's table says what the sequence reached in the words of section 2.6's
    # sentence (without the banks' pressures, which 2.6 gives), once: not as a condition
    (line,) = context.stack.sequences
    assert line.name == "eds" and table.summary.startswith(line.result.split(";")[0])
    assert "no limit names this sequence" in line.result and "PASS" not in line.result
    conditions = {c.label: c for c in (*context.conditions, *context.attention)}
    assert "Sequence eds" not in conditions
    assert "the sequences below draw on the Banks sheet" in conditions["Supply"].value
    assert [r[1] for r in table.rows] == ["bsr", "csr", "bsr"] and table.notes == ()


def test_on_a_regulated_source_the_second_ram_closes_as_the_first(tmp_path):
    # a regulated source holds its pressure whatever was drawn: two identical rams one
    # after another close in the same time, each as one alone from rest
    path = stack_folder(tmp_path, BOTTLES, EDS[:2])
    wb = openpyxl.load_workbook(path)
    ws = wb["Banks"]
    ws["B2"] = "regulated"  # the kind column
    for col in "DEFH":  # bottles, bottle volume, precharge, minimum operating pressure
        ws[f"{col}2"] = None
    wb.save(path)
    _, (seq,) = sequences_of(path)
    one, two = seq.steps
    assert seq.outcome == "PASS"
    assert two.closing_time_s == pytest.approx(one.closing_time_s, rel=1e-9)
    assert two.seal_time_s == pytest.approx(one.seal_time_s, rel=1e-9)
    assert one.bank_pressure_before_pa == two.bank_pressure_after_pa
    assert one.bank_pressure_before_pa == pytest.approx(SET_POINT, rel=1e-12)
    assert seq.banks[0].usable_m3 is None
    assert seq.banks[0].fluid_drawn_m3 == pytest.approx(
        one.fluid_drawn_m3 + two.fluid_drawn_m3, rel=1e-12
    )


def test_a_function_workbook_changed_after_validation_is_refused(tmp_path):
    from bopreport.errors import InputError

    path = stack_folder(tmp_path, BOTTLES, EDS[:2])
    loaded = load_parameters(path)  # validates and hashes bsr.xlsx and csr.xlsx
    make_edited(tmp_path, {"DrillPipe": {"present": "yes"}}, name="csr.xlsx")
    with pytest.raises(InputError, match="changed on disk after it was validated"):
        pipeline.run_stack_sequences(loaded, loaded.parameters)


# ------------------------------------------------------------------ steps that move together


def test_two_rams_with_each_other_on_2n_bottles_close_as_one_alone_on_n(tmp_path):
    """The workbook's `start = with`: the casing shear ram commanded with the blind shear
    ram, both on one bank of 2N bottles, close as one ram alone from N bottles (the bank
    is intensive, derived: each draws from its half), and the bank's draw is both."""
    together = [
        ["s", "1", "bsr", "close", "at", None, 0, None, None, "test"],
        ["s", "2", "csr", "close", "with", "1", 0, None, None, ""],
    ]
    folder = tmp_path / "pair"
    folder.mkdir()
    (seq,) = sequences_of(stack_folder(folder, 2 * 6, together))[1]
    alone_folder = tmp_path / "alone"
    alone_folder.mkdir()
    (alone,) = sequences_of(stack_folder(alone_folder, 6, together[:1]))[1]
    assert seq.outcome == alone.outcome == "PASS", seq.message
    one, two = seq.steps
    (solo,) = alone.steps
    assert one.start_s == two.start_s == 0.0
    for s in (one, two):  # the integration error of two step sequences (test_experiment)
        assert s.seal_time_s == pytest.approx(solo.seal_time_s, rel=1e-5)
        assert s.closing_time_s == pytest.approx(solo.closing_time_s, rel=1e-5)
        assert s.fluid_drawn_m3 == pytest.approx(solo.fluid_drawn_m3, rel=1e-3)  # to seal only
    (bank,) = seq.banks
    assert bank.fluid_drawn_m3 == pytest.approx(one.fluid_drawn_m3 + two.fluid_drawn_m3)
    assert bank.final_pressure_pa == pytest.approx(boyle(12, bank.fluid_drawn_m3), rel=1e-9)
    assert seq.total_time_s == pytest.approx(max(one.end_s, two.end_s))


def test_functions_take_their_times_from_the_sequence_steps(eds):
    """functions[] (30 CFR 250.731 table): a function with its own workbook that the
    sequence stepped shows the slowest of its steps' times, said in times_basis."""
    from bopreport.compliance.regulatory import function_rows

    folder, _, (seq,) = eds
    params = load_parameters(folder / "stack.xlsx").parameters
    rows = {r.id: r for r in function_rows(params, {}, (), (seq,))}
    one, two, three = seq.steps
    bsr, csr = rows["bsr"], rows["csr"]
    assert (bsr.closing_time_s, bsr.seal_time_s) == (one.closing_time_s, one.seal_time_s)
    assert bsr.opening_time_s == three.closing_time_s  # an opening's time to fully open
    assert (csr.seal_time_s, csr.opening_time_s) == (two.seal_time_s, None)
    assert "sequence eds step 1 (close)" in bsr.times_basis and "step 3 (open)" in bsr.times_basis
    # none stepped: no times, and said so
    alone = next(r for r in function_rows(params, {}, (), ()) if r.id == "bsr")
    assert alone.seal_time_s is None and "no sequence steps it" in alone.times_basis
