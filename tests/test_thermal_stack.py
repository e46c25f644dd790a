"""The thermal gas law on the stack's Banks sheet (docs/model.md "Heat in the bank",
docs/contract.md section 5): the Banks row's time_constant, required with a thermal
bank's gas and blank otherwise, and a sequence on such a bank, whose gas warms back
toward the wall between steps.

Expected values are derived here: Boyle's law for the bank after a long wait, the
adiabatic law as the other limit (the gas takes heat from the wall, never gives more
than it lost, so it lies between the two at every draw)."""

from __future__ import annotations

import math
from pathlib import Path

import openpyxl
import pytest

from bopreport.compliance.limits import governing_limits, horizon
from bopreport.pipeline import check_workbook, stack_loader
from bopreport.studies.sequences import run_sequence
from bopreport.workbook.validate import load_parameters, load_workbook
from tests.conftest import make_edited
from tests.test_stack_sequence import (
    BANKS_HEADER,
    BOTTLE,
    CHARGE,
    FUNCTIONS_HEADER,
    P_ATM,
    PRECHARGE,
    SEQUENCES_HEADER,
    SWEPT_CLOSE,
    _table,
    boyle,
)

# slow: each test reads or runs a stack workbook (a few seconds each); the fast
# subset leaves them out (README)
pytestmark = pytest.mark.slow

GAL = 231.0 * 0.0254**3  # US gallon [m^3]
GAMMA = 1.4  # nitrogen as an ideal diatomic gas: the thermal law's default exponent [-]
BOTTLES = 12  # the test bank of tests/test_stack_sequence.py: a close leaves it well up
TAU = 5.0  # [s]: of the order of a ram's close, so the gas cools well below the wall
# the Banks header with time_constant after gas_model (as the schema orders it): column J
HEADER = [*BANKS_HEADER[:9], "time_constant [s]", *BANKS_HEADER[9:]]
TAU_CELL = "Banks!J2"


def folder_with(
    folder: Path,
    sequences: list[list],
    gas_model: str | None = "thermal",
    tau: float | None = TAU,
    supply_thermal: bool = False,
) -> Path:
    """tests/test_stack_sequence.stack_folder's stack (two thesis rams in their own
    workbooks, one surface bank of BOTTLES x 10 gal at 1000/3000 psi and 20 degC through
    a 1500 psi regulator) with the bank's gas_model and time_constant given here;
    ``supply_thermal``: the stack workbook's Supply sheet on the thermal law (tau 30 s)."""
    for name in ("bsr.xlsx", "csr.xlsx"):
        make_edited(folder, {"DrillPipe": {"present": "no"}}, name=name)
    swept = SWEPT_CLOSE / GAL
    functions = [
        [f, "ram", 1, swept, swept, None, None, True, False, "", "manifold", *[None] * 4,
         f"{f}.xlsx"]
        for f in ("bsr", "csr")
    ]  # fmt: skip
    banks = [["surface", "accumulator", "surface", BOTTLES, 10, 1000, 3000, None, gas_model,
              tau, 20, "test bank"]]  # fmt: skip

    def fn(wb: openpyxl.Workbook) -> None:
        _table(wb, "Functions", FUNCTIONS_HEADER, functions)
        _table(wb, "Banks", HEADER, banks)
        _table(wb, "Regulators", ["regulator", "bank", "set_point [psi]", "cv", "source"],
               [["manifold", "surface", 1500, None, ""]])  # fmt: skip
        _table(wb, "Sequences", SEQUENCES_HEADER, sequences)
        for sheet in ("Uncertainty", "Measurements", "Calibration"):
            if sheet in wb.sheetnames:
                del wb[sheet]
        if supply_thermal:  # the thesis template has no gas_time_constant row
            ws = wb["Supply"]
            ws.append(["gas_time_constant", 30.0, "s"])

    edits = {"Supply": {"gas_model": "thermal"}} if supply_thermal else None
    return make_edited(folder, edits, fn=fn, name="stack.xlsx")


def _errors(path: Path) -> list[str]:
    return [str(i) for i in load_workbook(path).errors]


# ------------------------------------------------------------------- (a) the column
ONE_CLOSE = [["s", "1", "bsr", "close", "at", None, 0, None, None, "test"]]


@pytest.mark.parametrize(
    ("gas_model", "tau", "supply_thermal", "says"),
    [
        ("thermal", None, False, "time_constant is required for the accumulator bank"),
        ("isothermal", 30.0, False, "time_constant is used only on an accumulator bank"),
        ("thermal", -1.0, False, "time_constant"),  # not positive: the schema's range
        # a blank gas_model is the Supply sheet's: thermal there, so required here (the
        # Supply sheet's own tau describes its bottles, not this bank's)
        (None, None, True, "time_constant is required for the accumulator bank"),
    ],
)
def test_the_time_constant_is_checked_at_its_cell(tmp_path, gas_model, tau, supply_thermal, says):
    path = folder_with(tmp_path, ONE_CLOSE, gas_model, tau, supply_thermal)
    errors = _errors(path)
    assert any(TAU_CELL in e and says in e for e in errors), errors


def test_a_thermal_bank_with_its_time_constant_is_read_in_seconds(tmp_path):
    path = folder_with(tmp_path, ONE_CLOSE)
    assert _errors(path) == []
    (bank,) = load_parameters(path).parameters.stack.banks
    assert bank.gas_model == "thermal" and bank.time_constant == TAU


# ------------------------------------------------------------ (b) a sequence on it
def adiabatic(drawn: float) -> float:
    """Gauge pressure [Pa] of the bank after ``drawn`` [m^3] with no heat from the wall:
    charged isothermally (V1 = V0 p_pre / p_charge, Boyle), then p V^gamma constant."""
    V0 = BOTTLES * BOTTLE
    V1 = V0 * (PRECHARGE + P_ATM) / (CHARGE + P_ATM)
    return (CHARGE + P_ATM) * (V1 / (V1 + drawn)) ** GAMMA - P_ATM


def _run(folder: Path, second: list):
    path = folder_with(folder, [ONE_CLOSE[0], second])
    loaded = check_workbook(path)
    params = loaded.parameters
    assert params is not None, [str(i) for i in loaded.issues]
    return run_sequence(params.stack, "s", stack_loader(loaded, params), params)


@pytest.fixture(scope="module")
def long_wait(tmp_path_factory):
    """The blind shear ram closes at 0; the casing shear ram is commanded 10 tau after
    the close's run has ended at the latest (its horizon bounds that run)."""
    folder = tmp_path_factory.mktemp("long")
    own = load_parameters(make_edited(folder, {"DrillPipe": {"present": "no"}})).parameters
    latest_end = horizon(own, governing_limits(own)[1])
    second = ["s", "2", "csr", "close", "at", None, latest_end + 10 * TAU, None, None, ""]
    return _run(folder, second)


def test_after_ten_time_constants_the_bank_is_at_boyles_pressure(long_wait):
    """Over the wait the gas, at fixed volume, relaxes to the wall's temperature as
    exp(-wait / tau); p_abs is proportional to T, so the pressure's shortfall from
    Boyle's shrinks by the same factor. At the end of the close's run the shortfall is
    at most the adiabatic one (the gas lies between the limits), so after a wait of at
    least 10 tau it is at most exp(-10) (4.5e-5) of Boyle's minus the adiabatic
    pressure; 1e-9 for the rounding of Boyle's closed form."""
    seq = long_wait
    assert seq.outcome == "PASS", seq.message
    one, two = seq.steps
    assert one.bank_pressure_before_pa == pytest.approx(CHARGE, rel=1e-9)  # at the wall
    drawn = one.fluid_drawn_m3
    iso, cold = boyle(BOTTLES, drawn), adiabatic(drawn)
    bound = math.exp(-10.0) * (iso - cold) + 1e-9 * (iso + P_ATM)
    assert abs(two.bank_pressure_before_pa - iso) <= bound
    # the close left the gas colder than the wall: between the limits, below Boyle's by
    # far more than the bound, and the wait warmed it back up (the pressure rose)
    after = one.bank_pressure_after_pa
    assert cold - 1e-9 * (cold + P_ATM) <= after < iso - 100.0 * bound
    assert two.bank_pressure_before_pa > after


def test_with_no_wait_the_gas_is_still_cold(tmp_path):
    """The casing shear ram commanded as the blind shear ram seals: the gas has had no
    time to warm, so the bank is below Boyle's pressure for the fluid drawn (and not
    below the adiabatic one)."""
    seq = _run(tmp_path, ["s", "2", "csr", "close", "after", "1", 0, None, None, ""])
    assert seq.outcome == "PASS", seq.message
    one, two = seq.steps
    drawn = one.fluid_drawn_m3
    iso, cold = boyle(BOTTLES, drawn), adiabatic(drawn)
    before = two.bank_pressure_before_pa
    assert cold - 1e-9 * (cold + P_ATM) <= before < iso - 1e-3 * (iso - cold)
